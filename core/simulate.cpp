#include "core/simulate.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/drive.h"
#include "core/error.h"
#include "core/outcome.h"

namespace reinit {

// a run's outcomes are the first classes of the outcome table, with the same codes
static_assert(static_cast<int>(Outcome::walking) == static_cast<int>(OutcomeClass::walking) &&
                  static_cast<int>(Outcome::fell_forward) == static_cast<int>(OutcomeClass::fell_forward) &&
                  static_cast<int>(Outcome::fell_backward) == static_cast<int>(OutcomeClass::fell_backward) &&
                  static_cast<int>(Outcome::diverged) == static_cast<int>(OutcomeClass::diverged),
              "Outcome codes are OutcomeClass codes");
const char* outcome_name(Outcome o) { return outcome_class_name(static_cast<OutcomeClass>(o)); }

namespace {

double mean_of_tail(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  const size_t start = v.size() / 2;
  double s = 0;
  for (size_t i = start; i < v.size(); ++i) s += v[i];
  return s / static_cast<double>(v.size() - start);
}

// largest |active torque| per body weight over the step's torques: all joints, and each leg's
// joints while its foot was on the ground
void accumulate_peaks(const Terms& tm, const Discrete& d_step, double bw, RunResult& res) {
  const double* T = tm.T_r;
  res.peak_torque.hip = std::max({res.peak_torque.hip, std::fabs(T[0]) / bw, std::fabs(T[3]) / bw});
  res.peak_torque.knee = std::max({res.peak_torque.knee, std::fabs(T[1]) / bw, std::fabs(T[4]) / bw});
  res.peak_torque.ankle = std::max({res.peak_torque.ankle, std::fabs(T[2]) / bw, std::fabs(T[5]) / bw});
  for (Leg leg : {kLeft, kRight}) {
    if (!d_step.contact[leg]) continue;
    const int o = leg == kLeft ? 0 : 3;
    Peaks& ps = res.peak_torque_stance;
    ps.hip = std::max(ps.hip, std::fabs(T[o]) / bw);
    ps.knee = std::max(ps.knee, std::fabs(T[o + 1]) / bw);
    ps.ankle = std::max(ps.ankle, std::fabs(T[o + 2]) / bw);
  }
}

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
  bool step() {
    if (done_ || w_.rk4_steps() >= max_steps_) return false;
    drv_.before_step();
    const Discrete d_step = w_.disc();
    const StepEvents ev = w_.advance();
    accumulate_peaks(w_.terms(), d_step, bw_, res_);
    if (ev.diverged) return diverge();
    min_h_ = std::min(min_h_, w_.state()[ix::x2]);
    for (Leg leg : {kLeft, kRight})
      if (ev.t1[leg]) drv_.on_t1(leg);
    for (int k = 0; k < ev.n_bsp; ++k) drv_.on_bsp(step_bsp(ev, k));
    if (traj_ && w_.rk4_steps() % every_ == 0) record();
    if (ev.fell && res_.outcome == Outcome::walking && fall()) return end();
    if (res_.outcome != Outcome::walking) return true;  // on the ground: only the clock runs on
    if (drv_.process_finished()) return stop_early();   // the push process's max_steps walked
    const bool pushes_over = drv_.pushes_over();
    const int before_left = pushes_over ? count_after_push(ev) : -1;
    if (ev.left_bsp && before_left >= 0 && start_ && !drv_.schedule_pending() && recovered(before_left))
      return stop_early();
    if (sc_->stop.horizon >= 0 && pushes_over && bsp_after_ >= sc_->stop.horizon) return stop_early();
    return true;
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
  RunResult res_;
  double min_h_ = 0, bw_ = 1;
  long max_steps_ = 0;
  int every_ = 1, bsp_after_ = 0;
  int fall_bsps_ = -1;  // BSPs before the fall or divergence
  int streak_ = 0, streak_start_ = -1;  // successive left-BSP sections near the snapshot
  bool done_ = false;
};

RunResult Run::finish() const {
  RunResult res = res_;
  const State& x = w_.state();
  drv_.push_times(res.first_push_time, res.last_push_end);
  res.t_end = w_.t();
  res.rk4_steps = w_.rk4_steps();
  res.n_bsps = static_cast<int>(w_.bsps().size());
  res.bsps_after_push = bsp_after_;
  // the gait's BSPs: after a fall (stop_on_fall false) the feet chatter on the ground
  size_t gait_bsps = w_.bsps().size();
  if (res.outcome != Outcome::walking) {
    if (fall_bsps_ >= 0) gait_bsps = std::min(gait_bsps, static_cast<size_t>(fall_bsps_));
    res.fall_step = static_cast<int>(gait_bsps);
    res.steps_to_recover = -1;  // whatever it looked like on the way, it did not recover
  }
  res.distance = std::isfinite(x[ix::x1]) ? x[ix::x1] - w_.x1_start() : NAN;
  res.mean_speed = res.t_end > 0 ? res.distance / res.t_end : 0.0;
  res.min_hip_height = min_h_;
  res.bsps = w_.bsps();
  res.process_pushes = drv_.process_pushes();
  std::vector<double> periods, lengths, knees;
  for (size_t i = 0; i < gait_bsps; ++i) {
    if (i > 0) periods.push_back(res.bsps[i].t - res.bsps[i - 1].t);
    if (std::isfinite(res.bsps[i].step_length)) lengths.push_back(res.bsps[i].step_length);
    knees.push_back(res.bsps[i].phi);
  }
  res.step_period = mean_of_tail(periods);
  res.step_length = mean_of_tail(lengths);
  res.knee_at_bsp = mean_of_tail(knees);
  return res;
}

}  // namespace

// owns copies of the model and scenario it was walked with, so the paused run's pointers stay
// valid for as long as the prefix is kept
struct RunPrefix {
  Model m;
  Scenario sc;
  std::optional<Run> run;
};

RunResult simulate(const Model& m, const Scenario& sc, const Snapshot* start, Trajectory* traj) {
  Run r(m, sc, start, traj);
  while (r.step()) {
  }
  return r.finish();
}

std::shared_ptr<const RunPrefix> run_prefix(const Model& m, const Scenario& sc, const Snapshot* start) {
  auto p = std::make_shared<RunPrefix>();
  p->m = m;
  p->sc = sc;
  p->run.emplace(p->m, p->sc, start, nullptr);
  for (;;) {
    const long on = p->run->first_onset();
    if (on >= 0 && p->run->rk4_steps() == on) return p;  // paused before the push's first step
    if (!p->run->step()) return nullptr;                  // ended (or fell) before any push
  }
}

RunResult simulate_from(const RunPrefix& prefix, const Model& m, const Scenario& sc) {
  Run r(*prefix.run, m, sc);
  if (r.rk4_steps() > r.max_steps()) throw ConfigError("stop.duration", "shorter than the shared prefix");
  while (r.step()) {
  }
  return r.finish();
}

long prefix_steps(const RunPrefix& prefix) { return prefix.run ? prefix.run->rk4_steps() : 0; }

}  // namespace reinit
