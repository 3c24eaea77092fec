// Running a critical search: the points' searches advance together in rounds (the scan values of
// every point, then one bisection level of every point per round), each round's values run at
// once with the engine (walkers in SIMD lanes on every thread, or one at a time per thread). Every
// value tried is a lattice cell (snapshots and shared run prefixes as in sweeps), journalled as
// it finishes so a killed run resumes (docs/critical.md).
#pragma once

#include <vector>

#include "sweep/boundary/critical.h"
#include "sweep/run/runner.h"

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
