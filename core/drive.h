// The scenario's drive of a run between steps: each push resolved to integration steps (from an
// absolute time or from a BSP of a leg), the force on the hip for the coming step, and the phi_c
// schedule advanced at every BSP.
#pragma once

#include <vector>

#include "core/scenario.h"
#include "core/walker.h"

namespace reinit {

class Drive {
 public:
  // sets the walker's phi_c for its first step (a start-relative schedule's first value, or
  // phi_c_normal); step_period [s] is the steady gait's, for onsets given as a phase
  Drive(const Scenario& sc, Walker& w, double step_period);

  // continue a paused run with another scenario that agrees with it up to this step (the
  // pushes' durations may differ: they matter from the onset on)
  void rebind(const Scenario& sc, Walker& w);

  // earliest resolved push onset [steps], -1 if none is resolved yet
  long first_onset() const;

  // force and phi_c for the coming step
  void before_step();
  // a BSP of the last step: resolve BSP-relative onsets, advance the schedule
  void on_bsp(const BspRecord& r);

  // every push has started and ended by the end of the current step
  bool pushes_over() const;
  // onset of the earliest and end of the latest push that has begun [s] (NaN if none has)
  void push_times(double& first, double& last_end) const;
  // a phi_c schedule is set and not yet finished
  bool schedule_pending() const;

 private:
  // one push resolved to integration steps: force applies on steps [on, on + len)
  struct PushSteps {
    long on = -1;
    long len = 0;
    double delay = 0;  // after its BSP, the phase included [s]
  };

  long to_step(double t) const;
  void set_lengths();
  void start_schedule();

  const Scenario* sc_;
  Walker* w_;
  std::vector<PushSteps> ps_;
  double normal_ = 0;
  int sched_pos_ = -1;  // -1 not started, >= 0 index in force, -2 finished
};

}  // namespace reinit
