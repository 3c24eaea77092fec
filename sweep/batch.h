// Many scenarios of one model from one start, run as a list: the one entry point through which
// `reinit mfpt` (and the policy tuning) run their realisations. Today OpenMP over the list; a
// batch engine that steps many walkers at once can replace it behind the same call.
#pragma once

#include <vector>

#include "core/model.h"
#include "core/simulate.h"

namespace reinit {

// the results in the order of `list`; the first failing scenario's error (by position) is
// rethrown after the others have run
std::vector<RunResult> run_scenarios(const Model& m, const std::vector<Scenario>& list, const Snapshot* start,
                                     int threads);

}  // namespace reinit
