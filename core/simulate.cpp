#include "core/simulate.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "core/config_io.h"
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

void validate(const Scenario& s) {
  // step counts must fit the integration's counters
  if (s.stop.duration / s.dt > 4e12)
    throw ConfigError("stop.duration", "value " + format_number(s.stop.duration) + " is more than 4e12 steps of dt = " +
                                           format_number(s.dt));
  if (s.snapshot.min_strides > s.snapshot.max_strides)
    throw ConfigError("snapshot.min_strides", "value " + std::to_string(s.snapshot.min_strides) +
                                                  " exceeds snapshot.max_strides (" +
                                                  std::to_string(s.snapshot.max_strides) + ")");
  const auto& ph = s.phi_c_schedule;
  if (ph.reference == ScheduleRef::push && !ph.values.empty() &&
      ph.push >= static_cast<int>(s.pushes.size()))
    throw ConfigError("phi_c_schedule.push",
                      "value " + std::to_string(ph.push) + " names no push (scenario has " +
                          std::to_string(s.pushes.size()) + ")");
  for (size_t i = 0; i < s.pushes.size(); ++i)
    if (s.pushes[i].duration < s.dt)
      throw ConfigError("pushes[" + std::to_string(i) + "].duration",
                        "value " + format_number(s.pushes[i].duration) + " is shorter than dt (" +
                            format_number(s.dt) + ")");
  make_model(s.model);  // weights name known neurons
}

namespace {

// one push resolved to integration steps: force applies on steps [on, on + len)
struct PushState {
  long on = -1;
  long len = 0;
};

class Driver {
 public:
  Driver(const Scenario& sc, Walker& w) : sc_(&sc), w_(&w), ps_(sc.pushes.size()) {
    for (size_t i = 0; i < sc.pushes.size(); ++i)
      if (sc.pushes[i].onset.after == OnsetRef::time) ps_[i].on = to_step(sc.pushes[i].onset.time);
    set_lengths();
    normal_ = sc.model.posture.phi_c_normal;
    const PhiSchedule& ph = sc.phi_c_schedule;
    if (ph.reference == ScheduleRef::start && !ph.values.empty()) {
      sched_pos_ = 0;
      w_->disc().phi_c = ph.values[0];
    } else {
      w_->disc().phi_c = normal_;
    }
  }

  // continue a paused run with another scenario that agrees with it up to this step (the
  // pushes' durations may differ: they matter from the onset on)
  void rebind(const Scenario& sc, Walker& w) {
    sc_ = &sc;
    w_ = &w;
    set_lengths();
  }

  // earliest resolved push onset [steps], -1 if none is resolved yet
  long first_onset() const {
    long first = -1;
    for (const PushState& p : ps_)
      if (p.on >= 0 && (first < 0 || p.on < first)) first = p.on;
    return first;
  }

  long to_step(double t) const { return static_cast<long>(std::ceil(t / sc_->dt - 1e-9)); }

  // force and schedule for the coming step n
  void before_step() {
    const long n = w_->steps();
    double F = 0.0;
    for (size_t i = 0; i < ps_.size(); ++i) {
      const PushState& p = ps_[i];
      if (p.on < 0 || n < p.on || n >= p.on + p.len) continue;
      const Push& push = sc_->pushes[i];
      if (push.shape == PushShape::square) {
        F += push.force;
      } else {
        const double phase = (static_cast<double>(n - p.on) + 0.5) / static_cast<double>(p.len);
        F += push.force * std::sin(kPi * phase);
      }
      if (n == p.on && sc_->phi_c_schedule.reference == ScheduleRef::push &&
          static_cast<int>(i) == sc_->phi_c_schedule.push && !sc_->phi_c_schedule.values.empty()) {
        sched_pos_ = 0;
        w_->disc().phi_c = sc_->phi_c_schedule.values[0];
      }
    }
    w_->disc().push = -F;  // a positive push acts backward on the hip
  }

  void on_bsp(const BspRecord& r) {
    for (size_t i = 0; i < ps_.size(); ++i) {
      const Onset& o = sc_->pushes[i].onset;
      if (ps_[i].on >= 0 || o.after == OnsetRef::time) continue;
      const bool kind = o.after == OnsetRef::any_bsp || (o.after == OnsetRef::left_bsp && r.leg == kLeft) ||
                        (o.after == OnsetRef::right_bsp && r.leg == kRight);
      if (!kind) continue;
      const int count = o.after == OnsetRef::any_bsp ? r.index : w_->bsp_count(r.leg) - 1;
      if (count == o.index) ps_[i].on = std::max(to_step(r.t + o.delay), w_->steps());
    }
    if (sched_pos_ >= 0) {
      ++sched_pos_;
      const auto& v = sc_->phi_c_schedule.values;
      if (sched_pos_ < static_cast<int>(v.size())) {
        w_->disc().phi_c = v[sched_pos_];
      } else {
        w_->disc().phi_c = normal_;
        sched_pos_ = -2;  // finished
      }
    }
  }

  // every push has started and ended by the end of step n
  bool pushes_over() const {
    for (const PushState& p : ps_)
      if (p.on < 0 || w_->steps() < p.on + p.len) return false;
    return true;
  }
  // onset of the earliest and end of the latest resolved push [s] (NaN if none)
  void push_times(double& first, double& last_end) const {
    first = last_end = NAN;
    for (const PushState& p : ps_) {
      if (p.on < 0) continue;
      const double on = static_cast<double>(p.on) * sc_->dt, end = static_cast<double>(p.on + p.len) * sc_->dt;
      if (std::isnan(first) || on < first) first = on;
      if (std::isnan(last_end) || end > last_end) last_end = end;
    }
  }
  bool schedule_pending() const {
    return sched_pos_ >= 0 || (sched_pos_ == -1 && !sc_->phi_c_schedule.values.empty());
  }

 private:
  void set_lengths() {
    for (size_t i = 0; i < ps_.size(); ++i)
      ps_[i].len = std::max(1L, std::lround(sc_->pushes[i].duration / sc_->dt));
  }

  const Scenario* sc_;
  Walker* w_;
  std::vector<PushState> ps_;
  double normal_ = 0;
  int sched_pos_ = -1;  // -1 not started, >= 0 index in force, -2 finished
};

double mean_of_tail(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  const size_t start = v.size() / 2;
  double s = 0;
  for (size_t i = start; i < v.size(); ++i) s += v[i];
  return s / static_cast<double>(v.size() - start);
}

std::vector<std::string> trajectory_columns() {
  return {"t",       "x1",      "x2",      "x3",      "x4",      "x5",      "x6",
          "xd1",     "xd2",     "xd3",     "xd4",     "xd5",     "xd6",     "knee_l",
          "knee_r",  "ankle_lx", "ankle_ly", "ankle_rx", "ankle_ry", "u_p1",  "u_p2",
          "f_up1",   "f_up2",   "T_r1",    "T_r2",    "T_r3",    "T_r4",    "T_r5",
          "T_r6",    "T_bsp_l", "T_bsp_r", "F_g1",    "F_g2",    "F_g3",    "F_g4",
          "phi_c",   "push",    "contact_l", "contact_r"};
}

void record_row(const Walker& w, double t, const Terms& tm, const Discrete& d, Trajectory& tr) {
  const State& x = w.state();
  const Ankle al = ankle(w.model(), x, kLeft), ar = ankle(w.model(), x, kRight);
  std::vector<double> r;
  r.reserve(tr.columns.size());
  r.push_back(t);
  for (int i = 0; i < 12; ++i) r.push_back(x[i]);
  r.push_back(knee_angle(x, kLeft));
  r.push_back(knee_angle(x, kRight));
  r.push_back(al.x), r.push_back(al.y), r.push_back(ar.x), r.push_back(ar.y);
  r.push_back(x[ix::up1]), r.push_back(x[ix::up2]);
  r.push_back(relu(x[ix::up1])), r.push_back(relu(x[ix::up2]));
  for (double v : tm.T_r) r.push_back(v);
  r.push_back(tm.T_bsp[0]), r.push_back(tm.T_bsp[1]);
  for (double v : tm.F_g) r.push_back(v);
  r.push_back(d.phi_c);
  r.push_back(-d.push);
  r.push_back(d.contact[0] ? 1.0 : 0.0);
  r.push_back(d.contact[1] ? 1.0 : 0.0);
  tr.rows.push_back(std::move(r));
}

}  // namespace

namespace {

// walk on until successive left-BSP sections repeat within the tolerance
Snapshot converge(Walker& w, const SnapshotParams& sp, double t_offset) {
  Snapshot best;
  State prev_section;
  double prev_t = NAN;
  int strides = 0;
  const double t_max = 1e4;
  while (w.t() < t_max) {
    const StepEvents ev = w.advance();
    if (ev.diverged || ev.fell) break;
    if (!ev.left_bsp) continue;
    const double t_bsp = w.bsps().back().t;
    const State sec = w.left_bsp_section();
    ++strides;
    if (strides > 1) {
      const double res = section_distance(w.model().params.ground, sec, prev_section);
      Snapshot s = w.snapshot();
      s.section = sec;
      s.strides = strides;
      s.residual = res;
      s.period = t_bsp - prev_t;
      s.time = t_offset + w.t();
      s.converged = strides >= sp.min_strides && res < sp.tolerance;
      best = s;
      if (s.converged || strides >= sp.max_strides) return best;
    }
    prev_section = sec;
    prev_t = t_bsp;
  }
  best.converged = false;
  best.time = t_offset + w.t();
  best.strides = strides;
  if (strides < 2) best.residual = NAN;
  return best;
}

// numbers interpolated leaf by leaf; anything else (names, flags, readings) is taken from b
Json lerp_json(const Json& a, const Json& b, double t) {
  if (a.is_number() && b.is_number()) return (1 - t) * a.get<double>() + t * b.get<double>();
  if (a.is_object() && b.is_object()) {
    Json out = b;
    for (auto it = b.begin(); it != b.end(); ++it)
      if (a.contains(it.key())) out[it.key()] = lerp_json(a[it.key()], it.value(), t);
    return out;
  }
  if (a.is_array() && b.is_array() && !b.empty() && b[0].is_object() && b[0].contains("from") &&
      b[0].contains("to")) {
    // connection lists: each target weight ramps from the default weight of the same
    // (from, to) pair, or from 0 when the default has none
    Json out = Json::array();
    for (const Json& wb : b) {
      double w0 = 0.0;
      for (const Json& wa : a)
        if (wa.is_object() && wa.value("from", "") == wb.value("from", "") && wa.value("to", "") == wb.value("to", ""))
          w0 = wa.value("w", 0.0);
      Json e = wb;
      if (wb.contains("w") && wb["w"].is_number()) e["w"] = (1 - t) * w0 + t * wb["w"].get<double>();
      out.push_back(e);
    }
    // default connections the target lacks fade out
    for (const Json& wa : a) {
      bool found = false;
      for (const Json& wb : b)
        found = found || (wa.value("from", "") == wb.value("from", "") && wa.value("to", "") == wb.value("to", ""));
      if (!found && wa.contains("w") && wa["w"].is_number()) {
        Json e = wa;
        e["w"] = (1 - t) * wa["w"].get<double>();
        out.push_back(e);
      }
    }
    return out;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    Json out = Json::array();
    for (size_t i = 0; i < a.size(); ++i) out.push_back(lerp_json(a[i], b[i], t));
    return out;
  }
  return b;
}

}  // namespace

Snapshot make_snapshot(const Model& m, const Scenario& sc) {
  if (!sc.snapshot.continuation) {
    Walker w(m, sc.dt);
    w.start_initial(sc.initial);
    w.disc().phi_c = sc.model.posture.phi_c_normal;
    return converge(w, sc.snapshot, 0.0);
  }
  // continuation: the default model's steady gait, then every numeric model parameter moved
  // linearly to this model's over ramp_time (piecewise constant, 50 ms pieces), then on to a
  // steady gait of this model
  Scenario base = sc;
  base.model = ModelParams{};
  base.snapshot.continuation = false;
  const Model m0 = make_model(base.model);
  const Snapshot s0 = make_snapshot(m0, base);
  if (!s0.converged) return s0;
  Walker w(m0, sc.dt);
  w.start_from(s0);
  const Json j0 = to_json(base.model), j1 = to_json(sc.model);
  const long ramp = std::lround(sc.snapshot.ramp_time / sc.dt);
  const long piece = std::max(1L, std::lround(0.05 / sc.dt));
  Model cur = m0;
  for (long n = 0; n < ramp; ++n) {
    if (n % piece == 0) {
      const double t = std::min(1.0, (static_cast<double>(n) + 0.5 * static_cast<double>(piece)) / static_cast<double>(ramp));
      cur = make_model(from_json<ModelParams>(lerp_json(j0, j1, t), "model"));
      w.set_model(cur);
      w.disc().phi_c = cur.params.posture.phi_c_normal;
    }
    const StepEvents ev = w.advance();
    if (ev.diverged || ev.fell) {
      Snapshot bad;
      bad.time = s0.time + w.t();
      bad.residual = NAN;
      return bad;  // not converged: the gait was lost on the way
    }
  }
  w.set_model(m);
  w.disc().phi_c = sc.model.posture.phi_c_normal;
  return converge(w, sc.snapshot, s0.time);  // converge adds this walker's clock (ramp included)
}

namespace {

// the state of one run between steps; copyable, so a run paused before its first push can be
// resumed by every scenario that agrees with it up to there
class Run {
 public:
  Run(const Model& m, const Scenario& sc, const Snapshot* start, Trajectory* traj)
      : m_(&m), sc_(&sc), start_(start), traj_(traj), w_(m, sc.dt), drv_(init_walker(w_, sc, start), w_) {
    if (traj_) {
      traj_->columns = trajectory_columns();
      traj_->rows.clear();
    }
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

  long steps() const { return w_.steps(); }
  long first_onset() const { return drv_.first_onset(); }
  long max_steps() const { return max_steps_; }

  // one step and its events; false once the run has ended
  bool step() {
    if (done_ || w_.steps() >= max_steps_) return false;
    const Model& m = *m_;
    const StopParams& stop = sc_->stop;
    drv_.before_step();
    const Discrete d_step = w_.disc();
    const StepEvents ev = w_.advance();
    const Terms& tm = w_.terms();
    RunResult& res = res_;
    res.peak_torque.hip = std::max({res.peak_torque.hip, std::fabs(tm.T_r[0]) / bw_, std::fabs(tm.T_r[3]) / bw_});
    res.peak_torque.knee = std::max({res.peak_torque.knee, std::fabs(tm.T_r[1]) / bw_, std::fabs(tm.T_r[4]) / bw_});
    res.peak_torque.ankle = std::max({res.peak_torque.ankle, std::fabs(tm.T_r[2]) / bw_, std::fabs(tm.T_r[5]) / bw_});
    for (Leg leg : {kLeft, kRight}) {
      if (!d_step.contact[leg]) continue;
      const int o = leg == kLeft ? 0 : 3;
      Peaks& ps = res.peak_torque_stance;
      ps.hip = std::max(ps.hip, std::fabs(tm.T_r[o]) / bw_);
      ps.knee = std::max(ps.knee, std::fabs(tm.T_r[o + 1]) / bw_);
      ps.ankle = std::max(ps.ankle, std::fabs(tm.T_r[o + 2]) / bw_);
    }
    if (ev.diverged) {
      if (res.outcome == Outcome::walking) {  // a fall before stays the outcome
        res.outcome = Outcome::diverged;
        res.fall_time = w_.t();
        fall_bsps_ = static_cast<int>(w_.bsps().size());
      }
      return end();
    }
    min_h_ = std::min(min_h_, w_.state()[ix::x2]);
    for (int k = 0; k < ev.n_bsp; ++k) drv_.on_bsp(w_.bsps()[w_.bsps().size() - ev.n_bsp + k]);
    if (traj_ && w_.steps() % every_ == 0) {
      // forces at the step's end state, with the discrete state now in force
      Terms now;
      State dx;
      rhs(m, w_.disc(), w_.state(), dx, &now);
      record_row(w_, w_.t(), now, w_.disc(), *traj_);
    }
    if (ev.fell && res.outcome == Outcome::walking) {
      res.outcome = w_.fell_forward() ? Outcome::fell_forward : Outcome::fell_backward;
      res.fall_time = w_.t();
      fall_bsps_ = static_cast<int>(w_.bsps().size());  // what follows is the body on the ground
      if (stop.stop_on_fall) return end();
    }
    if (res.outcome != Outcome::walking) return true;  // on the ground: only the clock runs on
    const bool pushes_over = drv_.pushes_over();
    // BSPs after the last push ended (a BSP inside the push's last step does not count); the
    // left one's count of post-push BSPs before it
    int before_left = -1;
    if (pushes_over) {
      double first_on, last_end;
      drv_.push_times(first_on, last_end);
      for (int k = 0; k < ev.n_bsp; ++k) {
        const BspRecord& r = w_.bsps()[w_.bsps().size() - ev.n_bsp + k];
        if (std::isfinite(last_end) && r.t < last_end) continue;
        if (r.leg == kLeft) before_left = bsp_after_;
        ++bsp_after_;
      }
    }
    if (ev.left_bsp && before_left >= 0 && start_ && !drv_.schedule_pending()) {
      // recovered: recovery_strides successive left-BSP sections within the tolerance of the
      // snapshot (one close section can still be on its way out of the basin)
      const double dist = section_distance(m.params.ground, w_.left_bsp_section(), start_->section);
      res.last_section_distance = dist;
      res.section_distances.push_back(dist);
      if (dist < stop.recovery_tolerance) {
        if (streak_++ == 0) streak_start_ = before_left;
      } else {
        streak_ = 0;
      }
      if (streak_ >= stop.recovery_strides && res.steps_to_recover < 0) {
        res.steps_to_recover = streak_start_;
        if (stop.stop_on_recovery) {
          res.stopped_early = true;
          return end();
        }
      }
    }
    if (stop.horizon >= 0 && pushes_over && bsp_after_ >= stop.horizon) {
      res.stopped_early = true;
      return end();
    }
    return true;
  }

  RunResult finish() {
    RunResult res = res_;
    const State& x = w_.state();
    drv_.push_times(res.first_push_time, res.last_push_end);
    res.t_end = w_.t();
    res.rk4_steps = w_.steps();
    res.steps = static_cast<int>(w_.bsps().size());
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

 private:
  // start the walker (before the driver, which sets its phi_c); returns sc for the driver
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

  const Model* m_;
  const Scenario* sc_;
  const Snapshot* start_;
  Trajectory* traj_;
  Walker w_;
  Driver drv_;
  RunResult res_;
  double min_h_ = 0, bw_ = 1;
  long max_steps_ = 0;
  int every_ = 1, bsp_after_ = 0;
  int fall_bsps_ = -1;  // BSPs before the fall or divergence
  int streak_ = 0, streak_start_ = -1;  // successive left-BSP sections near the snapshot
  bool done_ = false;
};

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
    if (on >= 0 && p->run->steps() == on) return p;  // paused before the push's first step
    if (!p->run->step()) return nullptr;              // ended (or fell) before any push
  }
}

RunResult simulate_from(const RunPrefix& prefix, const Model& m, const Scenario& sc) {
  Run r(*prefix.run, m, sc);
  if (r.steps() > r.max_steps()) throw ConfigError("stop.duration", "shorter than the shared prefix");
  while (r.step()) {
  }
  return r.finish();
}

long prefix_steps(const RunPrefix& prefix) { return prefix.run ? prefix.run->steps() : 0; }

std::string Trajectory::to_csv() const {
  std::ostringstream o;
  for (size_t i = 0; i < columns.size(); ++i) o << (i ? "," : "") << columns[i];
  o << "\n";
  char buf[32];
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.9g", r[i]);
      o << (i ? "," : "") << buf;
    }
    o << "\n";
  }
  return o.str();
}

std::string Trajectory::to_json() const {
  Json j;
  j["columns"] = columns;
  Json data = Json::array();
  for (const auto& r : rows) data.push_back(r);
  j["rows"] = std::move(data);
  return j.dump() + "\n";
}

}  // namespace reinit
