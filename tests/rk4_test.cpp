// Convergence order of the fixed-step RK4 and energy conservation of the free body.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/dynamics.h"
#include "core/rk4.h"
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

State integrate(const Model& m, State x, double dt, double T) {
  Discrete d;
  Rk4<State> rk;
  auto sys = [&](const State& y, State& dy) { rhs(m, d, y, dy); };
  const long n = std::lround(T / dt);
  for (long i = 0; i < n; ++i) rk.step(sys, x, dt);
  return x;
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

TEST_CASE("RK4 global error falls 16-fold when dt halves: walker body, smooth phase", "[rk4]") {
  const Model m = make_model(test::conservative_params());
  const double T = 0.5;
  // body coordinates only: with torques off the body is decoupled from the neurons
  auto body = [](const State& x) { return x.head<12>(); };
  const State ref = integrate(m, chain_start(), 1e-4 / 8, T);
  auto err = [&](double dt) { return (body(integrate(m, chain_start(), dt, T)) - body(ref)).norm(); };
  const double e1 = err(4e-3), e2 = err(2e-3), e3 = err(1e-3);
  INFO("errors " << e1 << " " << e2 << " " << e3);
  CHECK(std::fabs(e1 / e2 - 16.0) < 2.0);
  CHECK(std::fabs(e2 / e3 - 16.0) < 2.0);
}

TEST_CASE("energy of the free body is conserved to 1e-10 over 1 s at dt = 1e-4", "[rk4][energy]") {
  const Model m = make_model(test::conservative_params());
  const State x0 = chain_start();
  const double E0 = mechanical_energy(m, x0);
  Discrete d;
  Rk4<State> rk;
  auto sys = [&](const State& y, State& dy) { rhs(m, d, y, dy); };
  State x = x0;
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    rk.step(sys, x, 1e-4);
    worst = std::max(worst, std::fabs(mechanical_energy(m, x) - E0) / std::fabs(E0));
  }
  INFO("E0 = " << E0 << " J, kinetic at the end " << kinetic_energy(m, x) << " J");
  CHECK(worst <= 1e-10);
  // the chain did move: kinetic energy changed by a lot while the total stayed put
  CHECK(std::fabs(kinetic_energy(m, x) - kinetic_energy(m, x0)) > 10.0);
  WARN("largest relative energy drift over 1 s: " << worst);
}

TEST_CASE("damping and the ground only remove energy", "[rk4][energy]") {
  // joint damping on, torques off: total energy must not increase
  ModelParams p = test::conservative_params();
  p.joints.b = 5.0;
  const Model m = make_model(p);
  State x = chain_start();
  Discrete d;
  Rk4<State> rk;
  auto sys = [&](const State& y, State& dy) { rhs(m, d, y, dy); };
  double E = mechanical_energy(m, x);
  for (int i = 0; i < 2000; ++i) {
    rk.step(sys, x, 1e-4);
    const double En = mechanical_energy(m, x);
    REQUIRE(En <= E + 1e-9);
    E = En;
  }
}
