// The critical curve document of `reinit critical` (format "reinit-critical-curve",
// docs/critical.md), its CSV, and the merge of shard curves.
#pragma once

#include <string>
#include <vector>

#include "sweep/boundary/critical_run.h"

namespace reinit {

Json curve_to_json(const CriticalConfig& cfg, const CriticalRun& r);
std::string curve_json_to_csv(const Json& curve);
bool is_curve(const Json& doc);

// critical --dt-check (docs/model.md, "Numerical resolution"): the block "numerical" from a
// curve at dt and the same search at dt/2: per point the boundary at dt/2 (its bracket) and the
// shift of the bracket's midpoint, the largest shift, the points whose status changed, a
// one-line verdict. Bands mode: the statuses and the bands' count per point only.
Json curve_dt_check(const Json& curve, const Json& half, double dt);

// the curve an unsplit run gives; ConfigError for missing, duplicate or mismatched shards
Json merge_curves(const std::vector<Json>& shards, const std::vector<std::string>& names,
                  bool mixed_builds = false);

}  // namespace reinit
