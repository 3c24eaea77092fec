#include "core/engine/drive.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace reinit {

void steady_observables(const Model& m, const Snapshot& s, double dt, Observables out[2]) {
  Walker w(m, dt);
  w.start_from(s);
  bool seen[2] = {false, false};
  const long most = std::lround(3.0 * s.period / dt) + 10;  // two strides and then some
  for (long n = 0; n < most && !(seen[0] && seen[1]); ++n) {
    const StepEvents ev = w.advance();
    if (ev.diverged || ev.fell) break;
    for (Leg leg : {kLeft, kRight})
      if (ev.t1[leg] && !seen[leg]) {
        out[leg] = policy_observables(w.state(), leg);
        seen[leg] = true;
      }
  }
  if (!seen[0] || !seen[1])
    throw std::runtime_error("the steady gait shows no posture-neuron onset of each leg within two strides");
}

void prepare_policy(PhiPolicy& p, const Model& m, const Snapshot& s, double dt) {
  if (p.type != PolicyType::linear || p.steady_set) return;
  steady_observables(m, s, dt, p.steady);
  p.steady_set = true;
}

Drive::Drive(const Scenario& sc, Walker& w, double step_period, const Snapshot* start)
    : sc_(&sc), w_(&w), ps_(sc.pushes.size()), ks_(sc.perturb.size()), step_period_(step_period),
      policy_(sc.phi_c_policy) {
  const auto resolve = [&](const Onset& o, long& on, double& delay) {
    if (o.after == OnsetRef::time) on = to_step(o.time);
    delay = o.phase > 0 ? o.delay + o.phase * step_period : o.delay;
  };
  for (size_t i = 0; i < sc.pushes.size(); ++i) resolve(sc.pushes[i].onset, ps_[i].on, ps_[i].delay);
  for (size_t i = 0; i < sc.perturb.size(); ++i) resolve(sc.perturb[i].onset, ks_[i].on, ks_[i].delay);
  set_lengths();
  normal_ = sc.model.posture.phi_c_normal;
  const PhiSchedule& ph = sc.phi_c_schedule;
  if (ph.reference == ScheduleRef::start && !ph.values.empty()) {
    start_schedule();
  } else {
    w_->disc().phi_c = normal_;
  }
  if (policy_.type == PolicyType::linear && !policy_.steady_set && start)
    prepare_policy(policy_, w.model(), *start, sc.dt);
  if (sc.push_process.kind == ProcessKind::kick) kick_unit_ = scaled_unit(sc.push_process.kick.direction, sc.push_process.kick.scale);
  if (sc.push_process.active()) {
    proc_.reserve(static_cast<size_t>(std::min(sc.push_process.max_steps, 4096)));
    process_bsp(0, kLeft, 0.0);  // the start is the snapshot's left BSP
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
  for (const KickSteps& k : ks_)
    if (k.on >= 0 && (first < 0 || k.on < first)) first = k.on;
  for (const ProcSteps& p : proc_)
    if (first < 0 || p.on < first) first = p.on;
  return first;
}

long Drive::to_step(double t) const { return static_cast<long>(std::ceil(t / sc_->dt - 1e-9)); }

void Drive::set_lengths() {
  for (size_t i = 0; i < ps_.size(); ++i)
    ps_[i].len = std::max(1L, std::lround(sc_->pushes[i].duration / sc_->dt));
  for (size_t i = 0; i < ks_.size(); ++i) ks_[i].jump = perturbation_jump(sc_->perturb[i]);
}

// a BSP-relative onset counts from this BSP
bool Drive::onset_at(const Onset& o, const BspRecord& r) const {
  const bool kind = o.after == OnsetRef::any_bsp || (o.after == OnsetRef::left_bsp && r.leg == kLeft) ||
                    (o.after == OnsetRef::right_bsp && r.leg == kRight);
  if (!kind) return false;
  const int count = o.after == OnsetRef::any_bsp ? r.index : w_->bsp_count(r.leg) - 1;
  return count == o.index;
}

void Drive::start_schedule() {
  sched_pos_ = 0;
  w_->disc().phi_c = sc_->phi_c_schedule.values[0];
}

// the force of a push on step n of [on, on + len): square, or a half sine at the step's middle
double Drive::force_at(long n, long on, long len, PushShape shape, double force) const {
  if (shape == PushShape::square) return force;
  const double phase = (static_cast<double>(n - on) + 0.5) / static_cast<double>(len);
  return force * std::sin(kPi * phase);
}

// a push begins on step `on` with this impulse: a table policy sets phi_c for the coming BSP
void Drive::sensed(double impulse, long on) {
  if (policy_.type != PolicyType::table) return;
  if (sensed_on_ < 0) sensed_on_ = on;
  sensed_impulse_ += impulse;
  const double phase = std::isfinite(step_period_) ? (static_cast<double>(sensed_on_) * sc_->dt - last_bsp_t_) / step_period_ : 0.0;
  w_->disc().phi_c = table_phi_c(policy_, sensed_impulse_, phase);
}

void Drive::before_step() {
  const long n = w_->rk4_steps();
  const PhiSchedule& ph = sc_->phi_c_schedule;
  double F = 0.0;
  for (size_t i = 0; i < ps_.size(); ++i) {
    const PushSteps& p = ps_[i];
    if (p.on < 0 || n < p.on || n >= p.on + p.len) continue;
    const Push& push = sc_->pushes[i];
    F += force_at(n, p.on, p.len, push.shape, push.force);
    if (n != p.on) continue;
    // a push-relative schedule starts at its push's onset
    if (ph.reference == ScheduleRef::push && static_cast<int>(i) == ph.push && !ph.values.empty()) start_schedule();
    sensed(push_impulse(push.shape, push.force, p.len, sc_->dt), n);
  }
  while (proc_first_ < proc_.size() && n >= proc_[proc_first_].on + proc_[proc_first_].len) ++proc_first_;
  const PushShape shape = sc_->push_process.shape;
  for (size_t i = proc_first_; i < proc_.size(); ++i) {
    const ProcSteps& p = proc_[i];
    if (n < p.on || n >= p.on + p.len) continue;
    if (p.kick) {
      w_->kick(p.force * kick_unit_);
      continue;
    }
    F += force_at(n, p.on, p.len, shape, p.force);
    if (n == p.on) sensed(push_impulse(shape, p.force, p.len, sc_->dt), n);
  }
  w_->disc().push = -F;  // a positive push acts backward on the hip
  for (const KickSteps& k : ks_)
    if (k.on == n) w_->kick(k.jump);
}

// the process at its k-th BSP (0: the start): a push with probability p
void Drive::process_bsp(int k, Leg leg, double t) {
  const PushProcess& pp = sc_->push_process;
  ++proc_bsps_;
  if (!proc_open_ || k >= pp.max_steps) return;
  const bool kind = pp.after == ProcessAfter::any_bsp || (pp.after == ProcessAfter::left_bsp && leg == kLeft) ||
                    (pp.after == ProcessAfter::right_bsp && leg == kRight);
  if (!kind) return;
  const ProcessDraw d = draw_push(pp, static_cast<std::uint32_t>(k), step_period_);
  if (!d.arrives) return;
  ProcSteps s;
  s.on = std::max(to_step(t + d.delay), w_->rk4_steps());
  s.kick = pp.kind == ProcessKind::kick;
  s.len = s.kick ? 1 : std::max(1L, std::lround(pp.duration / sc_->dt));
  s.force = d.force;
  s.bsp = k;
  proc_.push_back(s);
}

void Drive::on_bsp(const BspRecord& r) {
  for (size_t i = 0; i < ps_.size(); ++i) {
    const Onset& o = sc_->pushes[i].onset;
    if (ps_[i].on < 0 && o.after != OnsetRef::time && onset_at(o, r))
      ps_[i].on = std::max(to_step(r.t + ps_[i].delay), w_->rk4_steps());
  }
  for (size_t i = 0; i < ks_.size(); ++i) {
    const Onset& o = sc_->perturb[i].onset;
    if (ks_[i].on < 0 && o.after != OnsetRef::time && onset_at(o, r))
      ks_[i].on = std::max(to_step(r.t + ks_[i].delay), w_->rk4_steps());
  }
  if (sc_->push_process.active()) process_bsp(r.index + 1, r.leg, r.t);
  last_bsp_t_ = r.t;
  sensed_on_ = -1;
  sensed_impulse_ = 0;
  if (policy_.type == PolicyType::table) w_->disc().phi_c = normal_;  // no push sensed yet in this step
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

void Drive::on_t1(Leg leg) {
  if (policy_.type != PolicyType::linear || !policy_.steady_set) return;
  w_->disc().phi_c = linear_phi_c(policy_, normal_, w_->state(), leg);
}

bool Drive::process_finished() const {
  return sc_->push_process.active() && proc_bsps_ > sc_->push_process.max_steps;
}

std::vector<ProcessPush> Drive::process_pushes() const {
  std::vector<ProcessPush> out;
  for (const ProcSteps& p : proc_)
    if (p.on < w_->rk4_steps())
      out.push_back({p.bsp, static_cast<double>(p.on) * sc_->dt, p.force, p.kick ? 0.0 : static_cast<double>(p.len) * sc_->dt});
  return out;
}

bool Drive::pushes_over() const {
  if (sc_->push_process.active() && proc_open_ && !process_finished()) return false;
  for (const PushSteps& p : ps_)
    if (p.on < 0 || w_->rk4_steps() < p.on + p.len) return false;
  for (const KickSteps& k : ks_)
    if (k.on < 0 || w_->rk4_steps() <= k.on) return false;
  for (size_t i = proc_first_; i < proc_.size(); ++i)
    if (w_->rk4_steps() < proc_[i].on + proc_[i].len) return false;
  return true;
}

void Drive::push_times(double& first, double& last_end) const {
  first = last_end = NAN;
  const auto take = [&](long on_step, long len) {
    if (on_step < 0 || on_step >= w_->rk4_steps()) return;  // not begun by the current step
    const double on = static_cast<double>(on_step) * sc_->dt, end = static_cast<double>(on_step + len) * sc_->dt;
    if (std::isnan(first) || on < first) first = on;
    if (std::isnan(last_end) || end > last_end) last_end = end;
  };
  for (const PushSteps& p : ps_) take(p.on, p.len);
  for (const KickSteps& k : ks_) take(k.on, 0);
  for (const ProcSteps& p : proc_) take(p.on, p.len);
}

bool Drive::schedule_pending() const {
  return sched_pos_ >= 0 || (sched_pos_ == -1 && !sc_->phi_c_schedule.values.empty());
}

}  // namespace reinit
