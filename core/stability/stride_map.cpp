#include "core/stability/stride_map.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/physics/lanes.h"

namespace reinit {

namespace {

constexpr int kMaxEvents = 20000;  // per stride: more is chatter on a switch

inline bool side(double z) { return z > 0.0; }

class Located {
 public:
  Located(const Model& m, const State& x0, const Discrete& d0) : m_(m), x_(x0), d_(d0) {
    d_.contact[kLeft] = true;  // the stride starts at a left touchdown
    d_.anchor[kLeft] = ankle(m, x0, kLeft).x;
    md_ = modes_of(m, d_, x0) | (Modes{1} << sw::below);
    d_.contact[kRight] = on(md_, sw::below + 1);
  }

  // integrate to the grid time t_next, locating crossings; true at a left BSP (state there)
  bool advance_to(double t_next, Stride& s) {
    while (t_ < t_next) {
      const double h = t_next - t_;
      x_before_ = x_;
      State y = x_;
      partial(y, h, s);
      double z[sw::count];
      switch_values(m_, d_, md_, y, z);
      double first = h;
      bool crossed = false;
      for (int k = 0; k < sw::count; ++k)
        if (side(z[k]) != on(md_, k)) {
          first = std::min(first, locate(k, first, s));
          crossed = true;
        }
      if (!crossed) {
        x_ = y, t_ = t_next;
        return false;
      }
      if (first < h) {
        y = x_before_;
        partial(y, first, s);
      }
      x_ = y;
      t_ = first < h ? t_ + first : t_next;
      if (++s.events > kMaxEvents) throw std::runtime_error("chatter");
      if (switch_at_crossing(s)) return true;
    }
    return false;
  }

  const State& x() const { return x_; }
  const Discrete& disc() const { return d_; }
  double t() const { return t_; }

 private:
  void partial(State& y, double h, Stride& s) {
    if (h <= 0.0) return;
    // the walker's RK4 step (core/physics/physics-inl.h) of the switched field
    LaneDiscrete ld;
    ld.set(0, d_);
    switched_rk4_lanes(1, m_, ld, md_, y.data(), &h, work_.data());
    ++s.rk4_steps;
  }

  double z_after(int k, double h, Stride& s) {
    State y = x_before_;
    partial(y, h, s);
    double z[sw::count];
    switch_values(m_, d_, md_, y, z);
    return z[k];
  }

  // the right end of a bracket of switch k's crossing in (0, hb]: the first point found on its
  // new side, within a relative 1e-13 of the crossing (Illinois regula falsi)
  double locate(int k, double hb, Stride& s) {
    double za[sw::count];
    switch_values(m_, d_, md_, x_before_, za);
    double a = 0.0, fa = za[k], b = hb, fb = z_after(k, hb, s);
    if (side(fb) == on(md_, k)) return hb;  // not crossed before hb (another switch was first)
    int last = 0;
    for (int it = 0; it < 60 && b - a > 1e-13 * hb; ++it) {
      double c = b - fb * (b - a) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      const double fc = z_after(k, c, s);
      if (side(fc) == on(md_, k)) {
        a = c, fa = fc;
        if (last == -1) fb *= 0.5;
        last = -1;
      } else {
        b = c, fb = fc;
        if (last == 1) fa *= 0.5;
        last = 1;
      }
    }
    return b;
  }

  // every switch on its new side flips; a touchdown anchors its foot; true at a left BSP
  bool switch_at_crossing(Stride& s) {
    double z[sw::count];
    switch_values(m_, d_, md_, x_, z);
    bool bsp = false;
    for (int k = 0; k < sw::clip_high; ++k) {
      if (side(z[k]) == on(md_, k)) continue;
      md_ ^= Modes{1} << k;
      ++s.crossings[static_cast<size_t>(k)];
      if (k != sw::below && k != sw::below + 1) continue;
      const Leg leg = k == sw::below ? kLeft : kRight;
      d_.contact[leg] = on(md_, k);
      if (!d_.contact[leg]) continue;
      d_.anchor[leg] = ankle(m_, x_, leg).x;
      if (leg == kLeft && x_[ix::x3] > 0.0) bsp = true;
    }
    // the clip's switches follow the gates just set
    switch_values(m_, d_, md_, x_, z);
    for (int k = sw::clip_high; k < sw::count; ++k)
      if (side(z[k]) != on(md_, k)) md_ ^= Modes{1} << k, ++s.crossings[static_cast<size_t>(k)];
    return bsp;
  }

  const Model& m_;
  State x_, x_before_;
  Discrete d_;
  Modes md_ = 0;
  double t_ = 0;
  std::array<double, rk4_work_size(1)> work_{};
};

// fall or divergence per the model's fall rules, or "" while walking
const char* failure_of(const Model& m, const State& x) {
  const FallParams& f = m.params.fall;
  if (!x.allFinite() || std::fabs(x[ix::xd1]) > f.max_speed || std::fabs(x[ix::xd2]) > f.max_speed ||
      x.segment<4>(ix::xd3).cwiseAbs().maxCoeff() > f.max_rate)
    return "diverged";
  if (x[ix::x2] - terrain_height(m.params.ground, x[ix::x1]) < f.hip_height) return "fell";
  return "";
}

}  // namespace

Stride located_stride(const Model& m, const State& x0, const Discrete& d0, double dt, double t_max) {
  Stride s;
  Located in(m, x0, d0);
  try {
    for (long n = 1; static_cast<double>(n) * dt <= t_max; ++n) {
      const bool bsp = in.advance_to(static_cast<double>(n) * dt, s);
      const char* f = failure_of(m, in.x());
      if (*f) {
        s.failure = f;
        return s;
      }
      if (bsp) {
        s.ok = true;
        s.x = in.x();
        s.disc = in.disc();
        s.period = in.t();
        return s;
      }
    }
    s.failure = "no left BSP within t_max";
  } catch (const std::runtime_error& e) {
    s.failure = e.what();
  }
  return s;
}

Eigen::VectorXd SectionCoords::reduce(const State& x, const Discrete& d) const {
  Eigen::VectorXd y(size());
  y.head(38) = x.tail<38>();
  if (right_contact) y[38] = d.anchor[kRight] - x[ix::x1];
  return y;
}

void SectionCoords::expand(const Model& m, const Eigen::VectorXd& y, double x1_ref, double phi_c, State& x,
                           Discrete& d) const {
  const BodyParams& b = m.params.body;
  x.tail<38>() = y.head(38);
  x[ix::x1] = x1_ref;
  const double ax = x1_ref + b.l1 * std::sin(x[ix::x3]) + b.l2 * std::sin(x[ix::x4]);
  x[ix::x2] = terrain_height(m.params.ground, ax) + b.l1 * std::cos(x[ix::x3]) + b.l2 * std::cos(x[ix::x4]);
  d = Discrete{};
  d.phi_c = phi_c;
  d.contact[kLeft] = true;
  d.anchor[kLeft] = ax;
  d.contact[kRight] = right_contact;
  d.anchor[kRight] = right_contact ? x1_ref + y[38] : 0.0;
}

Eigen::VectorXd push_impulse_direction(const Model& m, const SectionCoords& c, const State& x) {
  const Mat6 P = mass_matrix(m, x);
  Vec6 e1 = Vec6::Zero();
  e1[0] = -1.0;  // backward
  const Vec6 dqd = P.llt().solve(e1);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(c.size());
  for (int i = 0; i < 6; ++i) b[ix::xd1 + i - 2] = dqd[i];
  return b;
}

}  // namespace reinit
