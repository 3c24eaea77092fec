// The map of an adaptive sweep: today's survival map (one full grid) with results.simulated
// (true: the cell was run; false: filled from its face's corners, outcome only, the other
// columns null), results.verified_fill (for a filled cell run again to check the fill: the
// outcome the fill gave it; its columns hold the run's) and an "adaptive" summary: cells run
// per level, the fill's measured error rate with its exact 95 % interval (docs/sweep.md).
#pragma once

#include <functional>
#include <string>

#include "sweep/adaptive_run.h"

namespace reinit {

Json adaptive_map_to_json(const AdaptiveSweep& s, const AdaptiveRun& r);
bool is_adaptive_map(const Json& map);
// the "adaptive" block, from the map's results and config alone (so a merge recomputes it)
Json adaptive_summary(const Json& map);
// merge: the adaptive columns of a shard map exist and have one entry per cell
void check_adaptive_columns(const Json& map, const std::string& name);
// merge: the shard that holds cell i (i % count for a plain map; box_of(i) % count adaptive)
std::function<size_t(size_t)> shard_of_cell(const Json& map, int count);

}  // namespace reinit
