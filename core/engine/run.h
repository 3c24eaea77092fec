// One run of a scenario between steps (the scalar engine's state of a run; the batch engine,
// core/engine/batch, keeps one per lane): the walker, the drive, the stop rules and what the run
// reports. Internal to core: simulate.cpp and batch.cpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/engine/drive.h"
#include "core/engine/simulate.h"
#include "core/io/error.h"

namespace reinit {

// largest |active torque| per body weight over the step's torques: all joints, and each leg's
// joints while its foot was on the ground
void accumulate_peaks(const Terms& tm, const Discrete& d_step, double bw, RunResult& res);

// the state of one run between steps; copyable, so a run paused before its first push can be
// resumed by every scenario that agrees with it up to there
class Run {
 public:
  Run(const Model& m, const Scenario& sc, const Snapshot* start, Trajectory* traj)
      : m_(&m), sc_(&sc), start_(start), traj_(traj), w_(m, sc.dt),
        drv_(init_walker(w_, sc, start), w_, start ? 0.5 * start->period : NAN, start) {
    if (traj_) traj_->reset();
    min_h_ = w_.state()[ix::x2];
    limits();
  }

  Run(const Run& paused, const Model& m, const Scenario& sc) : Run(paused) {
    m_ = &m;
    sc_ = &sc;
    traj_ = nullptr;
    w_.set_model(m);
    drv_.rebind(sc, w_);
    limits();
  }

  long rk4_steps() const { return w_.rk4_steps(); }
  long first_onset() const { return drv_.first_onset(); }
  long max_steps() const { return max_steps_; }

  // one step and its events; false once the run has ended
  bool step() { return begin_step() && end_step(w_.advance()); }

  // step() in parts, for the batch engine (core/engine/batch): the drive before the step (false once
  // the run has ended), then the walker's step (advance(), or a batch's), then its events
  bool begin_step() {
    if (done_ || w_.rk4_steps() >= max_steps_) return false;
    drv_.before_step();
    d_step_ = w_.disc();
    return true;
  }
  // (tracked: the batch's lanes keep the peaks and the lowest hip height, core/physics/lanes.h LaneTrack)
  bool end_step(const StepEvents& ev, bool tracked = false) {
    if (!tracked) accumulate_peaks(w_.terms(), d_step_, bw_, res_);
    if (ev.diverged) return diverge();
    if (!tracked) min_h_ = std::min(min_h_, w_.state()[ix::x2]);
    for (Leg leg : {kLeft, kRight})
      if (ev.t1[leg]) drv_.on_t1(leg);
    for (int k = 0; k < ev.n_bsp; ++k) drv_.on_bsp(step_bsp(ev, k));
    if (traj_ && w_.rk4_steps() % every_ == 0) record();
    if (ev.fell && res_.outcome == Outcome::walking && fall()) return end();
    if (res_.outcome != Outcome::walking) return true;  // on the ground: only the clock runs on
    if (drv_.process_finished()) return stop_early();   // the push process's max_steps walked
    const bool pushes_over = drv_.pushes_over();
    const int before_left = pushes_over && ev.n_bsp > 0 ? count_after_push(ev) : -1;  // (none: nothing to count)
    if (ev.left_bsp && before_left >= 0 && start_ && !drv_.schedule_pending() && recovered(before_left))
      return stop_early();
    if (sc_->stop.horizon >= 0 && pushes_over && bsp_after_ >= sc_->stop.horizon) return stop_early();
    return true;
  }
  Walker& walker() { return w_; }
  // the peaks (hip, knee, ankle; the same in stance) and the lowest hip height so far, out to a
  // batch's lanes when it takes the run and back before it ends it
  void get_track(double peak[6], double& min_h) const {
    const Peaks* p[2] = {&res_.peak_torque, &res_.peak_torque_stance};
    for (int k = 0; k < 2; ++k) peak[3 * k] = p[k]->hip, peak[3 * k + 1] = p[k]->knee, peak[3 * k + 2] = p[k]->ankle;
    min_h = min_h_;
  }
  void set_track(const double peak[6], double min_h) {
    Peaks* p[2] = {&res_.peak_torque, &res_.peak_torque_stance};
    for (int k = 0; k < 2; ++k) p[k]->hip = peak[3 * k], p[k]->knee = peak[3 * k + 1], p[k]->ankle = peak[3 * k + 2];
    min_h_ = min_h;
  }

  RunResult finish() const;

 private:
  // start the walker (before the drive, which sets its phi_c); returns sc for the drive
  static const Scenario& init_walker(Walker& w, const Scenario& sc, const Snapshot* start) {
    if (sc.start == StartKind::snapshot) {
      if (!start) throw ConfigError("start", "start 'snapshot' needs a steady-gait snapshot");
      w.start_from(*start);
    } else {
      w.start_initial(sc.initial);
    }
    return sc;
  }
  void limits() {
    max_steps_ = std::lround(sc_->stop.duration / sc_->dt);
    bw_ = m_->body_weight();
    every_ = std::max(1, sc_->output.every);
  }
  bool end() {
    done_ = true;
    return false;
  }
  bool stop_early() {
    res_.stopped_early = true;
    return end();
  }
  // the k-th of the last step's BSPs
  const BspRecord& step_bsp(const StepEvents& ev, int k) const {
    return w_.bsps()[w_.bsps().size() - static_cast<size_t>(ev.n_bsp) + static_cast<size_t>(k)];
  }
  bool diverge() {
    if (res_.outcome == Outcome::walking) {  // a fall before stays the outcome
      res_.outcome = Outcome::diverged;
      res_.fall_time = w_.t();
      fall_bsps_ = static_cast<int>(w_.bsps().size());
    }
    return end();
  }
  // classify the fall; true if the run ends with it
  bool fall() {
    res_.outcome = w_.fell_forward() ? Outcome::fell_forward : Outcome::fell_backward;
    res_.fall_time = w_.t();
    fall_bsps_ = static_cast<int>(w_.bsps().size());  // what follows is the body on the ground
    drv_.close_process();
    return sc_->stop.stop_on_fall;
  }
  void record() {
    // forces at the step's end state, with the discrete state now in force
    Terms now;
    State dx;
    rhs(*m_, w_.disc(), w_.state(), dx, &now);
    traj_->record(w_, w_.t(), now, w_.disc());
  }
  // count the step's BSPs after the last push ended (a BSP inside the push's last step does
  // not count); returns the left one's count of post-push BSPs before it (-1: none)
  int count_after_push(const StepEvents& ev) {
    double first_on, last_end;
    drv_.push_times(first_on, last_end);
    int before_left = -1;
    for (int k = 0; k < ev.n_bsp; ++k) {
      const BspRecord& r = step_bsp(ev, k);
      if (std::isfinite(last_end) && r.t < last_end) continue;
      if (r.leg == kLeft) before_left = bsp_after_;
      ++bsp_after_;
    }
    return before_left;
  }
  // recovered: recovery_strides successive left-BSP sections within the tolerance of the
  // snapshot (one close section can still be on its way out of the basin); true if the run
  // stops on it
  bool recovered(int before_left) {
    const StopParams& stop = sc_->stop;
    const double dist = section_distance(m_->params.ground, w_.left_bsp_section(), start_->section);
    res_.last_section_distance = dist;
    res_.section_distances.push_back(dist);
    if (dist < stop.recovery_tolerance) {
      if (streak_++ == 0) streak_start_ = before_left;
    } else {
      streak_ = 0;
    }
    if (streak_ < stop.recovery_strides || res_.steps_to_recover >= 0) return false;
    res_.steps_to_recover = streak_start_;
    return stop.stop_on_recovery;
  }

  const Model* m_;
  const Scenario* sc_;
  const Snapshot* start_;
  Trajectory* traj_;
  Walker w_;
  Drive drv_;
  Discrete d_step_;  // the discrete state the step ran with
  RunResult res_;
  double min_h_ = 0, bw_ = 1;
  long max_steps_ = 0;
  int every_ = 1, bsp_after_ = 0;
  int fall_bsps_ = -1;  // BSPs before the fall or divergence
  int streak_ = 0, streak_start_ = -1;  // successive left-BSP sections near the snapshot
  bool done_ = false;
};

// owns copies of the model and scenario it was walked with, so the paused run's pointers stay
// valid for as long as the prefix is kept
struct RunPrefix {
  Model m;
  Scenario sc;
  std::optional<Run> run;
};

}  // namespace reinit
