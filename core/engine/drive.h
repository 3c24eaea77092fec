// The scenario's drive of a run between steps: each push resolved to integration steps (from an
// absolute time or from a BSP of a leg), the force on the hip for the coming step, the state
// perturbations (a jump of the state before the step they fall on), and the phi_c
// schedule advanced at every BSP; the random push process (drawn at each BSP) and the phi_c
// policy (at a push's onset or a posture-neuron onset t1).
#pragma once

#include <cmath>
#include <vector>

#include "core/engine/walker.h"
#include "core/model/scenario.h"

namespace reinit {

// y* at each leg's first posture-neuron onset of a stride walked from the snapshot, no push
void steady_observables(const Model& m, const Snapshot& s, double dt, Observables out[2]);
void prepare_policy(PhiPolicy& p, const Model& m, const Snapshot& s, double dt);

class Drive {
 public:
  // sets the walker's phi_c for its first step (a start-relative schedule's first value, or
  // phi_c_normal); step_period [s] is the steady gait's, for onsets given as a phase
  // start (may be null) gives a linear policy its steady observables when the scenario does not
  Drive(const Scenario& sc, Walker& w, double step_period, const Snapshot* start = nullptr);

  // continue a paused run with another scenario that agrees with it up to this step (the
  // pushes' durations may differ: they matter from the onset on)
  void rebind(const Scenario& sc, Walker& w);

  // earliest resolved push onset [steps], -1 if none is resolved yet
  long first_onset() const;

  // force and phi_c for the coming step
  void before_step();
  // a BSP of the last step: resolve BSP-relative onsets, draw the process's push, advance the
  // schedule
  void on_bsp(const BspRecord& r);
  // a posture-neuron onset t1 of `leg` in the last step (a linear policy sets phi_c)
  void on_t1(Leg leg);
  // the walker fell: it meets no more pushes of the process
  void close_process() { proc_open_ = false; }
  // the process has reached its max_steps BSPs
  bool process_finished() const;
  // the process's pushes that began by the current step
  std::vector<ProcessPush> process_pushes() const;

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
  // one state perturbation resolved to integration steps: the state jumps before step `on`
  struct KickSteps {
    long on = -1;
    double delay = 0;  // after its BSP, the phase included [s]
    State jump = State::Zero();
  };
  // one push of the process: force on steps [on, on + len)
  struct ProcSteps {
    long on = 0, len = 0;  // a kick: len 1 (the step it lands before), no force
    double force = 0;      // a kick: its signed size
    bool kick = false;
    int bsp = 0;  // the process BSP it followed (0: the start)
  };

  long to_step(double t) const;
  void set_lengths();  // the pushes' lengths and the perturbations' jumps, from the scenario
  bool onset_at(const Onset& o, const BspRecord& r) const;
  void start_schedule();
  void process_bsp(int k, Leg leg, double t);
  double force_at(long n, long on, long len, PushShape shape, double force) const;
  void sensed(double impulse, long on);

  const Scenario* sc_;
  Walker* w_;
  std::vector<PushSteps> ps_;
  std::vector<KickSteps> ks_;
  double normal_ = 0;
  int sched_pos_ = -1;  // -1 not started, >= 0 index in force, -2 finished
  double step_period_ = NAN;
  std::vector<ProcSteps> proc_;
  size_t proc_first_ = 0;  // pushes before it have ended
  bool proc_open_ = true;
  int proc_bsps_ = 0;         // process BSPs so far (the start included)
  double last_bsp_t_ = 0;     // time of the last BSP (the start's: 0) [s]
  double sensed_impulse_ = 0;  // pushes begun since the last BSP [N s]
  long sensed_on_ = -1;        // onset step of the first of them (-1: none)
  PhiPolicy policy_;          // with its steady observables
  State kick_unit_ = State::Zero();  // a kick process's unit jump (scaled_unit)
};

}  // namespace reinit
