// Running a scenario: the walker stepped with the scenario's drive (pushes, phi_c schedule),
// the stop rules (fall, horizon, recovery), and what a run reports.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/engine/snapshot.h"
#include "core/engine/trajectory.h"
#include "core/engine/walker.h"
#include "core/model/model.h"
#include "core/model/scenario.h"

namespace reinit {

enum class Outcome { walking, fell_forward, fell_backward, diverged };
const char* outcome_name(Outcome o);

struct Peaks {
  double hip = 0, knee = 0, ankle = 0;  // max |active torque| over both legs per body weight [N m/N]
};

struct RunResult {
  Outcome outcome = Outcome::walking;
  double t_end = 0;          // simulated time at the end [s]
  double fall_time = NAN;    // time of the fall or divergence [s]
  int fall_step = -1;        // BSPs completed before the fall [1]
  int n_bsps = 0;            // BSPs (steps of the gait) in the run [1]
  int bsps_after_push = 0;   // BSPs after the last push ended [1]
  double distance = 0;       // hip travel [m]
  double mean_speed = 0;     // distance / t_end [m/s]
  double min_hip_height = 0;  // lowest x2 over the run [m]
  double step_period = NAN;  // mean time between BSPs, last half of the run [s]
  double step_length = NAN;  // mean step length, last half of the run [m]
  double knee_at_bsp = NAN;  // mean phi_2, last half of the run [rad]
  Peaks peak_torque;         // over the whole run (includes limiter spikes in swing)
  Peaks peak_torque_stance;  // each leg's joints only while that foot is on the ground
  int steps_to_recover = -1;  // BSPs after the last push until the first of recovery_strides
                              // successive left-BSP sections within recovery_tolerance of the
                              // snapshot (-1: not recovered) [1]
  double last_section_distance = NAN;  // distance of the last left-BSP section to the snapshot [1]
  std::vector<double> section_distances;  // each left-BSP section after the pushes vs the snapshot [1]
  double first_push_time = NAN;  // onset of the earliest push that began [s] (NaN: none began)
  double last_push_end = NAN;    // end of the latest push that began [s]
  bool stopped_early = false;  // ended by horizon, recovery or the push process's max_steps, before stop.duration
  long rk4_steps = 0;        // integration steps of the run [1]
  std::vector<BspRecord> bsps;
  std::vector<ProcessPush> process_pushes;  // the push process's pushes that began
};

// run one scenario; start = snapshot (required for start "snapshot" and for recovery checks)
RunResult simulate(const Model& m, const Scenario& sc, const Snapshot* start,
                   Trajectory* traj = nullptr);

// a run paused before the step on which its first push starts (nullptr if it ends first).
// simulate_from(prefix, m, sc) then equals simulate(m, sc, start) bit for bit for every sc that
// agrees with the prefix's scenario on everything but the pushes' force, duration and shape
// and a push-relative phi_c schedule (what happens from the onset on); the sweep shares one
// prefix among such cells instead of walking the same steps again
struct RunPrefix;
std::shared_ptr<const RunPrefix> run_prefix(const Model& m, const Scenario& sc, const Snapshot* start);
RunResult simulate_from(const RunPrefix& prefix, const Model& m, const Scenario& sc);
long prefix_steps(const RunPrefix& prefix);  // RK4 steps walked to the pause

}  // namespace reinit
