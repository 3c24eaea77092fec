// A single BVP neuron of the model with constant drive oscillates, at the period that an
// independent transcription of eq 2.1 (the reading of docs/model.md) integrated at a far
// finer step gives.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/physics/dynamics.h"
#include "core/physics/rk4.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// mean period from upward zero crossings of u (linear interpolation), after a transient
template <class Step>
double period(Step step, double dt, double T) {
  std::vector<double> ups;
  double u_prev = step();
  for (long i = 1; i < std::lround(T / dt); ++i) {
    const double u = step();
    if (u_prev <= 0 && u > 0) ups.push_back((static_cast<double>(i - 1) + u_prev / (u_prev - u)) * dt);
    u_prev = u;
  }
  REQUIRE(ups.size() >= 6);
  return (ups.back() - ups[2]) / static_cast<double>(ups.size() - 3);
}

}  // namespace

TEST_CASE("a single BVP neuron with constant drive oscillates at the independent period",
          "[neuron]") {
  const double drive = 0.8;
  ModelParams p;
  p.neural.weights.clear();
  p.neural.feedback = false;
  p.neural.gamma = drive;
  const Model m = make_model(p);
  State x = State::Zero();
  x[ix::x2] = 1.0;  // above Gamma: u0 = gamma drives every neuron
  Discrete d;
  Rk4<State> rk;
  auto sys = [&](const State& y, State& dy) {
    rhs(m, d, y, dy);
    dy.head<12>().setZero();  // hold the body still; only the neurons matter here
  };
  const double dt = 5e-4;
  const double T_model = period([&] { rk.step(sys, x, dt); return x[ix::u(0)]; }, dt, 20.0);

  // independent: tau = s/30, r = (10/3)/s with s = 1.25, at dt = 1e-5 by midpoint steps
  const double s = 1.25, tau = s / 30.0, r = (10.0 / 3.0) / s, a = 0.7, b = 0.8;
  double u = 0, v = 0;
  const double h = 1e-5;
  const double T_ind = period(
      [&] {
        auto fu = [&](double uu, double vv) { return (uu - vv - uu * uu * uu / 3 + drive) / tau; };
        auto fv = [&](double uu, double vv) { return r * (uu + a - b * vv); };
        const double um = u + 0.5 * h * fu(u, v), vm = v + 0.5 * h * fv(u, v);
        u += h * fu(um, vm);
        v += h * fv(um, vm);
        return u;
      },
      h, 20.0);
  INFO("model period " << T_model << " s, independent " << T_ind << " s");
  CHECK(std::fabs(T_model - T_ind) < 1e-3 * T_ind);
  // near 1 Hz, as the rate reading of the slow variable implies (docs/model.md)
  CHECK(T_model > 0.5);
  CHECK(T_model < 2.0);
}

TEST_CASE("without drive a BVP neuron rests", "[neuron]") {
  ModelParams p;
  p.neural.weights.clear();
  p.neural.feedback = false;
  const Model m = make_model(p);
  State x = State::Zero();
  x[ix::x2] = 0.0;  // below Gamma: u0 = 0
  Discrete d;
  Rk4<State> rk;
  auto sys = [&](const State& y, State& dy) {
    rhs(m, d, y, dy);
    dy.head<12>().setZero();
  };
  for (int i = 0; i < 40000; ++i) rk.step(sys, x, 5e-4);
  State dx;
  rhs(m, d, x, dx);
  CHECK(std::fabs(dx[ix::u(0)]) < 1e-6);
  CHECK(std::fabs(dx[ix::v(0)]) < 1e-6);
  CHECK(x[ix::u(0)] < 0);
}
