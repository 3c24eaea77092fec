#include "core/physics/dynamics.h"

#include <cmath>

#include "core/physics/lanes.h"
#include "core/physics/sleef_decl.h"

namespace reinit {

namespace {

struct Trig {
  double s3, c3, s4, c4, s5, c5, s6, c6;
};

inline Trig trig(const State& x) {
  Trig t;
  // SLEEF's deterministic sincos: the bits of the lanes' vector one (core/physics/sleef_decl.h)
  sincos1(x[ix::x3], t.s3, t.c3);
  sincos1(x[ix::x4], t.s4, t.c4);
  sincos1(x[ix::x5], t.s5, t.c5);
  sincos1(x[ix::x6], t.s6, t.c6);
  return t;
}

// the ankle as the lanes compute it (core/physics/physics-inl.h AnkleOf), for the events between steps
inline Ankle ankle_of(const BodyParams& b, const State& x, const Trig& t, Leg leg) {
  const double la = leg == kLeft ? b.l1 : b.l3, lb = leg == kLeft ? b.l2 : b.l4;
  const double sa = leg == kLeft ? t.s3 : t.s5, ca = leg == kLeft ? t.c3 : t.c5;
  const double sb = leg == kLeft ? t.s4 : t.s6, cb = leg == kLeft ? t.c4 : t.c6;
  const double wa = leg == kLeft ? x[ix::xd3] : x[ix::xd5];
  const double wb = leg == kLeft ? x[ix::xd4] : x[ix::xd6];
  return Ankle{x[ix::x1] + la * sa + lb * sb, x[ix::x2] - la * ca - lb * cb,
               x[ix::xd1] + la * ca * wa + lb * cb * wb, x[ix::xd2] + la * sa * wa + lb * sb * wb};
}

}  // namespace
Ankle ankle(const Model& m, const State& x, Leg leg) {
  return ankle_of(m.params.body, x, trig(x), leg);
}

double clearance(const Model& m, const State& x, Leg leg) {
  const Ankle a = ankle(m, x, leg);
  return a.y - terrain_height(m.params.ground, a.x);
}

void rhs(const Model& m, const Discrete& d, const State& x, State& dxdt, Terms* terms) {
  LaneDiscrete ld;
  ld.set(0, d);
  static_assert(sizeof(Terms) == kTermsSize * sizeof(double), "Terms is kTermsSize doubles");
  rhs_lanes(1, m, ld, x.data(), dxdt.data(), terms ? &terms->T_r[0] : nullptr);
}

Mat6 mass_matrix(const Model& m, const State& x) {
  const Trig t = trig(x);
  const double c34 = t.c3 * t.c4 + t.s3 * t.s4, c56 = t.c5 * t.c6 + t.s5 * t.s6;
  Mat6 P = Mat6::Zero();
  P(0, 0) = P(1, 1) = m.M;
  P(0, 2) = P(2, 0) = m.A1 * t.c3;
  P(0, 3) = P(3, 0) = m.A2 * t.c4;
  P(0, 4) = P(4, 0) = m.A3 * t.c5;
  P(0, 5) = P(5, 0) = m.A4 * t.c6;
  P(1, 2) = P(2, 1) = m.A1 * t.s3;
  P(1, 3) = P(3, 1) = m.A2 * t.s4;
  P(1, 4) = P(4, 1) = m.A3 * t.s5;
  P(1, 5) = P(5, 1) = m.A4 * t.s6;
  P(2, 2) = m.P33;
  P(3, 3) = m.P44;
  P(4, 4) = m.P55;
  P(5, 5) = m.P66;
  P(2, 3) = P(3, 2) = m.B34 * c34;
  P(4, 5) = P(5, 4) = m.B56 * c56;
  return P;
}

Vec6 generalized_forces(const Model& m, const Discrete& d, const State& x, Terms* terms) {
  LaneDiscrete ld;
  ld.set(0, d);
  Vec6 q;
  forces_lanes(1, m, ld, x.data(), q.data(), terms ? &terms->T_r[0] : nullptr);
  return q;
}

double kinetic_energy(const Model& m, const State& x) {
  const Vec6 qd = x.segment<6>(6);
  return 0.5 * qd.dot(mass_matrix(m, x) * qd);
}

double potential_energy(const Model& m, const State& x) {
  return m.params.body.g * m.M * x[ix::x2] - m.G3 * std::cos(x[ix::x3]) -
         m.G4 * std::cos(x[ix::x4]) - m.G5 * std::cos(x[ix::x5]) - m.G6 * std::cos(x[ix::x6]);
}

}  // namespace reinit
