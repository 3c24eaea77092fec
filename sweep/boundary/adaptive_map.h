// The map of an adaptive sweep, as a run writes it: today's survival map (one full grid) with
// results.simulated (true: the cell was run; false: filled from its face's corners, outcome
// only, the other columns null), results.verified_fill (for a filled cell run again to check the fill: the
// outcome the fill gave it; its columns hold the run's) and an "adaptive" summary: cells run
// per level, the fill's measured error rate with its exact 95 % interval (docs/sweep.md).
#pragma once

#include "sweep/boundary/adaptive_run.h"
#include "sweep/store/adaptive_columns.h"

namespace reinit {

Json adaptive_map_to_json(const AdaptiveSweep& s, const AdaptiveRun& r);

}  // namespace reinit
