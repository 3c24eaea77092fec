#include "core/engine/walker.h"

#include <algorithm>
#include <cassert>

namespace reinit {

double section_distance(const GroundParams& g, const State& a, const State& b) {
  State d = a - b;
  // the hip's height above the terrain under it: on a slope x2 itself climbs every stride
  // (on flat ground this is exactly a.x2 - b.x2)
  d[ix::x2] = (a[ix::x2] - terrain_height(g, a[ix::x1])) - (b[ix::x2] - terrain_height(g, b[ix::x1]));
  return d.tail<kStateSize - 1>().cwiseAbs().maxCoeff();
}

Walker::Walker(const Model& m, double dt) : m_(&m), dt_(dt) {
  x_.setZero();
  prev_.setZero();
  bsps_.reserve(256);
}

void Walker::start_initial(const StartParams& s) {
  const BodyParams& b = m_->params.body;
  x_.setZero();
  x_[ix::x3] = s.x3;
  x_[ix::x4] = s.x4;
  x_[ix::x5] = s.x5;
  x_[ix::x6] = s.x6;
  x_[ix::xd1] = s.xd1;
  // hip height so that the lower ankle is exactly on the terrain
  const double drop_l = b.l1 * std::cos(s.x3) + b.l2 * std::cos(s.x4);
  const double drop_r = b.l3 * std::cos(s.x5) + b.l4 * std::cos(s.x6);
  // (the ankles' x does not depend on x2; on a slope each foot has its own terrain height)
  const double ground_l = terrain_height(m_->params.ground, ankle(*m_, x_, kLeft).x);
  const double ground_r = terrain_height(m_->params.ground, ankle(*m_, x_, kRight).x);
  x_[ix::x2] = std::max(drop_l + ground_l, drop_r + ground_r);
  // (x2 - a) - b need not be exactly 0 when x2 = a + b: raise x2 by ulps until neither foot
  // penetrates, so no ground force (and no foot damping) is on at t = 0 whatever cos() rounds to
  for (int k = 0; k < 64 && std::min(clearance(*m_, x_, kLeft), clearance(*m_, x_, kRight)) < 0.0; ++k)
    x_[ix::x2] = std::nextafter(x_[ix::x2], kInf);
  disc_ = Discrete{};
  disc_.phi_c = m_->params.posture.phi_c_normal;
  // contact flags set explicitly, independent of the last bit of cos(): a foot within the
  // tolerance of the ground starts anchored where it is
  for (Leg leg : {kLeft, kRight}) {
    const Ankle a = ankle(*m_, x_, leg);
    const double c = a.y - terrain_height(m_->params.ground, a.x);
    disc_.contact[leg] = c <= s.contact_tolerance;
    disc_.anchor[leg] = a.x;
    last_touchdown_[leg] = disc_.contact[leg] ? a.x : NAN;
  }
  n_ = 0;
  x1_start_ = x_[ix::x1];
  pending_t1_[0] = pending_t1_[1] = NAN;
  pending_phi1_[0] = pending_phi1_[1] = NAN;
  leg_count_[0] = leg_count_[1] = 0;
  bsps_.clear();
}

void Walker::start_from(const Snapshot& s) {
  x_ = s.x;
  disc_ = s.disc;
  n_ = 0;
  x1_start_ = x_[ix::x1];
  last_touchdown_[0] = s.last_touchdown[0];
  last_touchdown_[1] = s.last_touchdown[1];
  for (int leg = 0; leg < 2; ++leg) {
    pending_t1_[leg] = s.pending_t1[leg];  // already relative to the snapshot: t = 0 there
    pending_phi1_[leg] = s.pending_phi1[leg];
  }
  leg_count_[0] = leg_count_[1] = 0;
  bsps_.clear();
}

Snapshot Walker::snapshot() const {
  Snapshot s;
  s.x = x_;
  s.disc = disc_;
  s.last_touchdown[0] = last_touchdown_[0];
  s.last_touchdown[1] = last_touchdown_[1];
  for (int leg = 0; leg < 2; ++leg) {
    s.pending_t1[leg] = pending_t1_[leg] - t();  // a run from the snapshot starts at t = 0
    s.pending_phi1[leg] = pending_phi1_[leg];
  }
  s.dt = dt_;
  return s;
}

void Walker::rk4(State& x, const Discrete& d, double h, Terms* terms) {
  LaneDiscrete ld;
  ld.set(0, d);
  rk4_lanes(1, *m_, ld, x.data(), &h, work_, terms ? &terms->T_r[0] : nullptr);
}

void Walker::begin_step() {
  if (kicked_) {
    x_ += kick_;
    kick_.setZero();
    kicked_ = false;
  }
  prev_ = x_;
  step_disc_ = disc_;
}

void Walker::stepped_from(const double* x0, const double* x, int lane, int width) {
  for (int i = 0; i < kStateSize; ++i) prev_[i] = x0[i * width + lane];
  sync(x, lane, width);
  ++n_;
}

void Walker::sync(const double* x, int lane, int width) {
  for (int i = 0; i < kStateSize; ++i) x_[i] = x[i * width + lane];
}

StepEvents Walker::advance() {
  begin_step();
  rk4(x_, disc_, dt_, &terms_);
  ++n_;
  return events();
}

StepEvents Walker::events() {
  StepEvents ev;

  // divergence: non-finite or runaway state is an outcome, never a crash
  const FallParams& f = m_->params.fall;
  if (!x_.allFinite() || std::fabs(x_[ix::xd1]) > f.max_speed ||
      std::fabs(x_[ix::xd2]) > f.max_speed ||
      x_.segment<4>(ix::xd3).cwiseAbs().maxCoeff() > f.max_rate) {
    ev.diverged = true;
    return ev;
  }

  // posture neuron onsets (t1, phi_1), interpolated within the step
  for (Leg leg : {kLeft, kRight}) {
    const int iu = leg == kLeft ? ix::up1 : ix::up2;
    const double a = prev_[iu], b = x_[iu];
    if (a <= 0.0 && b > 0.0) {
      const double s = a / (a - b);
      pending_t1_[leg] = (static_cast<double>(n_ - 1) + s) * dt_;
      pending_phi1_[leg] = (1 - s) * knee_angle(prev_, leg) + s * knee_angle(x_, leg);
      ev.t1[leg] = true;
    }
  }

  touchdown_or_release(ev);

  // heights from the terrain under the hip
  if (x_[ix::x2] - terrain_height(m_->params.ground, x_[ix::x1]) < f.hip_height) ev.fell = true;
  return ev;
}

void Walker::touchdown_or_release(StepEvents& ev) {
  BspRecord recs[2];
  double frac[2] = {0, 0};
  for (Leg leg : {kLeft, kRight}) {
    const Ankle a0 = ankle(*m_, prev_, leg), a1 = ankle(*m_, x_, leg);
    const double y0 = a0.y - terrain_height(m_->params.ground, a0.x);
    const double y1 = a1.y - terrain_height(m_->params.ground, a1.x);
    if (disc_.contact[leg]) {
      if (y1 >= 0.0) disc_.contact[leg] = false;  // release
      continue;
    }
    if (y1 >= 0.0) continue;
    // touchdown: the anchor is the ankle x where y crossed 0, by linear interpolation
    const double s = y0 > 0.0 ? y0 / (y0 - y1) : 0.0;
    disc_.contact[leg] = true;
    disc_.anchor[leg] = (1 - s) * a0.x + s * a1.x;
    const int thigh = leg == kLeft ? ix::x3 : ix::x5;
    const double thigh_at = (1 - s) * prev_[thigh] + s * x_[thigh];
    const Leg other = leg == kLeft ? kRight : kLeft;
    const double step_length = disc_.anchor[leg] - last_touchdown_[other];
    last_touchdown_[leg] = disc_.anchor[leg];
    if (!(thigh_at > 0.0)) continue;  // a contact but not a BSP (eq 1.3)

    BspRecord& r = recs[ev.n_bsp];
    r.leg = leg;
    r.t = (static_cast<double>(n_ - 1) + s) * dt_;
    r.phi = (1 - s) * knee_angle(prev_, leg) + s * knee_angle(x_, leg);
    r.hip_speed = (1 - s) * prev_[ix::xd1] + s * x_[ix::xd1];
    r.step_length = step_length;
    r.phi_c = step_disc_.phi_c;
    r.t1 = pending_t1_[leg];
    r.phi1 = pending_phi1_[leg];
    pending_t1_[leg] = pending_phi1_[leg] = NAN;
    frac[ev.n_bsp] = s;
    ev.n_bsp++;
  }
  // both legs in one step: in order of crossing
  if (ev.n_bsp == 2 && frac[1] < frac[0]) std::swap(recs[0], recs[1]);
  for (int k = 0; k < ev.n_bsp; ++k) {
    recs[k].index = static_cast<int>(bsps_.size());
    if (recs[k].leg == kLeft) ev.left_bsp = true;
    leg_count_[recs[k].leg]++;
    bsps_.push_back(recs[k]);
  }
}

bool Walker::fell_forward() const {
  double sx = 0;
  int n = 0;
  for (Leg leg : {kLeft, kRight})
    if (disc_.contact[leg]) {
      sx += ankle(*m_, x_, leg).x;
      ++n;
    }
  if (n == 0) {
    sx = ankle(*m_, x_, kLeft).x + ankle(*m_, x_, kRight).x;
    n = 2;
  }
  return x_[ix::x1] > sx / n;
}

State Walker::left_bsp_section() {
  // the step's start state and discrete state reproduce the step; find the substep h in
  // (0, dt] where the left ankle height crosses 0
  auto height_after = [&](double h, State& out) {
    out = prev_;
    if (h > 0) rk4(out, step_disc_, h, nullptr);
    return clearance(*m_, out, kLeft);
  };
  State xa, xb;
  double ha = 0.0, hb = dt_;
  double ya = height_after(ha, xa), yb = height_after(hb, xb);
  State xs = xb;
  for (int it = 0; it < 8 && ya != yb; ++it) {
    const double h = std::clamp(hb - yb * (hb - ha) / (yb - ya), 0.0, dt_);
    const double y = height_after(h, xs);
    ha = hb, ya = yb;
    hb = h, yb = y;
    if (std::fabs(y) < 1e-13) break;
  }
  return xs;
}

}  // namespace reinit
