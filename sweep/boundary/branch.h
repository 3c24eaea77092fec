// Following the steady gait along one model parameter (`reinit branch`, docs/stability.md):
// each value's snapshot continues from the previous value's gait (continue_snapshot), and per
// value the gait's speed, period, peak torques, Floquet multipliers (core/stability/gait_stability.h) and,
// optionally, the critical push at phi_c_normal at one onset phase (search_point of
// `reinit critical`). The branch is lost where no gait is reached, the located stride map has
// no fixed point, or a multiplier leaves the unit circle; it is followed on while the walker
// still reaches a gait (then not a period-1 one) and ends where it does not.
#pragma once

#include <string>

#include "core/engine/snapshot.h"
#include "core/io/config_io.h"
#include "sweep/config/field_path.h"

namespace reinit {

struct BranchSpec {
  FieldPath param;     // a numeric field under "model."
  double from = 0, to = 0;
  int steps = 1;       // values from + i (to - from) / steps, i = 0..steps
  double summary_duration = 10.0;  // walking from each snapshot for speed, period, torques [s]
  bool critical = false;           // search the critical push at each value
  double critical_phase = 0.5;     // onset: this fraction of a step after the third left BSP [1]
  double critical_max = 400.0;     // searched on [0, critical_max] [N]
  double critical_tolerance = 1.0;  // [N]
  double critical_duration = 0.1;   // push duration [s]
  double value(int i) const { return from + (to - from) * static_cast<double>(i) / static_cast<double>(steps); }
};

// ConfigError naming the option for a bad spec (param not a model number, steps < 1, ...)
void check_branch_spec(const Scenario& base, const BranchSpec& s);

struct BranchPoint {
  Json row;           // everything reported for the value
  bool lost = false;  // the period-1 gait is lost here (row["lost"] says why)
  bool ended = false;  // no gait to continue from: the branch ends here (lost too)
  Snapshot snap;      // the value's gait, the next value's start (valid unless ended)
};

// the value i: its gait from prev (the previous value's, or from the scenario's own start when
// prev is null)
BranchPoint branch_point(const Scenario& base, const BranchSpec& s, int i, const Snapshot* prev);

// the scenario of value i (the base with the parameter set)
Scenario branch_scenario(const Scenario& base, const BranchSpec& s, int i);

// walking on from the snapshot for `duration` s (no pushes in sc): outcome, speed, step period
// and length, knee at BSP, peak active torques per body weight over the stride and in stance
Json walking_summary(const Model& m, Scenario sc, const Snapshot& snap, double duration);

// the critical push at phi_c_normal (or at phi_c of the first BSP after the push): one point of
// `reinit critical`'s scan and bisection (search_point) over the push force
struct CriticalPushSpec {
  double phase = 0.5;        // onset: this fraction of a step after the third left BSP [1]
  double max = 400.0;        // searched on [0, max] [N]
  double tolerance = 1.0;    // [N]
  double duration = 0.1;     // push duration [s]
  bool modulated = false;    // phi_c of the first BSP after the push's onset is phi_c (else phi_c_normal)
  double phi_c = 0.0;        // [rad]
  int probes = 8;            // scan values between 0 and max [1]
  bool bands = false;        // every walking interval that holds a scan value (largest_N: the top of the highest)
};
CriticalPushSpec critical_push_spec(const BranchSpec& s);
// survived_N (null: even 0 N falls), fell_N, status, runs, ... (with bands: bands and largest_N);
// each run to 20 BSPs after the push or the return to the gait
Json critical_push(const Model& m, const Scenario& sc0, const Snapshot& snap, const CriticalPushSpec& s);

}  // namespace reinit
