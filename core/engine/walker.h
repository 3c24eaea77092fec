// The per-run Data of a walker: continuous and discrete state, the RK4 stepper with its
// buffers, and the events checked between steps (touchdown with interpolated anchor, release,
// BSP per leg (eq 1.3), posture-neuron onset t1, fall and divergence).
#pragma once

#include <cmath>
#include <vector>

#include "core/model/model.h"
#include "core/model/params.h"
#include "core/model/state.h"
#include "core/physics/dynamics.h"
#include "core/physics/lanes.h"

namespace reinit {

// what the paper's section 4 analysis needs per BSP
struct BspRecord {
  int index = 0;            // BSP count since the start of the run (both legs) [1]
  Leg leg = kLeft;
  double t = 0;             // t2: BSP time, interpolated within the step [s]
  double phi = 0;           // phi_2: knee angle at the BSP [rad]
  double t1 = NAN;          // onset of the ipsilateral posture neuron before this BSP [s]
  double phi1 = NAN;        // phi_1: knee angle at t1 [rad]
  double hip_speed = 0;     // xd1 at the BSP [m/s]
  double step_length = NAN;  // this touchdown x minus the other foot's last touchdown x [m]
  double phi_c = 0;         // knee target in force during the approach [rad]
};

// the full state right after the step on which a left BSP was detected: starting a run from it
// continues that run exactly; `section` is the state at the refined crossing (Poincare section)
struct Snapshot {
  State x = State::Zero();
  Discrete disc;
  double last_touchdown[2] = {NAN, NAN};  // x of each foot's last touchdown [m]
  double pending_t1[2] = {NAN, NAN};      // posture-neuron onsets awaiting their BSP, as
  double pending_phi1[2] = {NAN, NAN};    // times relative to the snapshot [s] and knee [rad]
  State section = State::Zero();
  double dt = 0;         // step the snapshot was taken with [s]
  int strides = 0;       // left BSPs walked before it was accepted [1]
  double residual = 0;   // max-norm distance between the last two sections [1]
  double period = 0;     // time between the last two left BSPs [s]
  double time = 0;       // simulated time from the start state [s]
  bool converged = false;
};

// distance between two section states: max-norm over all components but x1, with the hip
// height x2 taken above the terrain at x1
double section_distance(const GroundParams& g, const State& a, const State& b);

struct StepEvents {
  int n_bsp = 0;
  bool left_bsp = false;
  bool t1[2] = {false, false};  // a posture neuron's onset t1 in the step, per leg
  bool fell = false;
  bool diverged = false;
};

class Walker {
 public:
  Walker(const Model& m, double dt);

  void start_initial(const StartParams& s);
  void start_from(const Snapshot& s);

  // one RK4 step with the discrete state as set, then the events
  StepEvents advance();

  // advance() in parts, for a batch that integrates many walkers in lockstep (core/engine/batch):
  // begin_step() (the state before the step kept), the step, then events() exactly as advance()
  // runs them
  void begin_step();
  StepEvents events();  // after the step
  // the same for a batch that keeps the walkers' states in its lanes between events (core/engine/batch):
  // begin_lane_step() before the batch's step; then a step no event test can fire on
  // (guards_lanes) is only counted(), and one where they may takes its start and end states from
  // the lanes (stepped_from(), then events()); sync() takes the lane's state before anything
  // else reads the walker's (the run's end)
  void begin_lane_step() { step_disc_ = disc_; }
  // a jump of the state (a perturbation) before the coming step: advance()/begin_step() add it
  // to the walker's state, a batch adds it to the lane's (take_kick) before its step
  void kick(const State& jump) {
    kick_ += jump;
    kicked_ = true;
  }
  void take_kick(double* x, int lane, int width) {
    if (!kicked_) return;
    for (int i = 0; i < kStateSize; ++i) x[i * width + lane] += kick_[i];
    kick_.setZero();
    kicked_ = false;
  }
  void counted() { ++n_; }
  void stepped_from(const double* x0, const double* x, int lane, int width);
  void sync(const double* x, int lane, int width);

  // right after a step with a left BSP: the state at the crossing, by RK4 substeps from the
  // step's start with the secant method on the ankle height
  State left_bsp_section();

  Snapshot snapshot() const;  // valid right after a step with a left BSP

  const Model& model() const { return *m_; }
  // change the model between steps (a continuation start ramps parameters this way)
  void set_model(const Model& m) { m_ = &m; }
  double dt() const { return dt_; }
  long rk4_steps() const { return n_; }  // integration steps since the start [1]
  double t() const { return static_cast<double>(n_) * dt_; }
  const State& state() const { return x_; }
  Discrete& disc() { return disc_; }
  const Discrete& disc() const { return disc_; }
  const Terms& terms() const { return terms_; }  // at the start of the last step
  const std::vector<BspRecord>& bsps() const { return bsps_; }
  int bsp_count(Leg leg) const { return leg_count_[leg]; }
  double x1_start() const { return x1_start_; }
  bool fell_forward() const;  // direction of a fall from the hip relative to the support

 private:
  // one RK4 step of h from x with the discrete state d (the width-1 batch); terms of the first stage
  void rk4(State& x, const Discrete& d, double h, Terms* terms);
  void touchdown_or_release(StepEvents& ev);

  const Model* m_;
  double dt_;
  double work_[rk4_work_size(1)];
  State x_, prev_;
  State kick_ = State::Zero();  // a jump not yet added (kick)
  bool kicked_ = false;
  Discrete disc_, step_disc_;
  Terms terms_;
  long n_ = 0;
  double x1_start_ = 0;
  double last_touchdown_[2] = {NAN, NAN};
  double pending_t1_[2] = {NAN, NAN}, pending_phi1_[2] = {NAN, NAN};
  int leg_count_[2] = {0, 0};
  std::vector<BspRecord> bsps_;
};

}  // namespace reinit
