// Running an adaptive map (sweep/config/adaptive.h): level by level, the cells the fill decides to
// run go through the sweep's cell loop (journal, shared prefixes, OpenMP); then the sample of
// filled cells to verify. A shard (--shard I/N) covers the boxes of the initial grid with
// box % N == I and owns the cells whose box that is (Refinement::box_of).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sweep/boundary/adaptive_fill.h"
#include "sweep/config/adaptive.h"
#include "sweep/run/runner.h"

namespace reinit {

struct AdaptiveRun {
  SweepOutcome sweep;             // map.cells: this run's own cells, run or filled (outcome only)
  std::vector<CellState> state;   // per cell: run, filled, or open (not this shard's)
  std::vector<char> verified;     // per filled cell: 1 if it was run to check the fill
  std::vector<CellOutcome> fill;  // per verified cell: the outcome the fill gave it
};

// on_stage(label) as each level and the verification begin; opt.progress counts the stage's
// cells; opt.shard selects boxes
AdaptiveRun run_adaptive(const AdaptiveSweep& s, const SweepOptions& opt,
                         const std::function<void(const std::string&)>& on_stage = nullptr);

}  // namespace reinit
