// One candidate of reinit calibrate: its gait (snapshot, walking summary, Floquet multipliers)
// and the terms of the objective (optimizer/calibrate.h, docs/calibration.md). The critical
// pushes are those of `reinit branch` (critical_push: the scan and bisection of `reinit
// critical`), the successive pushes `reinit optimize`'s schedule search (run_optimize).
#include <algorithm>
#include <cmath>

#include "core/engine/report.h"
#include "core/engine/snapshot.h"
#include "core/model/model.h"
#include "core/stability/gait_stability.h"
#include "optimizer/calibrate.h"
#include "sweep/boundary/branch.h"

namespace reinit {

namespace {

double sq(double v) { return v * v; }

// shortfall below a lower target, relative, squared
double below(double v, double target) { return v >= target ? 0.0 : sq((target - v) / target); }
// excess above an upper target, relative, squared
double above(double v, double target) { return v <= target ? 0.0 : sq((v - target) / target); }

Json term(double weight, double value, const Json& target, double penalty) {
  return Json{{"weight", weight}, {"value", num_or_null(value)}, {"target", target}, {"penalty", weight * penalty}};
}

// the largest push walked (0 when even 0 N falls)
double survived(const Json& critical) {
  return critical["survived_N"].is_number() ? critical["survived_N"].get<double>() : 0.0;
}

Json critical_term(const CriticalTarget& t, const Model& m, const Scenario& sc, const Snapshot& snap) {
  Json per = Json::array();
  double worst = HUGE_VAL;
  for (double phase : t.phases) {
    CriticalPushSpec s;
    s.phase = phase, s.max = t.max, s.tolerance = t.tolerance, s.duration = t.duration;
    const Json c = critical_push(m, sc, snap, s);
    worst = std::min(worst, survived(c));
    per.push_back(c);
  }
  Json j = term(t.weight, worst, {{"at_least", t.target}, {"unit", "N"}}, below(worst, t.target));
  j["per_phase"] = std::move(per);
  return j;
}

Json gain_term(const GainTarget& t, const Model& m, const Scenario& sc, const Snapshot& snap) {
  CriticalPushSpec s;
  s.phase = t.phase, s.max = t.max, s.tolerance = t.tolerance, s.duration = t.duration;
  const Json normal = critical_push(m, sc, snap, s);
  double best = survived(normal), best_phi = sc.model.posture.phi_c_normal;
  Json grid = Json::array();
  s.modulated = true;
  s.probes = t.probes;
  s.bands = true;  // a flexed knee can fall at small pushes and walk at large ones
  for (int i = 0; i < t.count; ++i) {
    s.phi_c = t.count == 1 ? t.lower : t.lower + (t.upper - t.lower) * i / (t.count - 1);
    const Json c = critical_push(m, sc, snap, s);
    const double top = c["largest_N"].is_number() ? c["largest_N"].get<double>() : 0.0;
    if (top > best) best = top, best_phi = s.phi_c;
    grid.push_back({{"phi_c", s.phi_c}, {"bands", c["bands"]}, {"largest_N", c["largest_N"]}, {"runs", c["runs"]}});
  }
  // a gait that walks no push at phi_c_normal: the gain counts from one tolerance step
  const double base = std::max(survived(normal), normal["tolerance"].get<double>());
  const double gain = best / base;
  Json j = term(t.weight, gain, {{"at_least", t.target}, {"unit", "1"}}, below(gain, t.target));
  j["phi_c_normal"] = normal;
  j["best_N"] = best;
  j["best_phi_c"] = best_phi;
  j["grid"] = std::move(grid);
  return j;
}

Json torque_term(const TorqueTarget& t, const Json& walking) {
  const Json& pk = walking[t.over == TorqueSpan::stance ? "peak_torque_stance_per_weight" : "peak_torque_per_weight"];
  const double hip = pk["hip"].get<double>(), knee = pk["knee"].get<double>(), ankle = pk["ankle"].get<double>();
  const double pen = above(hip, t.hip) + above(knee, t.knee) + above(ankle, t.ankle);
  Json j{{"weight", t.weight}, {"penalty", t.weight * pen}, {"over", t.over == TorqueSpan::stance ? "stance" : "stride"}};
  j["value"] = {{"hip", hip}, {"knee", knee}, {"ankle", ankle}};
  j["target"] = {{"at_most", {{"hip", t.hip}, {"knee", t.knee}, {"ankle", t.ankle}}}, {"unit", "N m/N"}};
  return j;
}

Json speed_term(const SpeedTarget& t, const Json& walking) {
  const double v = walking["speed"].get<double>();
  const double mid = 0.5 * (t.min + t.max);
  const double out = v < t.min ? t.min - v : v > t.max ? v - t.max : 0.0;
  return term(t.weight, v, {{"within", {t.min, t.max}}, {"unit", "m/s"}}, sq(out / mid));
}

// run_optimize's output, kept to what says whether and how the pushes are rescued
Json successive_summary(const Json& o) {
  Json j{{"schedule", o["schedule"]}, {"objective", o["objective"]}, {"survives", o["survives"]},
         {"recovered", o["recovered"]}, {"evaluations", o["evaluations"]}, {"result", o["result"]},
         {"baseline_outcome", o["baseline"]["outcome"]}, {"long_run_outcome", o["long_run"]["outcome"]}};
  if (o.contains("pushes_stop")) {
    Json ps = Json::array();
    for (const Json& e : o["pushes_stop"])
      ps.push_back({{"pushes", e["pushes"]}, {"with_schedule", e["with_schedule"]["outcome"]},
                    {"phi_c_normal", e["phi_c_normal"]["outcome"]}});
    j["pushes_stop"] = std::move(ps);
  }
  return j;
}

// the schedule search of reinit optimize on the candidate's gait: its objective f is below 1
// when a schedule walks and recovers; the penalty rises from 0 there to 1 at f = 4 (diverged)
Json successive_term(const SuccessiveTarget& t, const Scenario& sc) {
  OptimizeConfig oc;
  oc.scenario = sc;
  oc.scenario.pushes = t.pushes;
  oc.scenario.stop = t.stop;
  oc.optimize = t.optimize;
  oc.objective = t.objective;
  oc.verify = t.verify;
  const OptimizeOutput o = run_optimize(oc);
  const double f = o.json["objective"].is_number() ? o.json["objective"].get<double>() : 4.0;
  Json j = term(t.weight, f, {{"rescued", true}, {"forces_N", Json::array()}},
                std::clamp((f - 1.0) / 3.0, 0.0, 1.0));
  for (const Push& p : t.pushes) j["target"]["forces_N"].push_back(p.force);
  j["rescued"] = o.survives;
  j["recovered"] = o.recovered;
  j["search"] = successive_summary(o.json);
  return j;
}

Json stability_summary(const GaitStability& g) {
  Json j{{"ok", g.ok}};
  if (!g.failure.empty()) j["failure"] = g.failure;
  if (g.floquet.ok) {
    const auto z = g.floquet.multipliers[0];
    j["dominant"] = {{"re", z.real()}, {"im", z.imag()}};
    j["dominant_modulus"] = g.floquet.dominant_modulus();
    j["gait_sensitivity_norm"] = num_or_null(g.gsn);
  }
  return j;
}

CandidateEval lost(CandidateEval e, const std::string& why, double infeasible) {
  e.feasible = false;
  e.lost = why;
  e.objective = infeasible;
  return e;
}

// the gait of the candidate and whether it is lost; the terms need snap and the walking summary
CandidateEval candidate_gait(const CalibrateConfig& c, const Model& m, const Scenario& sc, Snapshot& snap) {
  CandidateEval e;
  snap = make_snapshot(m, sc);
  e.gait["snapshot"] = {{"converged", snap.converged}, {"strides", snap.strides},
                        {"residual", num_or_null(snap.residual)}, {"period", num_or_null(snap.period)}};
  const double bad = c.evaluation.infeasible;
  if (!snap.converged)
    return lost(e, snap.strides < 2 ? "no gait: the walker fell before the sections repeated"
                                    : "no gait: the sections did not repeat within snapshot.tolerance", bad);
  e.gait["walking"] = walking_summary(m, sc, snap, c.evaluation.summary_duration);
  if (e.gait["walking"]["outcome"] != "walking") return lost(e, "no gait: it falls within the summary run", bad);
  if (c.evaluation.stability) {
    const GaitStability g = gait_stability(m, snap, sc.dt);
    e.gait["stability"] = stability_summary(g);
    if (!g.ok) return lost(e, "period-1 gait lost: the located stride map: " + g.failure, bad);
    if (g.floquet.dominant_modulus() >= 1.0)
      return lost(e, "period-1 gait lost: a Floquet multiplier leaves the unit circle (|mu| = " +
                         format_number(g.floquet.dominant_modulus()) + ")", bad);
  }
  e.feasible = true;
  return e;
}

}  // namespace

CandidateEval evaluate_candidate(const CalibrateConfig& c, const std::vector<double>& x, bool final_terms) {
  const Scenario sc = candidate_scenario(c, x);
  const Model m = make_model(sc.model);
  Snapshot snap;
  CandidateEval e = candidate_gait(c, m, sc, snap);
  e.terms = Json::object();
  if (!e.feasible) return e;
  const CalTargets& t = c.targets;
  const Json& walking = e.gait["walking"];
  if (t.critical_push.weight > 0) e.terms["critical_push"] = critical_term(t.critical_push, m, sc, snap);
  if (t.torques.weight > 0) e.terms["torques"] = torque_term(t.torques, walking);
  if (t.speed.weight > 0) e.terms["speed"] = speed_term(t.speed, walking);
  if (t.phi_c_gain.weight > 0) e.terms["phi_c_gain"] = gain_term(t.phi_c_gain, m, sc, snap);
  if (final_terms && t.successive.weight > 0) e.terms["successive"] = successive_term(t.successive, sc);
  e.objective = 0;
  for (const auto& kv : e.terms.items()) e.objective += kv.value()["penalty"].get<double>();
  return e;
}

}  // namespace reinit
