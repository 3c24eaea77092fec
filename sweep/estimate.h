// The cost --dry-run reports: a cell's wall time measured on a few cells spread over the grid
// (one thread, each from its snapshot, no shared prefix), and the snapshots' time.
#pragma once

#include <cstddef>

#include "sweep/grid.h"

namespace reinit {

struct CostEstimate {
  double snapshot_s = 0;  // computing every snapshot the grid needs [s]
  double per_cell_s = 0;  // mean over the calibration cells [s]
  size_t calibration_cells = 0;
  size_t snapshots = 0;
};

CostEstimate estimate_cost(const SweepConfig& cfg, int threads, size_t calibration_cells = 8);

}  // namespace reinit
