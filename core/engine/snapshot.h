// The steady-gait snapshot: walk from the start state until successive left-BSP sections (the
// Poincare section) repeat, optionally reaching the model's gait by continuation from the
// default model's.
#pragma once

#include "core/engine/walker.h"
#include "core/model/model.h"
#include "core/model/scenario.h"

namespace reinit {

// walk from the start state until successive left-BSP sections repeat within
// tolerance; not converged is reported in the snapshot, not thrown. With snapshot.file, the
// snapshot of that file (core/engine/snapshot_io.h)
Snapshot make_snapshot(const Model& m, const Scenario& sc);

// the gait of m (sc.model) reached from the steady gait s0 of another model m0: every numeric
// model parameter moved linearly from m0's to m's over sc.snapshot.ramp_time, then on until the
// sections repeat (the continuation start; `reinit branch` chains it from value to value)
Snapshot continue_snapshot(const Model& m, const Scenario& sc, const Model& m0, const Snapshot& s0);

// the parameters a fraction t of the way from a to b: every number (1 - t) a + t b, connection
// weights matched by (from, to) (a weight only one side has ramps from or to 0); flags, readings
// and names are b's
ModelParams lerp_params(const ModelParams& a, const ModelParams& b, double t);

}  // namespace reinit
