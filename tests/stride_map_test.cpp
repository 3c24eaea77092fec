// The located stride map and the Floquet machinery: the frozen-switch right-hand side is rhs()
// bit for bit with the state's own switches; a map with known multipliers and a known gait
// sensitivity norm comes out right; the walker's located map has a fixed point whose
// multipliers converge in the FD step, and a small push decays at the dominant modulus.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "core/engine/simulate.h"
#include "core/physics/lanes.h"
#include "core/physics/rk4.h"
#include "core/stability/gait_stability.h"

using namespace reinit;

namespace {

// a random state spread wide enough to reach every switch (limiters, clip, knee stop, ground)
State random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State x;
  for (int i = 0; i < kStateSize; ++i) x[i] = u(rng);
  x[ix::x2] = 0.85 + 0.1 * u(rng);
  for (int i = ix::xd1; i <= ix::xd6; ++i) x[i] *= 6.0;
  for (int i = 0; i < kNeurons; ++i) x[ix::u(i)] *= 2.0;
  return x;
}

}  // namespace

TEST_CASE("the frozen-switch right-hand side is rhs() with the state's own switches", "[stride_map]") {
  std::mt19937 rng(7);
  ModelParams p;
  const Model m = make_model(p);
  p.posture.delta = 5.0;  // a low clip, so that both clip switches are reached
  const Model low_clip = make_model(p);
  Modes seen = 0;
  for (int n = 0; n < 4000; ++n) {
    const Model& mm = n % 2 ? m : low_clip;
    const State x = random_state(rng);
    Discrete d;
    d.contact[kLeft] = n % 3 == 0, d.contact[kRight] = n % 5 == 0;
    d.anchor[kLeft] = x[ix::x1] + 0.1, d.anchor[kRight] = x[ix::x1] - 0.2;
    d.push = n % 7 == 0 ? -100.0 : 0.0;
    State a, b;
    rhs(mm, d, x, a);
    const Modes md = modes_of(mm, d, x);
    seen |= md;
    switched_rhs(mm, d, md, x, b);
    for (int i = 0; i < kStateSize; ++i) REQUIRE(a[i] == b[i]);
  }
  CHECK(seen == (Modes{1} << sw::count) - 1);  // every switch was on somewhere
}

TEST_CASE("the switching functions are the expressions the field tests, written out", "[stride_map]") {
  std::mt19937 rng(11);
  ModelParams p;
  p.posture.delta = 5.0;
  const Model on_model = make_model(p);
  p.posture.enabled = false;
  p.neural.feedback = false;
  const Model off_model = make_model(p);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int clip_checked = 0;
  for (int n = 0; n < 400; ++n) {
    const Model& m = n % 2 ? on_model : off_model;
    const State x = random_state(rng);
    Discrete d;
    d.phi_c = u(rng);
    for (Leg leg : {kLeft, kRight}) d.contact[leg] = u(rng) > 0.0, d.anchor[leg] = x[ix::x1] + u(rng);
    const Modes md = modes_of(m, d, x);
    double z[sw::count];
    switch_values(m, d, md, x, z);
    const JointParams& jp = m.params.joints;
    const double s = x[ix::x3] - x[ix::x5];
    for (int i = 0; i < kNeurons; ++i) REQUIRE(z[sw::neuron + i] == x[ix::u(i)]);
    for (Leg leg : {kLeft, kRight}) {
      const double k = knee_angle(x, leg);
      REQUIRE(z[sw::below + leg] == -clearance(m, x, leg));
      REQUIRE(z[sw::hip_limit + leg] == (leg == kLeft ? s : -s) - jp.x_h);
      REQUIRE(z[sw::knee_limit + leg] == k - jp.x_k);
      REQUIRE(z[sw::knee_stop + leg] == -k);
      REQUIRE(z[sw::posture_err + leg] == k - d.phi_c);
      REQUIRE(z[sw::foot_down + leg] == -ankle(m, x, leg).yd);
    }
    REQUIRE(z[sw::tonic] == x[ix::x2] - terrain_height(m.params.ground, x[ix::x1]) - m.params.neural.Gamma);
    REQUIRE(z[sw::feedback] == -x[ix::x3]);
    REQUIRE(z[sw::feedback + 1] == -x[ix::x5]);
    Terms t;
    State dx;
    rhs(m, d, x, dx, &t);
    for (Leg leg : {kLeft, kRight}) {
      if (!m.params.posture.enabled) {  // the clip never acts: its switches stay off
        REQUIRE(z[sw::clip_high + leg] == -1.0);
        REQUIRE(z[sw::clip_low + leg] == -1.0);
      } else if (std::fabs(t.T_bsp[leg]) < m.params.posture.delta) {  // unclipped: T_bsp is T - A
        REQUIRE(z[sw::clip_high + leg] == t.T_bsp[leg] - m.params.posture.delta);
        REQUIRE(z[sw::clip_low + leg] == -m.params.posture.delta - t.T_bsp[leg]);
        ++clip_checked;
      }
    }
  }
  CHECK(clip_checked > 50);
}

TEST_CASE("a switch held on its other side is the field of the other piece", "[stride_map]") {
  std::mt19937 rng(13);
  ModelParams p;
  const Model m = make_model(p);  // the random hips are above Gamma: u0 on
  p.neural.Gamma = 2.0;
  const Model high_gate = make_model(p);  // and below this one: u0 off
  ModelParams q;
  q.posture.enabled = false;
  const Model no_posture = make_model(q);
  for (int n = 0; n < 200; ++n) {
    const State x = random_state(rng);
    Discrete d;
    d.contact[kLeft] = n % 2 == 0, d.anchor[kLeft] = x[ix::x1];
    State a, b;
    // the u0 gate flipped either way: the other model's field, where Gamma alone moved the gate
    const Modes md = modes_of(m, d, x), mh = modes_of(high_gate, d, x);
    REQUIRE(on(md, sw::tonic));
    REQUIRE(!on(mh, sw::tonic));
    rhs(high_gate, d, x, a);
    switched_rhs(m, d, md ^ (Modes{1} << sw::tonic), x, b);
    for (int i = 0; i < kStateSize; ++i) REQUIRE(a[i] == b[i]);
    rhs(m, d, x, a);
    switched_rhs(high_gate, d, mh ^ (Modes{1} << sw::tonic), x, b);
    for (int i = 0; i < kStateSize; ++i) REQUIRE(a[i] == b[i]);
    // both posture neurons held off and the clip off: the controller exerts nothing
    Modes quiet = md;
    for (int k : {sw::neuron + 12, sw::neuron + 13, sw::clip_high, sw::clip_high + 1, sw::clip_low, sw::clip_low + 1})
      quiet &= ~(Modes{1} << k);
    rhs(no_posture, d, x, a);
    switched_rhs(m, d, quiet, x, b);
    for (int i = 0; i < kStateSize; ++i) REQUIRE(a[i] == b[i]);
  }
}

TEST_CASE("the switched field's RK4 step is the classic step of switched_rhs, in any lane", "[stride_map]") {
  std::mt19937 rng(17);
  const Model m = make_model(ModelParams{});
  for (int n = 0; n < 50; ++n) {
    State x[4];
    for (State& xi : x) xi = random_state(rng);
    Discrete d;
    d.contact[kLeft] = n % 2 == 0, d.anchor[kLeft] = x[0][ix::x1];
    const Modes md = modes_of(m, d, x[0]) ^ (Modes{1} << (n % sw::count));  // one switch off its side
    const double dt = 5e-4;
    LaneDiscrete ld;
    double soa[kStateSize * 4], dts[4] = {dt, dt, dt, dt};
    for (int j = 0; j < 4; ++j) {
      ld.set(j, d);
      for (int i = 0; i < kStateSize; ++i) soa[i * 4 + j] = x[j][i];
    }
    std::vector<double> work(rk4_work_size(4));
    switched_rk4_lanes(4, m, ld, md, soa, dts, work.data());
    Rk4<State> rk;
    for (int j = 0; j < 4; ++j) {
      State y = x[j];
      rk.step([&](const State& s, State& ds) { switched_rhs(m, d, md, s, ds); }, y, dt);
      for (int i = 0; i < kStateSize; ++i) REQUIRE(soa[i * 4 + j] == y[i]);
    }
  }
}

namespace {

// a nonlinear map with a known fixed point y* and Jacobian there: y* + A e + 0.3 (e_0^2, ...)
struct KnownMap {
  Eigen::MatrixXd A;
  Eigen::VectorXd ystar;
  Eigen::MatrixXd C;
  bool operator()(const Eigen::VectorXd& y, Eigen::VectorXd& next, Eigen::VectorXd& out) const {
    const Eigen::VectorXd e = y - ystar;
    next = ystar + A * e + 0.3 * e.cwiseProduct(e);
    out = C * e + 0.1 * e.cwiseProduct(e).head(2) + Eigen::Vector2d(1.0, 2.0);
    return true;
  }
};

}  // namespace

TEST_CASE("a map with known multipliers: fixed point, multipliers and sensitivity norm", "[stride_map]") {
  // eigenvalues 0.9, -0.5, 0.2 +- 0.6i, 0.05 in a skewed basis
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(5, 5);
  D(0, 0) = 0.9, D(1, 1) = -0.5, D(2, 2) = 0.2, D(2, 3) = 0.6, D(3, 2) = -0.6, D(3, 3) = 0.2, D(4, 4) = 0.05;
  Eigen::MatrixXd S(5, 5);
  S << 1, 0.3, 0, 0.2, 0, 0, 1, 0.5, 0, 0.1, 0.2, 0, 1, 0.4, 0, 0, 0.3, 0, 1, 0.2, 0.1, 0, 0.2, 0, 1;
  KnownMap km{S * D * S.inverse(), Eigen::VectorXd::LinSpaced(5, 0.1, 0.5), Eigen::MatrixXd::Zero(2, 5)};
  km.C(0, 0) = 1.0, km.C(1, 1) = 2.0;
  const SectionMap f = km;
  const FixedPoint fp = newton_fixed_point(f, km.ystar + Eigen::VectorXd::Constant(5, 0.05), 1e-6, 1e-12);
  REQUIRE(fp.converged);
  CHECK((fp.y - km.ystar).cwiseAbs().maxCoeff() < 1e-11);
  const Floquet fq = floquet_at(f, fp.y);
  REQUIRE(fq.ok);
  CHECK(fq.agreement <= 1e-3);
  REQUIRE(fq.multipliers.size() == 5);
  CHECK(fq.multipliers[0].real() == Approx(0.9).margin(1e-7));
  CHECK(fq.multipliers[1].real() == Approx(0.2).margin(1e-7));
  CHECK(std::fabs(fq.multipliers[1].imag()) == Approx(0.6).margin(1e-7));
  CHECK(fq.multipliers[3].real() == Approx(-0.5).margin(1e-7));
  CHECK(fq.multipliers[4].real() == Approx(0.05).margin(1e-7));
  CHECK(fq.dominant_modulus() == Approx(0.9).margin(1e-7));
  // sensitivity norm: sum over k of |C A^k b|^2 in closed form with the discrete Lyapunov
  // equation W = A^T C^T C A + ... solved by its Kronecker form
  const Eigen::VectorXd b = Eigen::VectorXd::Unit(5, 0);
  const Eigen::MatrixXd I25 = Eigen::MatrixXd::Identity(25, 25);
  Eigen::MatrixXd K(25, 25);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) K.block(5 * i, 5 * j, 5, 5) = km.A(j, i) * km.A.transpose();
  const Eigen::MatrixXd Q = km.C.transpose() * km.C;
  const Eigen::VectorXd w = (I25 - K).fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(Q.data(), 25));
  const Eigen::MatrixXd W = Eigen::Map<const Eigen::MatrixXd>(w.data(), 5, 5);
  const double exact = std::sqrt(b.dot(W * b));
  CHECK(gait_sensitivity_norm(fq.lin.A, fq.lin.C, b) == Approx(exact).epsilon(1e-6));
  CHECK(gait_sensitivity_norm(km.A, km.C, b) == Approx(exact).epsilon(1e-12));
  CHECK(std::isnan(gait_sensitivity_norm(1.1 * Eigen::MatrixXd::Identity(5, 5), km.C, b, nullptr, 1000)));
}

namespace {

struct DefaultGait {
  Scenario sc;
  Model m;
  Snapshot snap;
  GaitStability g;
  DefaultGait() : m(make_model(sc.model)) {
    snap = make_snapshot(m, sc);
    g = gait_stability(m, snap, sc.dt);
  }
};

const DefaultGait& default_gait() {
  static const DefaultGait d;
  return d;
}

}  // namespace

TEST_CASE("the located map of the default gait: a fixed point near the fixed-step gait, converged multipliers", "[stride_map]") {
  const DefaultGait& d = default_gait();
  const GaitStability& g = d.g;
  INFO(gait_stability_to_json(g).dump(1));
  REQUIRE(d.snap.converged);
  REQUIRE(g.ok);
  CHECK(g.fixed.residual < 1e-10);
  CHECK(g.floquet.agreement <= 1e-3);
  CHECK(g.floquet.dominant_modulus() < 1.0);
  CHECK(g.floquet.dominant_modulus() > 0.1);
  // the same gait as the fixed-step walker's, to its event jitter (docs/model.md: <= 0.068)
  CHECK(g.distance_to_snapshot < 0.1);
  CHECK(g.period == Approx(d.snap.period).epsilon(0.01));
  WARN("dominant multiplier modulus " << g.floquet.dominant_modulus() << " at h = " << g.floquet.h
       << " (agreement " << g.floquet.agreement << "), GSN " << g.gsn << ", distance to the snapshot "
       << g.distance_to_snapshot);
}

TEST_CASE("after a small push the located sections return at the dominant modulus", "[stride_map]") {
  const DefaultGait& d = default_gait();
  REQUIRE(d.g.ok);
  SectionCoords c;
  c.right_contact = d.snap.disc.contact[kRight];
  const SectionMap f = located_section_map(d.m, c, d.sc.dt);
  // a 0.2 N s backward impulse at the left BSP (a 20 N push for 10 ms), then the full nonlinear
  // located map; the fit spans four turns of the dominant pair (about 110 degrees per stride)
  Eigen::VectorXd y = d.g.fixed.y + 0.2 * push_impulse_direction(d.m, c, d.g.section), next, out;
  std::vector<double> logd;
  for (int k = 0; k < 15; ++k) {
    REQUIRE(f(y, next, out));
    y = next;
    logd.push_back(std::log((y - d.g.fixed.y).norm()));
  }
  // least-squares slope of log distance over strides 2..14: log of the decay per stride
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int n = 13;
  for (int k = 2; k < 15; ++k) sx += k, sy += logd[k], sxx += k * k, sxy += k * logd[k];
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double rate = std::exp(slope);
  INFO("distance decays by " << rate << " per stride; dominant modulus " << d.g.floquet.dominant_modulus());
  CHECK(rate == Approx(d.g.floquet.dominant_modulus()).epsilon(0.05));
  CHECK(std::exp(logd[0]) > 1e-2);  // the push was felt
  CHECK(std::exp(logd[14]) < 1e-3 * std::exp(logd[0]));
}
