// Running a critical search: OpenMP over points (each point's scan and bisection in order on
// its thread), every value tried a lattice cell run by run_cell (snapshots and shared run
// prefixes as in sweeps), journalled as it finishes so a killed run resumes (docs/critical.md).
#pragma once

#include <vector>

#include "sweep/critical.h"
#include "sweep/runner.h"

namespace reinit {

struct CriticalRun {
  std::vector<CriticalPoint> points;  // all points; a shard fills its own (point % count == index)
  Shard shard;
  bool sharded = false;
  std::vector<Json> snapshots;
  RunInfo run;  // cells_run / cells_resumed count lattice cells
  bool interrupted = false;
};

// opt.shard selects points; opt.progress counts points
CriticalRun run_critical(const CriticalConfig& cfg, const SweepOptions& opt);

}  // namespace reinit
