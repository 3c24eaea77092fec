#include "optimizer/optimize.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/report.h"

namespace reinit {

namespace {

double clamp01(double v) { return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 1.0; }

}  // namespace

void validate(const OptimizeConfig& c) {
  try {
    validate(c.scenario);
  } catch (const ConfigError& e) {  // name the path inside the optimize config
    const std::string p = e.path();
    const std::string what = e.what();
    const std::string msg = p.empty() ? what : what.substr(std::min(what.size(), p.size() + 2));
    throw ConfigError(p.empty() ? "scenario" : "scenario." + p, msg);
  }
  const Scenario& sc = c.scenario;
  if (sc.pushes.empty()) throw ConfigError("scenario.pushes", "optimize needs at least one push");
  if (!sc.phi_c_schedule.values.empty())
    throw ConfigError("scenario.phi_c_schedule.values",
                      "must be empty: optimize sets the schedule (relative to the first push)");
  const SearchParams& s = c.optimize;
  if (!(s.lower < s.upper))
    throw ConfigError("optimize.upper", "value " + format_number(s.upper) +
                                            " is not above optimize.lower (" + format_number(s.lower) + ")");
  try {
    opt::validate(s.search);
  } catch (const ConfigError& e) {
    throw ConfigError("optimize." + e.path(), e.message());
  }
}

OptimizeConfig optimize_config_from_json(const Json& j) {
  OptimizeConfig c = from_json<OptimizeConfig>(j, "");
  validate(c);
  return c;
}

// ---- the objective

WalkerObjective::WalkerObjective(const OptimizeConfig& c)
    : cfg_(c), sc_(c.scenario), model_(make_model(c.scenario.model)) {
  sc_.phi_c_schedule.reference = ScheduleRef::push;
  sc_.phi_c_schedule.push = 0;
  sc_.phi_c_schedule.values.clear();
  if (sc_.start == StartKind::snapshot) {
    snap_ = make_snapshot(model_, sc_);
    if (!snap_.converged)
      throw std::runtime_error("scenario.snapshot: the steady gait was not reached from the start state (" +
                               std::to_string(snap_.strides) + " strides, residual " + format_number(snap_.residual) +
                               "): try snapshot.continuation, start \"initial\" or other parameters");
    has_snap_ = true;
  }
  h_fall_ = sc_.model.fall.hip_height;
  // the unpushed gait's lowest hip height: the reference of the hip margin
  Scenario u = sc_;
  u.pushes.clear();
  u.stop.horizon = -1;
  u.stop.stop_on_recovery = false;
  u.stop.duration = std::min(sc_.stop.duration, 10.0);
  const RunResult r = simulate(model_, u, snapshot());
  h_ref_ = r.min_hip_height;
  if (!(h_ref_ > h_fall_ + 1e-3)) h_ref_ = h_fall_ + 0.1;  // a start that does not walk
}

int WalkerObjective::dimension() const {
  return cfg_.optimize.mode == OptMode::constant ? 1 : cfg_.optimize.window.length;
}

std::vector<double> WalkerObjective::schedule(const std::vector<double>& x) const {
  const WindowParams& w = cfg_.optimize.window;
  std::vector<double> v(static_cast<size_t>(w.start + w.length), sc_.model.posture.phi_c_normal);
  for (int i = 0; i < w.length; ++i)
    v[static_cast<size_t>(w.start + i)] = cfg_.optimize.mode == OptMode::constant ? x.at(0) : x.at(i);
  return v;
}

double WalkerObjective::score(const RunResult& r) const {
  if (r.outcome == Outcome::diverged) return 4.0;
  if (r.outcome != Outcome::walking) {
    if (!std::isfinite(r.fall_time)) return 4.0;
    return 3.0 - clamp01(r.fall_time / sc_.stop.duration);  // later falls score lower
  }
  const double hip = clamp01((h_ref_ - r.min_hip_height) / (h_ref_ - h_fall_));
  const double sec = clamp01(r.last_section_distance / cfg_.objective.section_scale);  // NaN -> 1
  const double w = cfg_.objective.hip_weight;
  const double margin = w * hip + (1.0 - w) * sec;
  const double f = r.steps_to_recover >= 0 ? margin : 1.0 + margin;  // back at the gait, or not yet
  return std::isfinite(f) ? f : 4.0;
}

Evaluation WalkerObjective::evaluate_schedule(const std::vector<double>& values) const {
  return evaluate_schedule(values, sc_);
}

Evaluation WalkerObjective::evaluate_schedule(const std::vector<double>& values, const Scenario& sc) const {
  Scenario s = sc;
  s.phi_c_schedule.values = values;
  Evaluation e;
  e.run = simulate(model_, s, snapshot());
  e.objective = score(e.run);
  e.survives = e.run.outcome == Outcome::walking;
  e.recovered = e.survives && e.run.steps_to_recover >= 0;
  return e;
}

// ---- the run

namespace {

Json evaluation_json(const Evaluation& e, bool with_bsps) {
  Json j;
  j["objective"] = num_or_null(e.objective);
  j["survives"] = e.survives;
  j["recovered"] = e.recovered;
  j["outcome"] = outcome_name(e.run.outcome);
  j["result"] = result_to_json(e.run, with_bsps);
  return j;
}

// constant mode: survival over a grid of constant phi_c values, edges refined by bisection
Json constant_scan(const WalkerObjective& obj, const SearchParams& s, const std::atomic<bool>* interrupt) {
  const int n = s.scan_points;
  std::vector<double> grid(n), f(n, NAN);
  std::vector<char> surv(n, 0), done(n, 0);
  for (int i = 0; i < n; ++i) grid[i] = s.lower + (s.upper - s.lower) * i / (n - 1);
  const auto stopped = [&] { return interrupt && interrupt->load(); };
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    if (stopped()) continue;
    try {
      const Evaluation e = obj.evaluate({grid[i]});
      f[i] = e.objective;
      surv[i] = e.survives;
      done[i] = 1;
    } catch (...) {  // leaves the point as not evaluated
    }
  }
  // runs of consecutive surviving grid points, with the edge to each neighbour that falls
  struct Edge {
    double in, out;  // survives at `in`, falls at `out`
  };
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < n; ++i) {
    if (!done[i] || !surv[i]) continue;
    int j = i;
    while (j + 1 < n && done[j + 1] && surv[j + 1]) ++j;
    runs.emplace_back(i, j);
    i = j;
  }
  std::vector<Edge> edges;
  std::vector<int> edge_of(2 * runs.size(), -1);
  for (size_t r = 0; r < runs.size(); ++r) {
    const auto [a, b] = runs[r];
    if (a > 0 && done[a - 1]) edge_of[2 * r] = static_cast<int>(edges.size()), edges.push_back({grid[a], grid[a - 1]});
    if (b + 1 < n && done[b + 1]) edge_of[2 * r + 1] = static_cast<int>(edges.size()), edges.push_back({grid[b], grid[b + 1]});
  }
  std::vector<double> edge_at(edges.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < static_cast<int>(edges.size()); ++k) {
    double in = edges[k].in, out = edges[k].out;
    try {
      while (std::fabs(out - in) > s.scan_tolerance && !stopped()) {
        const double mid = 0.5 * (in + out);
        (obj.evaluate({mid}).survives ? in : out) = mid;
      }
    } catch (...) {
    }
    edge_at[k] = in;  // the last value seen to survive
  }
  Json ranges = Json::array();
  double widest = -1;
  Json widest_j = nullptr;
  for (size_t r = 0; r < runs.size(); ++r) {
    const auto [a, b] = runs[r];
    const double lo = edge_of[2 * r] >= 0 ? edge_at[edge_of[2 * r]] : grid[a];
    const double hi = edge_of[2 * r + 1] >= 0 ? edge_at[edge_of[2 * r + 1]] : grid[b];
    Json rj = {{"lower", lo}, {"upper", hi}, {"width", hi - lo},
               {"lower_is_search_bound", a == 0}, {"upper_is_search_bound", b == n - 1},
               {"grid_points", b - a + 1}};
    if (hi - lo > widest) widest = hi - lo, widest_j = rj;
    ranges.push_back(std::move(rj));
  }
  Json pts = Json::array();
  for (int i = 0; i < n; ++i)
    pts.push_back({{"phi_c", grid[i]}, {"objective", done[i] ? num_or_null(f[i]) : Json(nullptr)},
                   {"survives", done[i] ? Json(static_cast<bool>(surv[i])) : Json(nullptr)}});
  return Json{{"grid_step", (s.upper - s.lower) / (n - 1)},
              {"edge_tolerance", s.scan_tolerance},
              {"surviving_ranges", std::move(ranges)},
              {"widest_range", std::move(widest_j)},
              {"points", std::move(pts)}};
}

}  // namespace

namespace {

// the NLopt search over the free phi_c, start 0 at phi_c_normal; on_evaluation after each
opt::DriverResult search(const OptimizeConfig& c, const WalkerObjective& obj, const std::atomic<bool>* interrupt,
                         const EvaluationProgress& on_evaluation) {
  const SearchParams& s = c.optimize;
  const int dim = obj.dimension();
  opt::DriverSettings ds;
  static_cast<opt::SearchSettings&>(ds) = s.search;
  ds.bad_value = 4.0;
  ds.x0.assign(static_cast<size_t>(dim), c.scenario.model.posture.phi_c_normal);
  ds.interrupt = interrupt;
  const std::vector<double> lo(static_cast<size_t>(dim), s.lower), hi(static_cast<size_t>(dim), s.upper);
  std::mutex mu;
  size_t done = 0;
  const size_t budget = evaluation_budget(c);
  const auto f = [&](const std::vector<double>& x) {
    const double v = obj.evaluate(x).objective;
    if (on_evaluation) {
      const std::lock_guard<std::mutex> lock(mu);
      on_evaluation(std::min(++done, budget), budget);
    }
    return v;
  };
  return opt::minimize(f, lo, hi, ds);
}

// the independent check of a schedule (ver: a new model and snapshot): simulated again as
// searched, and for longer
Scenario verify(const OptimizeConfig& c, const WalkerObjective& ver, const std::vector<double>& sched,
                const opt::DriverResult& res, OptimizeOutput& out, Json& j) {
  const Evaluation v = ver.evaluate_schedule(sched);
  out.survives = v.survives;
  out.recovered = v.recovered;
  j["survives"] = v.survives;
  j["recovered"] = v.recovered;
  j["verified"] = evaluation_json(v, true);
  j["verified"]["matches_search"] = res.best_start >= 0 && v.objective == res.f;
  Scenario longer = ver.scenario();
  longer.stop.horizon = -1;
  longer.stop.stop_on_recovery = false;
  longer.stop.duration = c.verify.duration;
  j["long_run"] = evaluation_json(ver.evaluate_schedule(sched, longer), false);
  j["long_run"].erase("objective");  // scored against the search's horizon, not meaningful here
  return longer;
}

// the longer run with only the first k pushes, with the schedule and with phi_c_normal
Json pushes_stop(const OptimizeConfig& c, const WalkerObjective& ver, const std::vector<double>& sched,
                 const Scenario& longer) {
  Json ps = Json::array();
  for (size_t k = 1; k < c.scenario.pushes.size(); ++k) {
    Scenario sk = longer;
    sk.pushes.resize(k);
    const std::vector<double> vals(sched.begin(), sched.begin() + static_cast<long>(std::min(k, sched.size())));
    Json e = {{"pushes", k}, {"schedule", vals}};
    e["with_schedule"] = evaluation_json(ver.evaluate_schedule(vals, sk), false);
    e["with_schedule"].erase("objective");
    e["phi_c_normal"] = evaluation_json(ver.evaluate_schedule({}, sk), false);
    e["phi_c_normal"].erase("objective");
    ps.push_back(std::move(e));
  }
  return ps;
}

}  // namespace

// how the search went: its result, each start and the best-so-far history
void search_json(const opt::DriverResult& res, Json& j) {
  j["result"] = res.result;
  j["evaluations"] = res.evaluations;
  j["interrupted"] = res.interrupted;
  j["timed_out"] = res.timed_out;
  j["error"] = res.error.empty() ? Json(nullptr) : Json(res.error);
  j["best_start"] = res.best_start;
  Json starts = Json::array();
  for (const opt::StartResult& r : res.starts)
    starts.push_back({{"ran", r.ran},
                      {"x0", r.x0},
                      {"x", r.x},
                      {"objective", num_or_null(r.f)},
                      {"global_result", r.global_result.empty() ? Json(nullptr) : Json(r.global_result)},
                      {"local_result", r.local_result.empty() ? Json(nullptr) : Json(r.local_result)},
                      {"evaluations", r.evaluations},
                      {"wall_time_s", r.wall_time}});
  j["starts"] = std::move(starts);
}

size_t evaluation_budget(const OptimizeConfig& c) {
  const opt::SearchSettings& s = c.optimize.search;
  const size_t global = s.algorithm.empty() ? 0 : static_cast<size_t>(std::max(0, s.maxeval));
  const size_t local = s.local_algorithm.empty() ? 0 : static_cast<size_t>(std::max(0, s.local_maxeval));
  return static_cast<size_t>(std::max(0, s.starts)) * (global + local);
}

OptimizeOutput run_optimize(const OptimizeConfig& c, const std::atomic<bool>* interrupt, bool progress,
                            const EvaluationProgress& on_evaluation) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const WalkerObjective obj(c);
  const Evaluation baseline = obj.evaluate_schedule({});
  if (progress)
    std::fprintf(stderr, "reinit: phi_c_normal (%.4f rad) everywhere: %s (objective %.4f)\n",
                 c.scenario.model.posture.phi_c_normal, outcome_name(baseline.run.outcome), baseline.objective);
  const opt::DriverResult res = search(c, obj, interrupt, on_evaluation);
  if (progress)
    std::fprintf(stderr, "reinit: %s after %d evaluations in %.1f s, best objective %.6g\n", res.result.c_str(),
                 res.evaluations, res.wall_time, res.f);

  OptimizeOutput out;
  out.interrupted = res.interrupted;
  out.error = res.error;
  Json j;
  j["mode"] = c.optimize.mode == OptMode::constant ? "constant" : "schedule";
  j["x"] = res.x;
  const std::vector<double> sched = obj.schedule(res.x);
  j["schedule"] = sched;
  out.found = obj.scenario();
  out.found.phi_c_schedule.values = sched;
  j["objective"] = num_or_null(res.f);
  const WalkerObjective ver(c);
  const Scenario longer = verify(c, ver, sched, res, out, j);
  j["baseline"] = evaluation_json(baseline, false);
  j["baseline"]["schedule"] = Json::array();
  if (c.verify.pushes_stop) j["pushes_stop"] = pushes_stop(c, ver, sched, longer);
  if (c.optimize.mode == OptMode::constant) j["constant_scan"] = constant_scan(ver, c.optimize, interrupt);
  search_json(res, j);
  j["hip_reference"] = obj.hip_reference();
  j["search_wall_time_s"] = res.wall_time;
  j["wall_time_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
  j["history"] = res.history;
  j["config"] = to_json(c);
  out.json = std::move(j);
  return out;
}

}  // namespace reinit
