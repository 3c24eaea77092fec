#include "optimizer/optimize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <omp.h>

#include "core/engine/report.h"
#include "core/io/error.h"
#include "core/physics/lanes.h"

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
  pin_snapshot_file(c.scenario, "scenario.");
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

Scenario WalkerObjective::scheduled(const std::vector<double>& values, const Scenario& sc) const {
  Scenario s = sc;
  s.phi_c_schedule.values = values;
  return s;
}

namespace {

Evaluation scored(const WalkerObjective& obj, const RunResult& r) {
  Evaluation e;
  e.run = r;
  e.objective = obj.score(e.run);
  e.survives = e.run.outcome == Outcome::walking;
  e.recovered = e.survives && e.run.steps_to_recover >= 0;
  return e;
}

}  // namespace

Evaluation WalkerObjective::evaluate_schedule(const std::vector<double>& values, const Scenario& sc) const {
  return scored(*this, simulate(model_, scheduled(values, sc), snapshot()));
}

std::vector<Evaluation> WalkerObjective::evaluate_all(const std::vector<Scenario>& list, RunEngine e,
                                                      std::vector<char>* ok, const std::function<bool()>& stop,
                                                      std::vector<std::exception_ptr>* errors) const {
  return evaluate_list(list, e, omp_get_max_threads(), ok, stop, errors);
}

std::vector<Evaluation> WalkerObjective::evaluate_list(const std::vector<Scenario>& list, RunEngine e, int threads,
                                                       std::vector<char>* ok, const std::function<bool()>& stop,
                                                       std::vector<std::exception_ptr>* errors) const {
  std::vector<Evaluation> out(list.size());
  std::vector<char> ran(list.size(), 0);
  std::exception_ptr first;
  size_t first_at = list.size();
  if (errors) errors->assign(list.size(), nullptr);
  stream_scenarios(
      model_, list.size(), [&](size_t k) { return list[k]; }, snapshot(), threads, e,
      [&](size_t k, const RunResult* r, std::exception_ptr err) {
        if (r) out[k] = scored(*this, *r), ran[k] = 1;
        if (err && k < first_at) first = err, first_at = k;
        if (err && errors) (*errors)[k] = err;
      },
      stop);
  if (ok) {
    *ok = std::move(ran);
  } else if (first) {
    std::rethrow_exception(first);
  }
  return out;
}

std::vector<opt::RoundValue> WalkerObjective::evaluate_round(const std::vector<std::vector<double>>& xs, RunEngine e,
                                                             const std::function<bool()>& stop) const {
  std::vector<Scenario> list;
  for (const std::vector<double>& x : xs) list.push_back(scheduled(schedule(x), sc_));
  int threads = omp_get_max_threads();
  if (e.engine == Engine::batch) {
    const size_t half = static_cast<size_t>(std::max(1, (e.width > 0 ? e.width : simd_lanes()) / 2));
    threads = std::max(1, std::min(threads, static_cast<int>((xs.size() + half - 1) / half)));
  }
  std::vector<char> ok;
  std::vector<std::exception_ptr> errors;
  const std::vector<Evaluation> ev = evaluate_list(list, e, threads, &ok, stop, &errors);
  std::vector<opt::RoundValue> v(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) v[i] = opt::RoundValue{ok[i] != 0, ev[i].objective, errors[i]};
  return v;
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

// the edges' bisections in rounds, one midpoint of every open edge per round as one list; an
// edge whose run fails (or is not run after an interrupt) keeps the last value seen to survive
struct Edge {
  double in, out;  // survives at `in`, falls at `out`
};

std::vector<double> bisect_edges(const WalkerObjective& obj, std::vector<Edge> edges, double tol, RunEngine e,
                                 const std::function<bool()>& stopped) {
  std::vector<char> open(edges.size(), 1);
  for (;;) {
    std::vector<size_t> at;
    std::vector<Scenario> list;
    for (size_t k = 0; k < edges.size(); ++k) {
      if (!open[k] || !(std::fabs(edges[k].out - edges[k].in) > tol)) continue;
      at.push_back(k);
      list.push_back(obj.scheduled(obj.schedule({0.5 * (edges[k].in + edges[k].out)}), obj.scenario()));
    }
    if (list.empty() || stopped()) break;
    std::vector<char> ok;
    const std::vector<Evaluation> ev = obj.evaluate_all(list, e, &ok, stopped);
    for (size_t i = 0; i < at.size(); ++i) {
      Edge& g = edges[at[i]];
      if (!ok[i]) {
        open[at[i]] = 0;
        continue;
      }
      (ev[i].survives ? g.in : g.out) = 0.5 * (g.in + g.out);
    }
  }
  std::vector<double> edge_at;
  for (const Edge& g : edges) edge_at.push_back(g.in);
  return edge_at;
}

// constant mode: survival over a grid of constant phi_c values (one list), edges refined by
// bisection
Json constant_scan(const WalkerObjective& obj, const SearchParams& s, const std::atomic<bool>* interrupt, RunEngine e) {
  const int n = s.scan_points;
  std::vector<double> grid(n), f(n, NAN);
  std::vector<char> surv(n, 0), done;
  const auto stopped = [&] { return interrupt && interrupt->load(); };
  std::vector<Scenario> list;
  for (int i = 0; i < n; ++i) {
    grid[i] = s.lower + (s.upper - s.lower) * i / (n - 1);
    list.push_back(obj.scheduled(obj.schedule({grid[i]}), obj.scenario()));
  }
  const std::vector<Evaluation> ev = obj.evaluate_all(list, e, &done, stopped);  // a failed run: not evaluated
  for (int i = 0; i < n; ++i) f[i] = done[i] ? ev[i].objective : NAN, surv[i] = done[i] && ev[i].survives;
  // runs of consecutive surviving grid points, with the edge to each neighbour that falls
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
  const std::vector<double> edge_at = bisect_edges(obj, edges, s.scan_tolerance, e, stopped);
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

// the NLopt search over the free phi_c, start 0 at phi_c_normal, in rounds through the engine e;
// on_evaluation after each evaluation (in start order within a round)
opt::DriverResult search(const OptimizeConfig& c, const WalkerObjective& obj, const std::atomic<bool>* interrupt,
                         const EvaluationProgress& on_evaluation, RunEngine e) {
  const SearchParams& s = c.optimize;
  const int dim = obj.dimension();
  opt::DriverSettings ds;
  static_cast<opt::SearchSettings&>(ds) = s.search;
  ds.bad_value = 4.0;
  ds.x0.assign(static_cast<size_t>(dim), c.scenario.model.posture.phi_c_normal);
  ds.interrupt = interrupt;
  const std::vector<double> lo(static_cast<size_t>(dim), s.lower), hi(static_cast<size_t>(dim), s.upper);
  const auto round = [&](const std::vector<std::vector<double>>& xs, const opt::StopPredicate& stopped) {
    return obj.evaluate_round(xs, e, stopped);
  };
  return opt::minimize_rounds_counted(round, lo, hi, ds, evaluation_budget(c), on_evaluation);
}

// the independent check of a schedule (ver: a new model and snapshot), its runs as one list:
// simulated again as searched, for longer (verify.duration, no horizon, no stop at recovery),
// and that longer run with only the first k pushes, with the schedule and with phi_c_normal
// (returned: the "pushes_stop" entries)
Json verify(const OptimizeConfig& c, const WalkerObjective& ver, const std::vector<double>& sched,
            const opt::DriverResult& res, OptimizeOutput& out, Json& j, RunEngine e) {
  Scenario longer = ver.scenario();
  longer.stop.horizon = -1;
  longer.stop.stop_on_recovery = false;
  longer.stop.duration = c.verify.duration;
  std::vector<Scenario> list = {ver.scheduled(sched, ver.scenario()), ver.scheduled(sched, longer)};
  const size_t stops = c.verify.pushes_stop ? c.scenario.pushes.size() - 1 : 0;
  for (size_t k = 1; k <= stops; ++k) {
    Scenario sk = longer;
    sk.pushes.resize(k);
    list.push_back(ver.scheduled({sched.begin(), sched.begin() + static_cast<long>(std::min(k, sched.size()))}, sk));
    list.push_back(ver.scheduled({}, sk));
  }
  const std::vector<Evaluation> ev = ver.evaluate_all(list, e);
  const Evaluation& v = ev[0];
  out.survives = v.survives;
  out.recovered = v.recovered;
  j["survives"] = v.survives;
  j["recovered"] = v.recovered;
  j["verified"] = evaluation_json(v, true);
  j["verified"]["matches_search"] = res.best_start >= 0 && v.objective == res.f;
  j["long_run"] = evaluation_json(ev[1], false);
  j["long_run"].erase("objective");  // scored against the search's horizon, not meaningful here
  Json ps = Json::array();
  for (size_t k = 1; k <= stops; ++k) {
    Json p = {{"pushes", k}, {"schedule", list[2 * k].phi_c_schedule.values}};
    p["with_schedule"] = evaluation_json(ev[2 * k], false);
    p["with_schedule"].erase("objective");
    p["phi_c_normal"] = evaluation_json(ev[2 * k + 1], false);
    p["phi_c_normal"].erase("objective");
    ps.push_back(std::move(p));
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
                            const EvaluationProgress& on_evaluation, RunEngine e) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const WalkerObjective obj(c);
  const Evaluation baseline = obj.evaluate_schedule({});
  if (progress)
    std::fprintf(stderr, "reinit: phi_c_normal (%.4f rad) everywhere: %s (objective %.4f)\n",
                 c.scenario.model.posture.phi_c_normal, outcome_name(baseline.run.outcome), baseline.objective);
  const opt::DriverResult res = search(c, obj, interrupt, on_evaluation, e);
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
  Json stops = verify(c, ver, sched, res, out, j, e);
  j["baseline"] = evaluation_json(baseline, false);
  j["baseline"]["schedule"] = Json::array();
  if (c.verify.pushes_stop) j["pushes_stop"] = std::move(stops);
  if (c.optimize.mode == OptMode::constant) j["constant_scan"] = constant_scan(ver, c.optimize, interrupt, e);
  search_json(res, j);
  j["engine"] = engine_name(e.engine);
  j["hip_reference"] = obj.hip_reference();
  j["search_wall_time_s"] = res.wall_time;
  j["wall_time_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
  j["history"] = res.history;
  j["config"] = to_json(c);
  out.json = std::move(j);
  return out;
}

}  // namespace reinit
