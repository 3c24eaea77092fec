#include "core/engine/simulate.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/engine/run.h"
#include "core/io/error.h"
#include "core/model/outcome.h"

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

}  // namespace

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
