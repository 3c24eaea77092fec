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

// the curve an unsplit run gives; ConfigError for missing, duplicate or mismatched shards
Json merge_curves(const std::vector<Json>& shards, const std::vector<std::string>& names,
                  bool mixed_builds = false);

}  // namespace reinit
