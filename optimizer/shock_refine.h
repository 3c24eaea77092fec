// Refinement of the minimal fatal shock (`reinit shock`, docs/perturbations.md): from each of the
// survey's smallest radii, a local NLopt search (Nelder-Mead) over the direction, each value the
// radius along the normalised direction found by the same critical search as the survey's (same
// lattice of sizes, same tolerance), so a refined radius compares with the survey's directly.
#pragma once

#include <atomic>

#include "sweep/boundary/shock.h"
#include "sweep/run/runner.h"

namespace reinit {

// the refinement of cfg.spec.refine_best directions (the smallest radii that fell), each
// with cfg.spec.refine_maxeval evaluations; JSON: per start its survey direction and radius, the
// refined direction, radius, bracket and evaluations, and the best of all (null when none ran)
Json refine_shock(const ShockConfig& cfg, const std::vector<ShockRadius>& survey, const SweepOptions& opt);

// the radius along one direction (any length: normalised here) by the survey's critical search
ShockRadius radius_along(const ShockConfig& cfg, const std::vector<double>& direction, const SweepOptions& opt);

}  // namespace reinit
