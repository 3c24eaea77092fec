#include "core/stability/dt_check.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/engine/snapshot.h"
#include "core/stability/richardson.h"

namespace reinit {

namespace {

// the quantities extrapolated, read from a stability
struct Quantity {
  const char* name;
  double (*of)(const GaitStability&);
};
const Quantity kQuantities[] = {
    {"period", [](const GaitStability& g) { return g.period; }},
    {"speed", [](const GaitStability& g) { return g.speed; }},
    {"dominant_modulus", [](const GaitStability& g) { return g.floquet.dominant_modulus(); }},
    {"dominant_re", [](const GaitStability& g) { return g.floquet.multipliers.at(0).real(); }},
    {"dominant_im", [](const GaitStability& g) { return std::fabs(g.floquet.multipliers.at(0).imag()); }},
    {"gait_sensitivity_norm", [](const GaitStability& g) { return g.gsn; }},
};

GaitStability stability_at(const Model& m, const Scenario& sc, double dt) {
  Scenario s = sc;
  s.dt = dt;
  s.snapshot.file.clear();  // a snapshot file is of its own dt
  const Snapshot snap = make_snapshot(m, s);
  if (!snap.converged) {
    GaitStability g;
    g.failure = "no steady gait at dt " + format_number(dt);
    return g;
  }
  return gait_stability(m, snap, dt);
}

}  // namespace

Json stability_dt_check(const Model& m, const Scenario& sc, const GaitStability& at_dt) {
  Json j{{"dt", {sc.dt, sc.dt / 2, sc.dt / 4}},
         {"checked", "the located gait's stability, each step from its own snapshot; Richardson extrapolation"}};
  const GaitStability g2 = stability_at(m, sc, sc.dt / 2), g4 = stability_at(m, sc, sc.dt / 4);
  const GaitStability* g[3] = {&at_dt, &g2, &g4};
  for (const GaitStability* x : g)
    if (!x->ok || !x->floquet.ok) {
      j["failure"] = x->failure.empty() ? "the stability failed at one of the steps" : x->failure;
      return j;
    }
  Json q = Json::object();
  double worst = 0;
  std::string worst_name;
  for (const Quantity& k : kQuantities) {
    const Richardson r = richardson(k.of(*g[0]), k.of(*g[1]), k.of(*g[2]));
    q[k.name] = richardson_json(r);
    const double rel = r.extrapolated != 0 ? r.error_h / std::fabs(r.extrapolated) : r.error_h;
    if (rel > worst) worst = rel, worst_name = k.name;
  }
  j["quantities"] = q;
  Json mu = Json::array();
  for (const auto& z : g2.floquet.multipliers) mu.push_back({{"re", z.real()}, {"im", z.imag()}, {"modulus", std::abs(z)}});
  j["multipliers_dt2"] = mu;
  char verdict[200];
  std::snprintf(verdict, sizeof verdict, "the values at dt are within %.2g (relative) of the extrapolated ones, the largest in %s",
                worst, worst_name.c_str());
  j["verdict"] = verdict;
  return j;
}

}  // namespace reinit
