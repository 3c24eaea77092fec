#include "core/drive.h"

#include <algorithm>
#include <cmath>

namespace reinit {

Drive::Drive(const Scenario& sc, Walker& w, double step_period) : sc_(&sc), w_(&w), ps_(sc.pushes.size()) {
  for (size_t i = 0; i < sc.pushes.size(); ++i) {
    const Onset& o = sc.pushes[i].onset;
    if (o.after == OnsetRef::time) ps_[i].on = to_step(o.time);
    ps_[i].delay = o.phase > 0 ? o.delay + o.phase * step_period : o.delay;
  }
  set_lengths();
  normal_ = sc.model.posture.phi_c_normal;
  const PhiSchedule& ph = sc.phi_c_schedule;
  if (ph.reference == ScheduleRef::start && !ph.values.empty()) {
    start_schedule();
  } else {
    w_->disc().phi_c = normal_;
  }
}

void Drive::rebind(const Scenario& sc, Walker& w) {
  sc_ = &sc;
  w_ = &w;
  set_lengths();
}

long Drive::first_onset() const {
  long first = -1;
  for (const PushSteps& p : ps_)
    if (p.on >= 0 && (first < 0 || p.on < first)) first = p.on;
  return first;
}

long Drive::to_step(double t) const { return static_cast<long>(std::ceil(t / sc_->dt - 1e-9)); }

void Drive::set_lengths() {
  for (size_t i = 0; i < ps_.size(); ++i)
    ps_[i].len = std::max(1L, std::lround(sc_->pushes[i].duration / sc_->dt));
}

void Drive::start_schedule() {
  sched_pos_ = 0;
  w_->disc().phi_c = sc_->phi_c_schedule.values[0];
}

void Drive::before_step() {
  const long n = w_->rk4_steps();
  const PhiSchedule& ph = sc_->phi_c_schedule;
  double F = 0.0;
  for (size_t i = 0; i < ps_.size(); ++i) {
    const PushSteps& p = ps_[i];
    if (p.on < 0 || n < p.on || n >= p.on + p.len) continue;
    const Push& push = sc_->pushes[i];
    if (push.shape == PushShape::square) {
      F += push.force;
    } else {
      const double phase = (static_cast<double>(n - p.on) + 0.5) / static_cast<double>(p.len);
      F += push.force * std::sin(kPi * phase);
    }
    // a push-relative schedule starts at its push's onset
    if (n == p.on && ph.reference == ScheduleRef::push && static_cast<int>(i) == ph.push && !ph.values.empty())
      start_schedule();
  }
  w_->disc().push = -F;  // a positive push acts backward on the hip
}

void Drive::on_bsp(const BspRecord& r) {
  for (size_t i = 0; i < ps_.size(); ++i) {
    const Onset& o = sc_->pushes[i].onset;
    if (ps_[i].on >= 0 || o.after == OnsetRef::time) continue;
    const bool kind = o.after == OnsetRef::any_bsp || (o.after == OnsetRef::left_bsp && r.leg == kLeft) ||
                      (o.after == OnsetRef::right_bsp && r.leg == kRight);
    if (!kind) continue;
    const int count = o.after == OnsetRef::any_bsp ? r.index : w_->bsp_count(r.leg) - 1;
    if (count == o.index) ps_[i].on = std::max(to_step(r.t + ps_[i].delay), w_->rk4_steps());
  }
  if (sched_pos_ < 0) return;
  ++sched_pos_;
  const auto& v = sc_->phi_c_schedule.values;
  if (sched_pos_ < static_cast<int>(v.size())) {
    w_->disc().phi_c = v[sched_pos_];
  } else {
    w_->disc().phi_c = normal_;
    sched_pos_ = -2;  // finished
  }
}

bool Drive::pushes_over() const {
  for (const PushSteps& p : ps_)
    if (p.on < 0 || w_->rk4_steps() < p.on + p.len) return false;
  return true;
}

void Drive::push_times(double& first, double& last_end) const {
  first = last_end = NAN;
  for (const PushSteps& p : ps_) {
    if (p.on < 0 || p.on >= w_->rk4_steps()) continue;  // not begun by the current step
    const double on = static_cast<double>(p.on) * sc_->dt, end = static_cast<double>(p.on + p.len) * sc_->dt;
    if (std::isnan(first) || on < first) first = on;
    if (std::isnan(last_end) || end > last_end) last_end = end;
  }
}

bool Drive::schedule_pending() const {
  return sched_pos_ >= 0 || (sched_pos_ == -1 && !sc_->phi_c_schedule.values.empty());
}

}  // namespace reinit
