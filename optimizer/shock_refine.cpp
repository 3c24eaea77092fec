#include "optimizer/shock_refine.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "optimizer/nlopt_driver.h"
#include "sweep/boundary/critical_curve.h"
#include "sweep/boundary/critical_run.h"

namespace reinit {

ShockRadius radius_along(const ShockConfig& cfg, const std::vector<double>& direction, const SweepOptions& opt) {
  double norm = 0;
  for (double d : direction) norm += d * d;
  norm = std::sqrt(norm);
  if (!(norm > 1e-12) || !std::isfinite(norm)) throw std::invalid_argument("a direction of length 0");
  std::vector<double> u(direction.size());
  for (size_t i = 0; i < u.size(); ++i) u[i] = direction[i] / norm;
  ShockConfig one = cfg;
  one.directions = {u};
  one.critical["axes"][1]["points"] = Json::array({u});  // axes: the size (critical), the directions
  const CriticalConfig c = critical_from_json(one.critical);
  SweepOptions o = opt;
  o.journal_path.clear();
  o.sharded = false;
  o.shard = Shard{};
  o.progress = nullptr;
  const CriticalRun r = run_critical(c, o);
  if (r.interrupted) throw std::runtime_error("interrupted");
  return shock_radii(one, curve_to_json(c, r)).at(0);
}

namespace {

Json radius_json(const ShockRadius& r) {
  return {{"direction", r.direction}, {"radius", r.radius()}, {"survived", r.survived},
          {"fell", std::isfinite(r.fell) ? Json(r.fell) : Json(nullptr)}, {"outcome", r.outcome}};
}

}  // namespace

Json refine_shock(const ShockConfig& cfg, const std::vector<ShockRadius>& survey, const SweepOptions& opt) {
  std::vector<size_t> order(survey.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return survey[a].radius() < survey[b].radius(); });
  const size_t n = cfg.spec.coordinates.size();
  Json starts = Json::array();
  ShockRadius best;
  bool have = false;
  for (size_t s = 0; s < order.size() && static_cast<int>(starts.size()) < cfg.spec.refine_best; ++s) {
    const ShockRadius& from = survey[order[s]];
    if (!std::isfinite(from.fell) || n < 2) continue;  // nothing fell along it (or a line: nothing to turn)
    opt::DriverSettings ds;
    ds.algorithm = "";
    ds.local_algorithm = "LN_NELDERMEAD";
    ds.local_maxeval = cfg.spec.refine_maxeval;
    ds.starts = 1;
    ds.parallel_starts = false;
    ds.x0 = from.direction;
    // about half the angle between neighbouring survey directions
    ds.local_step = std::min(0.5, 2.0 / std::pow(static_cast<double>(cfg.directions.size()), 1.0 / static_cast<double>(n - 1)));
    ds.interrupt = opt.stop;
    ShockRadius found = from;
    const opt::DriverResult r = opt::minimize(
        [&](const std::vector<double>& x) {
          const ShockRadius here = radius_along(cfg, x, opt);
          if (here.radius() < found.radius()) found = here;
          return here.radius();
        },
        std::vector<double>(n, -1.5), std::vector<double>(n, 1.5), ds);
    Json row = {{"from", radius_json(from)}, {"refined", radius_json(found)}, {"evaluations", r.evaluations},
                {"result", r.result}};
    if (!r.error.empty()) row["error"] = r.error;
    starts.push_back(row);
    if (!have || found.radius() < best.radius()) best = found, have = true;
    if (r.interrupted) break;
  }
  if (!have) return nullptr;
  return {{"algorithm", "LN_NELDERMEAD"}, {"starts", starts}, {"best", radius_json(best)}};
}

}  // namespace reinit
