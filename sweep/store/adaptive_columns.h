// The columns an adaptive sweep adds to a survival map (results.simulated, results.verified_fill)
// and its "adaptive" summary, read from the map alone: what a merge checks and recomputes. The
// run that writes them is sweep/boundary/adaptive_map.h.
#pragma once

#include <functional>
#include <string>

#include "core/io/config_io.h"

namespace reinit {

bool is_adaptive_map(const Json& map);
// the "adaptive" block, from the map's results and config alone (so a merge recomputes it)
Json adaptive_summary(const Json& map);
// merge: the adaptive columns of a shard map exist and have one entry per cell
void check_adaptive_columns(const Json& map, const std::string& name);
// merge: the shard that holds cell i (i % count for a plain map; box_of(i) % count adaptive)
std::function<size_t(size_t)> shard_of_cell(const Json& map, int count);

}  // namespace reinit
