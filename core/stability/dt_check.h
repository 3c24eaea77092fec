// snapshot --stability --dt-check (issue 28, docs/model.md "Numerical resolution"): the located
// gait's stability again at dt/2 and dt/4, each from its own snapshot at that step, and
// Richardson extrapolation of its smooth quantities (period, speed, the dominant multiplier's
// modulus, real and imaginary parts, the gait sensitivity norm): the observed order, the
// extrapolated value and the error of the value at dt.
#pragma once

#include "core/model/model.h"
#include "core/model/scenario.h"
#include "core/stability/gait_stability.h"

namespace reinit {

// the stabilities at dt, dt/2 and dt/4 (the first is `at_dt`, computed before) as the block
// "numerical" of the output: dt's, what was checked, per quantity richardson_json, the
// multipliers at dt/2, and a one-line verdict
Json stability_dt_check(const Model& m, const Scenario& sc, const GaitStability& at_dt);

}  // namespace reinit
