// Richardson extrapolation (core/stability/richardson.h) on problems with known answers: the
// harmonic oscillator through the project's RK4 (order 4 observed, the extrapolation closer to
// cos(1) than the finest step), a first-order sequence, an exact one, and a non-converging one.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>

#include "core/physics/rk4.h"
#include "core/stability/richardson.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// x(1) of x'' = -x, x(0) = 1, x'(0) = 0, by RK4 with n steps
double oscillator(int n) {
  using V = Eigen::Vector2d;
  Rk4<V> rk;
  V x(1.0, 0.0);
  const auto f = [](const V& y, V& d) { d = V(y[1], -y[0]); };
  for (int i = 0; i < n; ++i) rk.step(f, x, 1.0 / n);
  return x[0];
}

}  // namespace

TEST_CASE("Richardson on the harmonic oscillator through RK4: order 4, and closer to the answer", "[richardson]") {
  const double exact = std::cos(1.0);
  const Richardson r = richardson(oscillator(10), oscillator(20), oscillator(40));
  CHECK(r.converging);
  CHECK(r.order == Approx(4.0).margin(0.05));
  CHECK(std::fabs(r.extrapolated - exact) < 0.05 * std::fabs(oscillator(40) - exact));
  CHECK(r.error_h == Approx(std::fabs(oscillator(10) - exact)).epsilon(0.01));  // the error of h, estimated
}

TEST_CASE("Richardson: first order, exact and non-converging sequences", "[richardson]") {
  // f(h) = 2 + 3 h: order 1, extrapolated 2
  const Richardson one = richardson(2 + 3 * 0.1, 2 + 3 * 0.05, 2 + 3 * 0.025);
  CHECK(one.order == Approx(1.0));
  CHECK(one.extrapolated == Approx(2.0));
  CHECK(one.error_h == Approx(0.3));
  const Richardson same = richardson(1.5, 1.5, 1.5);
  CHECK(same.exact);
  CHECK(same.extrapolated == 1.5);
  CHECK(same.error_h == 0.0);
  // differences that grow (a step-located event, say): no extrapolation, the finest value kept
  const Richardson wild = richardson(1.0, 1.1, 0.8);
  CHECK_FALSE(wild.converging);
  CHECK(wild.extrapolated == 0.8);
  CHECK(wild.error_h == Approx(0.2));
}

TEST_CASE("snapshot --stability --dt-check: the located gait's period and speed converge at RK4's order",
          "[richardson][cli][stability]") {
  const std::string out = test::temp_dir() + "/dt_check.json";
  const test::Ran r = test::run_reinit("snapshot " + test::source_path("configs/steady_walking.json") +
                                       " --stability --dt-check -o " + out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Catch::Matchers::Contains("dt check (dt, dt/2, dt/4)"));
  const Json n = read_json_file(out)["numerical"];
  REQUIRE(n["dt"].size() == 3);
  // measured: orders 4.77 (period) and 4.55 (speed), errors at dt 2.4e-7 s and 2.1e-7 m/s
  for (const char* q : {"period", "speed"}) {
    INFO(q);
    const Json& x = n["quantities"][q];
    CHECK(x["converging"].get<bool>());
    CHECK(x["order"].get<double>() > 3.5);
    CHECK(x["order"].get<double>() < 6.0);
    CHECK(x["error_h"].get<double>() < 1e-6);
  }
  CHECK(n["multipliers_dt2"].size() >= 1);
  const test::Ran bad = test::run_reinit("snapshot " + test::source_path("configs/steady_walking.json") + " --dt-check -o " + out);
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Matchers::Contains("--dt-check"));
}
