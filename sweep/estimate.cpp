#include "sweep/estimate.h"

#include <algorithm>
#include <chrono>

#include "sweep/runner.h"

namespace reinit {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

CostEstimate estimate_cost(const SweepConfig& cfg, int threads, size_t calibration_cells) {
  CostEstimate e;
  const auto t0 = std::chrono::steady_clock::now();
  const SnapshotSet snaps = make_snapshots(cfg, threads);
  e.snapshot_s = seconds_since(t0);
  e.snapshots = snaps.snaps.size();
  e.calibration_cells = std::min(calibration_cells, cfg.cells());
  const auto t1 = std::chrono::steady_clock::now();
  for (size_t p = 0; p < e.calibration_cells; ++p) run_cell(cfg, snaps, (p * cfg.cells()) / e.calibration_cells);
  e.per_cell_s = seconds_since(t1) / static_cast<double>(std::max<size_t>(1, e.calibration_cells));
  return e;
}

}  // namespace reinit
