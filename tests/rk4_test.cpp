// Convergence order of the fixed-step RK4 and energy conservation of the free body, through the
// integrator production runs: rk4_lanes (core/physics/lanes.h), the walker's at width 1 and the
// batch engine's at the widest width, every lane checked. The generic core/physics/rk4.h is
// checked on the harmonic oscillator, as the reference it is for other tests.
#include <catch2/catch.hpp>

#include <cmath>

#include <vector>

#include "core/physics/dynamics.h"
#include "core/physics/lanes.h"
#include "core/physics/rk4.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// a swinging, falling 5-link chain: ground, damping and torques off
State chain_start() {
  State x = State::Zero();
  x[ix::x2] = 0.9;
  x[ix::x3] = 0.3, x[ix::x4] = 0.1, x[ix::x5] = -0.25, x[ix::x6] = -0.4;
  x[ix::xd1] = 1.0, x[ix::xd2] = 0.2, x[ix::xd3] = -1.5, x[ix::xd4] = 2.0;
  x[ix::xd5] = 1.2, x[ix::xd6] = -0.7;
  return x;
}

// the widths the production RK4 runs at: the walker's (1) and the batch engine's widest
constexpr int kWidths[] = {1, kMaxLanes};

// `width` copies of one walker stepped by rk4_lanes, the walker's and the batch engine's RK4
class LaneStepper {
 public:
  LaneStepper(int width, const Model& m, const Discrete& d, const State& x0)
      : w_(width), m_(m), x_(static_cast<size_t>(kStateSize * width)), work_(rk4_work_size(width)),
        dt_(static_cast<size_t>(width)) {
    for (int j = 0; j < w_; ++j) ld_.set(j, d);
    for (int i = 0; i < kStateSize; ++i)
      for (int j = 0; j < w_; ++j) x_[static_cast<size_t>(i * w_ + j)] = x0[i];
  }
  void step(double dt) {
    for (double& h : dt_) h = dt;
    rk4_lanes(w_, m_, ld_, x_.data(), dt_.data(), work_.data(), nullptr);
  }
  State lane(int j) const {
    State x;
    for (int i = 0; i < kStateSize; ++i) x[i] = x_[static_cast<size_t>(i * w_ + j)];
    return x;
  }
  // every lane holds lane 0's bits (a walker's bits do not depend on its lane)
  bool lanes_agree() const {
    for (int j = 1; j < w_; ++j)
      if (lane(j) != lane(0)) return false;
    return true;
  }

 private:
  int w_;
  const Model& m_;
  LaneDiscrete ld_;
  std::vector<double> x_, work_, dt_;
};

State integrate(const Model& m, const State& x, double dt, double T, int width) {
  LaneStepper s(width, m, Discrete{}, x);
  const long n = std::lround(T / dt);
  for (long i = 0; i < n; ++i) s.step(dt);
  REQUIRE(s.lanes_agree());
  return s.lane(0);
}

}  // namespace

TEST_CASE("RK4 global error falls 16-fold when dt halves: harmonic oscillator", "[rk4]") {
  using V = Eigen::Vector2d;
  auto sys = [](const V& y, V& dy) { dy << y[1], -4.0 * y[0]; };  // omega = 2
  auto err = [&](double dt) {
    V y(1.0, 0.0);
    Rk4<V> rk;
    const long n = std::lround(3.0 / dt);
    for (long i = 0; i < n; ++i) rk.step(sys, y, dt);
    return std::fabs(y[0] - std::cos(2.0 * 3.0));
  };
  const double r1 = err(0.02) / err(0.01), r2 = err(0.01) / err(0.005);
  INFO("ratios " << r1 << " " << r2);
  CHECK(std::fabs(r1 - 16.0) < 2.0);
  CHECK(std::fabs(r2 - 16.0) < 2.0);
}

TEST_CASE("the walker's RK4 (rk4_lanes, widths 1 and 8): global error falls 16-fold when dt halves, smooth phase",
          "[rk4]") {
  const Model m = make_model(test::conservative_params());
  const double T = 0.5;
  // body coordinates only: with torques off the body is decoupled from the neurons
  auto body = [](const State& x) { return x.head<12>(); };
  for (const int width : kWidths) {
    INFO("width " << width);
    const State ref = integrate(m, chain_start(), 1e-4 / 8, T, width);
    auto err = [&](double dt) { return (body(integrate(m, chain_start(), dt, T, width)) - body(ref)).norm(); };
    const double e1 = err(4e-3), e2 = err(2e-3), e3 = err(1e-3);
    INFO("errors " << e1 << " " << e2 << " " << e3);
    // fourth order: a method of order p gives 2^p; 16 +- 2 tells 4 from 3 (8) and 5 (32)
    CHECK(std::fabs(e1 / e2 - 16.0) < 2.0);
    CHECK(std::fabs(e2 / e3 - 16.0) < 2.0);
  }
}

TEST_CASE("the walker's RK4 (rk4_lanes, widths 1 and 8) conserves the free body's energy to 1e-10 over 1 s at dt = 1e-4",
          "[rk4][energy]") {
  const Model m = make_model(test::conservative_params());
  const State x0 = chain_start();
  const double E0 = mechanical_energy(m, x0);
  for (const int width : kWidths) {
    INFO("width " << width);
    LaneStepper s(width, m, Discrete{}, x0);
    double worst = 0;
    for (int i = 0; i < 10000; ++i) {
      s.step(1e-4);
      worst = std::max(worst, std::fabs(mechanical_energy(m, s.lane(0)) - E0) / std::fabs(E0));
    }
    const State x = s.lane(0);
    INFO("E0 = " << E0 << " J, kinetic at the end " << kinetic_energy(m, x) << " J, drift " << worst);
    CHECK(s.lanes_agree());
    CHECK(worst <= 1e-10);
    // the chain did move: kinetic energy changed by a lot while the total stayed put
    CHECK(std::fabs(kinetic_energy(m, x) - kinetic_energy(m, x0)) > 10.0);
  }
}

TEST_CASE("joint damping only removes energy", "[rk4][energy]") {
  // joint damping on, torques off: total energy must not increase
  ModelParams p = test::conservative_params();
  p.joints.b = 5.0;
  const Model m = make_model(p);
  LaneStepper s(1, m, Discrete{}, chain_start());  // the walker's RK4
  double E = mechanical_energy(m, s.lane(0));
  const double E0 = E;
  for (int i = 0; i < 2000; ++i) {
    s.step(1e-4);
    const double En = mechanical_energy(m, s.lane(0));
    REQUIRE(En <= E + 1e-9);
    E = En;
  }
  CHECK(E < E0 - 1.0);  // and it does remove some
}

TEST_CASE("the ground only removes energy: a chain dropped on it comes to rest", "[rk4][energy][ground]") {
  // torques and joint damping off, ground spring and damper on, through the walker's contact
  // events; energy counts the ground springs' potential, 0.5 k_g ((x - x0)^2 + (y - y_g)^2)
  // per anchored, penetrating ankle, and the knee stop's (its damper b_r on)
  ModelParams p = test::conservative_params();
  p.ground = ModelParams{}.ground;
  p.joints.k_r = ModelParams{}.joints.k_r;  // the knee stop keeps the chain from folding through
  const Model m = make_model(p);
  Snapshot s;
  s.x = chain_start();
  s.x[ix::x2] = 1.0;  // feet about 0.1 m above the ground
  s.x[ix::xd2] = -0.5;
  s.disc.phi_c = p.posture.phi_c_normal;
  const double dt = 5e-4;
  Walker w(m, dt);
  w.start_from(s);
  auto energy = [&]() {
    const State& x = w.state();
    double E = mechanical_energy(m, x);
    // the knee stop's spring on hyperextension h = shank - thigh: 0.5 k_r max(0, h)^2
    for (const double h : {x[ix::x4] - x[ix::x3], x[ix::x6] - x[ix::x5]})
      if (h > 0) E += 0.5 * p.joints.k_r * h * h;
    for (Leg leg : {kLeft, kRight}) {
      const Ankle a = ankle(m, x, leg);
      const double y = a.y - terrain_height(p.ground, a.x);
      if (w.disc().contact[leg] && y < 0)
        E += 0.5 * p.ground.k_g * ((a.x - w.disc().anchor[leg]) * (a.x - w.disc().anchor[leg]) + y * y);
    }
    return E;
  };
  const double E0 = energy();
  double E = E0, rise = 0, touchdown_rise = 0;
  int contacts = 0, touchdowns = 0;
  for (int i = 0; i < 4000; ++i) {
    const bool before[2] = {w.disc().contact[kLeft], w.disc().contact[kRight]};
    const State x_before = w.state();
    const bool fell = w.advance().fell;
    const double En = energy();
    bool touched = false;
    double allowed = 0;
    for (Leg leg : {kLeft, kRight}) {
      if (before[leg] || !w.disc().contact[leg]) continue;
      // a touchdown anchors the ankle where it crossed y = 0 within the step, so its spring
      // starts stretched by up to the ankle's travel in one step: 0.5 k_g |v dt|^2
      touched = true;
      const Ankle a0 = ankle(m, x_before, leg), a1 = ankle(m, w.state(), leg);
      allowed += 0.5 * p.ground.k_g * ((a1.x - a0.x) * (a1.x - a0.x) + (a1.y - a0.y) * (a1.y - a0.y));
    }
    if (touched) {
      ++touchdowns;
      touchdown_rise = std::max(touchdown_rise, En - E - allowed);
    } else {
      rise = std::max(rise, En - E);
    }
    E = En;
    contacts += w.disc().contact[kLeft] || w.disc().contact[kRight];
    if (fell) break;
  }
  INFO("E0 " << E0 << " J, E " << E << " J; largest rise in a step without touchdown " << rise
             << " J, at a touchdown beyond its spring's stretch " << touchdown_rise << " J");
  CHECK(touchdowns >= 1);
  CHECK(contacts > 100);  // it did land
  CHECK(rise < 1e-6 * E0);
  CHECK(touchdown_rise < 1e-6 * E0);
  CHECK(E < E0 - 1.0);  // and the ground's damper took energy out
}
