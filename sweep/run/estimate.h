// The cost --dry-run reports: a cell's wall time measured on a few cells spread over the grid
// (one thread, each from its snapshot, no shared prefix) under a wall-time cap, and the
// snapshots' time. The grid is counted from the axes' sizes; only the calibration cells'
// values are made, so a 10^7-value axis costs nothing.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/engine/batch.h"
#include "core/engine/simulate.h"
#include "sweep/config/grid.h"
#include "sweep/store/survival_map.h"

namespace reinit {

// one run, timed on at most about cap_s of wall time: a run that would take longer is cut at a
// shorter stop.duration (the same run up to there) and its wall time extrapolated to the whole
// stop.duration (an upper bound: it may stop early, by its horizon or recovery, before that)
struct RunCost {
  double wall_s = 0;  // the whole run's [s] (measured, or extrapolated when capped)
  bool capped = false;
  RunResult run;      // what ran (cut short when capped)
};
RunCost timed_run(const Model& m, const Scenario& sc, const Snapshot* start, double cap_s);

struct CostEstimate {
  double snapshot_s = 0;  // computing every snapshot the grid needs, one thread [s]
  double per_cell_s = 0;  // mean over the calibration cells [s]
  size_t calibration_cells = 0;
  size_t snapshots = 0;   // the grid's distinct snapshots (counted from the axes' sizes)
  size_t capped = 0;      // calibration cells cut at the cap (their time extrapolated)
  double calibration_s = 0;  // wall time the calibration took [s]
  std::vector<RunResult> runs;  // each calibration cell's run (empty: no_gait)
  std::vector<Scenario> scenarios;  // and its scenario
};

// the calibration cells: per axis the value indices to make (for sweep_from_json's keep), and
// the cells (indices in the sweep made with keep) spread over the full grid of this shape
struct Probe {
  std::vector<std::vector<size_t>> keep;
  std::vector<size_t> cells;
};
Probe calibration_probe(const std::vector<size_t>& shape, size_t calibration_cells = 8);

// probe: the sweep made with calibration_probe's keep; shape: the full grid's.
// cap_s bounds the calibration's cell runs in all (each cell cap_s / cells)
CostEstimate estimate_cost(const SweepConfig& probe, const Probe& p, const std::vector<size_t>& shape,
                           double cap_s = 1.0);

// a dry run's sweep from its document alone (a plain sweep, an adaptive map's grid, a critical
// search's lattice): the full grid's shape and cell count from the axes' sizes, the calibration
// cells, and the sweep made with only their values (ConfigError as sweep_from_json)
struct SweepProbe {
  std::vector<size_t> shape;
  size_t cells = 0;
  Probe p;
  SweepConfig probe;
};
SweepProbe sweep_probe(const Json& doc);
CostEstimate estimate_cost(const SweepProbe& s, double cap_s = 1.0);

// --dry-run's central estimate: the production path timed. A sub-grid of values spread over
// every axis (about `target` cells) is run by run_sweep as the sweep runs its cells (the engine
// and its lanes, the threads, early exit), each cell from its start (no shared prefix), which
// prices an RK4 step of a cell; the run's RK4 steps are then counted from the probe cells' mean
// and the prefixes the run shares (one per prefix group, of the steps before the first push).
struct ProductionProbe {
  size_t cells = 0;           // probe cells run
  double wall_s = 0;          // their wall time, the probe's snapshots apart [s]
  double snapshot_s = 0;      // the probe's snapshots' wall time [s]
  double step_s = 0;          // wall time per cell RK4 step at these threads and engine [s]
  double mean_steps = 0;      // RK4 steps per cell from its start
  double walking_steps = 0;   // the same over the walking cells (mean_steps when none walks)
  std::vector<CellResult> results;  // the probe cells' outcomes, in the sub-grid's order
  std::vector<size_t> shape;  // the sub-grid's
  std::vector<std::vector<size_t>> keep;  // its value indices per axis of the full grid (spread_subgrid)
};
// per axis (dimension of `shape`) the value indices of a sub-grid of about `target` cells,
// spread evenly over each axis's values, its ends included
std::vector<std::vector<size_t>> spread_subgrid(const std::vector<size_t>& shape, size_t target);
// the probe of doc (a sweep document; its axes made only at the kept values) on `threads`;
// stopped, with cells 0 (not timed), when it runs longer than budget_s (never when infinite)
ProductionProbe production_probe(const Json& doc, size_t target, int threads, Engine engine, double budget_s = 10.0,
                                 int width = 0);
// the cells' wall time of a run of `cells` cells in `groups` prefix groups (share_prefixes), each
// prefix `prefix_steps` RK4 steps, priced by the probe [s]
double production_cells_s(const ProductionProbe& p, double cells, double groups, double prefix_steps, bool share_prefixes);
// the probe size that fits `budget_s` of wall time at the scalar calibration's per-cell cost,
// at least 4 batches of lanes per thread where the budget allows, at most `cells`
size_t probe_target(const CostEstimate& e, size_t cells, int threads, double budget_s = 2.0);
// mean RK4 steps before the first push's onset over the calibration runs (0 without pushes)
double mean_prefix_steps(const CostEstimate& e, double dt);

// how many of `total` cells (or points) a shard owns (index % count == its index)
size_t shard_share(size_t total, const Shard& shard);

// what --dry-run warns about ("" = nothing): a stop.duration that ends walking cells before
// their horizon (they come out undecided), and model axes without a continuation start
std::vector<std::string> dry_run_warnings(const SweepConfig& probe, const CostEstimate& e);

}  // namespace reinit
