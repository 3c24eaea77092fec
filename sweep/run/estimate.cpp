#include "sweep/run/estimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <thread>

#include "core/io/config_io.h"
#include "core/physics/lanes.h"
#include "sweep/config/cell_combos.h"
#include "sweep/run/runner.h"

namespace reinit {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// simulated seconds of the first probe run [s]
constexpr double kFirstProbe = 0.5;

RunResult run_until(const Model& m, const Scenario& sc, const Snapshot* start, double duration, double& wall) {
  Scenario s = sc;
  s.stop.duration = duration;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r = simulate(m, s, start);
  wall = seconds_since(t0);
  return r;
}

// the run went on until its stop.duration (not ended by a fall, the horizon or recovery)
bool ran_to_end(const RunResult& r) { return r.outcome == Outcome::walking && !r.stopped_early; }

}  // namespace

RunCost timed_run(const Model& m, const Scenario& sc, const Snapshot* start, double cap_s) {
  RunCost c;
  const double full = sc.stop.duration;
  double t = std::min(full, kFirstProbe);
  c.run = run_until(m, sc, start, t, c.wall_s);
  if (t >= full || !ran_to_end(c.run)) return c;  // the whole run
  // the simulated time that fits the cap at the rate just seen
  const double rate = c.wall_s / t;  // wall seconds per simulated second
  const double fits = rate > 0 ? cap_s / rate : full;
  if (fits > t) {
    t = std::min(full, fits);
    c.run = run_until(m, sc, start, t, c.wall_s);
    if (t >= full || !ran_to_end(c.run)) return c;
  }
  c.capped = true;
  c.wall_s *= full / t;
  return c;
}

Probe calibration_probe(const std::vector<size_t>& shape, size_t calibration_cells) {
  const Grid full{shape};
  const size_t cells = full.cells();
  const size_t n = std::min(calibration_cells, cells);
  std::vector<std::vector<size_t>> coords;
  std::vector<std::set<size_t>> used(shape.size());
  for (size_t p = 0; p < n; ++p) {
    // spread over the grid; the product in long double: cells may be up to 10^8
    const auto cell = static_cast<size_t>(static_cast<long double>(p) * cells / n);
    coords.push_back(full.coords(cell));
    for (size_t k = 0; k < shape.size(); ++k) used[k].insert(coords.back()[k]);
  }
  Probe out;
  Grid probe;
  for (const std::set<size_t>& u : used) {
    out.keep.emplace_back(u.begin(), u.end());
    probe.shape.push_back(u.size());
  }
  for (const std::vector<size_t>& c : coords) {
    std::vector<size_t> at(c.size());
    for (size_t k = 0; k < c.size(); ++k)
      at[k] = static_cast<size_t>(std::lower_bound(out.keep[k].begin(), out.keep[k].end(), c[k]) - out.keep[k].begin());
    out.cells.push_back(probe.index(at));
  }
  return out;
}

CostEstimate estimate_cost(const SweepConfig& probe, const Probe& p, const std::vector<size_t>& shape, double cap_s) {
  CostEstimate e;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> snap_axes = probe.snapshot_axes();
  // a sample is made whole (its probe is the sweep): its snapshots are counted by value
  const CellCombos combos(probe, snap_axes);
  e.snapshots = probe.sampled ? combos.count() : SubGrid(Grid{shape}, probe.dims_of(snap_axes)).grid.cells();
  std::map<size_t, Snapshot> made;  // by combination of the probe's snapshot axes
  double snap_wall = 0, cell_wall = 0;
  e.calibration_cells = p.cells.size();
  const double cap_each = cap_s / static_cast<double>(std::max<size_t>(1, p.cells.size()));
  for (const size_t cell : p.cells) {
    const Scenario sc = probe.cell_scenario(cell);
    const Model m = make_model(sc.model);
    const Snapshot* start = nullptr;
    if (sc.start == StartKind::snapshot) {
      const size_t k = combos.of(cell);
      if (!made.count(k)) {
        const auto ts = std::chrono::steady_clock::now();
        made.emplace(k, make_snapshot(m, sc));
        snap_wall += seconds_since(ts);
      }
      start = &made.at(k);
    }
    e.scenarios.push_back(sc);
    if (start && !start->converged) {  // a no_gait cell: nothing runs
      e.runs.emplace_back();
      continue;
    }
    const RunCost c = timed_run(m, sc, start, cap_each);
    cell_wall += c.wall_s;
    e.capped += c.capped ? 1 : 0;
    e.runs.push_back(c.run);
  }
  e.per_cell_s = cell_wall / static_cast<double>(std::max<size_t>(1, e.calibration_cells));
  if (!made.empty()) e.snapshot_s = snap_wall / static_cast<double>(made.size()) * static_cast<double>(e.snapshots);
  e.calibration_s = seconds_since(t0);
  return e;
}

SweepProbe sweep_probe(const Json& doc) {
  SweepProbe s;
  s.shape = sweep_shape(doc);
  s.cells = Grid{s.shape}.cells();
  s.p = calibration_probe(s.shape);
  s.probe = sweep_from_json(doc, &s.p.keep);
  return s;
}

CostEstimate estimate_cost(const SweepProbe& s, double cap_s) { return estimate_cost(s.probe, s.p, s.shape, cap_s); }

std::vector<std::vector<size_t>> spread_subgrid(const std::vector<size_t>& shape, size_t target) {
  std::vector<size_t> m(shape.size(), 1);
  // grow the axis with the fewest kept values (the longer one first) while the sub-grid stays
  // within target: every axis gets about the same number of values, up to its own
  for (;;) {
    size_t best = shape.size(), cells = 1;
    for (size_t k = 0; k < shape.size(); ++k) cells *= m[k];
    for (size_t k = 0; k < shape.size(); ++k) {
      if (m[k] >= shape[k] || cells / m[k] * (m[k] + 1) > target) continue;
      if (best == shape.size() || m[k] < m[best] || (m[k] == m[best] && shape[k] > shape[best])) best = k;
    }
    if (best == shape.size()) break;
    ++m[best];
  }
  std::vector<std::vector<size_t>> keep(shape.size());
  for (size_t k = 0; k < shape.size(); ++k) {
    std::set<size_t> idx;
    for (size_t i = 0; i < m[k]; ++i)
      idx.insert(m[k] == 1 ? (shape[k] - 1) / 2
                           : static_cast<size_t>(std::llround(static_cast<double>(i) * static_cast<double>(shape[k] - 1) /
                                                              static_cast<double>(m[k] - 1))));
    keep[k].assign(idx.begin(), idx.end());
  }
  return keep;
}

ProductionProbe production_probe(const Json& doc, size_t target, int threads, Engine engine, double budget_s, int width) {
  ProductionProbe p;
  const std::vector<std::vector<size_t>> keep = spread_subgrid(sweep_shape(doc), target);
  const SweepConfig probe = sweep_from_json(doc, &keep);
  SweepOptions opt;
  opt.threads = threads;
  opt.engine = engine;
  opt.width = width;
  opt.share_prefixes = false;  // each cell's steps are its own: the prefixes are counted apart
  std::vector<long> steps_of(probe.cells(), 0);
  opt.cell_steps = &steps_of;
  // a watchdog: a probe that overruns its budget many times over is stopped and reports nothing
  std::atomic<bool> stop{false}, finished{false};
  opt.stop = &stop;
  std::thread watchdog([&] {
    // an infinite budget (the user sized the probe): no deadline, the time point never formed
    const bool bounded = std::isfinite(budget_s);
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(bounded ? budget_s : 0.0));
    while (!finished.load() && (!bounded || std::chrono::steady_clock::now() < until))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!finished.load()) stop.store(true);
  });
  SweepOutcome r;
  try {
    r = run_sweep(probe, opt);
  } catch (...) {
    finished.store(true);
    watchdog.join();
    throw;
  }
  finished.store(true);
  watchdog.join();
  if (r.interrupted) return p;  // cells 0: not timed
  p.cells = probe.cells();
  p.shape = probe.shape();
  p.keep = keep;
  p.snapshot_s = r.map.run.snapshot_wall_s;
  p.wall_s = std::max(0.0, r.map.run.wall_time_s - p.snapshot_s);
  const long steps = r.map.run.cell_rk4_steps;
  p.step_s = steps > 0 ? p.wall_s / static_cast<double>(steps) : 0.0;
  p.mean_steps = p.cells ? static_cast<double>(steps) / static_cast<double>(p.cells) : 0.0;
  p.results = r.map.cells;
  double walk = 0;
  size_t walkers = 0;
  for (size_t i = 0; i < p.results.size(); ++i)
    if (p.results[i].outcome == CellOutcome::walking) walk += static_cast<double>(steps_of[i]), ++walkers;
  p.walking_steps = walkers ? walk / static_cast<double>(walkers) : p.mean_steps;
  return p;
}

double production_cells_s(const ProductionProbe& p, double cells, double groups, double prefix_steps, bool share_prefixes) {
  const double own = std::max(0.0, p.mean_steps - (share_prefixes ? prefix_steps : 0.0));
  const double shared = share_prefixes ? std::min(groups, cells) * prefix_steps : 0.0;
  return (cells * own + shared) * p.step_s;
}

size_t probe_target(const CostEstimate& e, size_t cells, int threads, double budget_s) {
  // the batch engine runs a cell several times faster than the scalar calibration: 4x assumed
  const double per_cell = std::max(1e-6, e.per_cell_s / 4.0);
  const auto fits = static_cast<size_t>(budget_s * threads / per_cell);
  const size_t full = static_cast<size_t>(4 * std::max(1, simd_lanes()) * std::max(1, threads));
  return std::min(cells, std::max<size_t>(8, std::min(fits, std::max<size_t>(full, 64))));
}

double mean_prefix_steps(const CostEstimate& e, double dt) {
  double sum = 0;
  size_t n = 0;
  for (const RunResult& r : e.runs)
    if (std::isfinite(r.first_push_time) && r.first_push_time > 0) sum += r.first_push_time / dt, ++n;
  return n ? sum / static_cast<double>(n) : 0.0;
}

size_t shard_share(size_t total, const Shard& shard) {
  const auto n = static_cast<size_t>(shard.count), i = static_cast<size_t>(shard.index);
  return total > i ? (total - i - 1) / n + 1 : 0;
}

std::vector<std::string> dry_run_warnings(const SweepConfig& probe, const CostEstimate& e) {
  std::vector<std::string> w;
  double need = 0, duration = 0, period = 0, push_end = 0;
  for (size_t i = 0; i < e.runs.size(); ++i) {
    const RunResult& r = e.runs[i];
    if (probe.horizon < 0 || !std::isfinite(r.last_push_end) || !std::isfinite(r.step_period)) continue;
    const double t = r.last_push_end + (probe.horizon + 1) * r.step_period;
    if (t > e.scenarios[i].stop.duration && t > need)
      need = t, duration = e.scenarios[i].stop.duration, period = r.step_period, push_end = r.last_push_end;
  }
  if (need > 0)
    w.push_back("stop.duration " + format_number(duration) + " s cannot reach the horizon: the last push ends at about " +
                format_number(push_end) + " s and " + std::to_string(probe.horizon) + " BSPs after it take about " +
                format_number(need - push_end) + " s more (step period " + format_number(period) +
                " s), so walking cells end undecided; give stop.duration " + format_number(std::ceil(need)) + " s or more");
  for (const int k : probe.snapshot_axes()) {
    const std::string& path = probe.axes[static_cast<size_t>(k)].path;
    if (path.rfind("model", 0) == 0 && probe.base.start == StartKind::snapshot && !probe.base.snapshot.continuation &&
        probe.base.snapshot.file.empty())
      w.push_back("axis " + path + " changes the model but snapshot.continuation is off: each snapshot walks from the "
                  "start state, which away from the default model may reach no steady gait (no_gait cells); set "
                  "\"snapshot\": {\"continuation\": true} to start each from the default gait");
  }
  return w;
}

}  // namespace reinit
