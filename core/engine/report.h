// JSON forms of what a run reports, and the project's version stamp.
#pragma once

#include <string>

#include "core/engine/simulate.h"
#include "core/engine/snapshot_io.h"
#include "core/io/config_io.h"
#include "core/model/scenario.h"

namespace reinit {

const char* version();     // project version
const char* git_commit();  // commit the binary was configured from ("unknown" outside git)

// parse and validate a scenario document (paths in errors are relative to `path`)
Scenario scenario_from_json(const Json& j, const std::string& path = "");

Json result_to_json(const RunResult& r, bool with_bsps = true);

// a number or null for NaN/inf (JSON has no NaN)
Json num_or_null(double v);

}  // namespace reinit
