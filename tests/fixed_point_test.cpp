// Newton from the orbit (core/stability/gait_stability.h newton_from_orbit), the fallback when Newton
// fails from the snapshot's own section: on a chaotic map with an unstable fixed point, where the
// map fails at the orbit's mean, the search goes on from the visited points and converges.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Dense>

#include "core/stability/gait_stability.h"

using namespace reinit;

TEST_CASE("Newton from the orbit: the visited sections when the mean fails", "[stride_map]") {
  // the logistic map at r = 4: fixed points 0 (multiplier 4) and 0.75 (multiplier -2), both
  // unstable; its orbit from 0.3 is chaotic
  StabilitySettings set;
  set.mean_strides = 36;
  set.newton_tol = 1e-12;
  const auto logistic = [](double y) { return 4 * y * (1 - y); };
  double y = 0.3, mean = 0, closest = 1;
  for (int n = 0; n < set.mean_strides; ++n) y = logistic(y), mean += y;
  mean /= set.mean_strides;
  y = 0.3;
  for (int n = 0; n < set.mean_strides; ++n) y = logistic(y), closest = std::min(closest, std::fabs(y - mean));
  REQUIRE(closest > 1e-3);  // the orbit stays out of the failing band below, so its mean is the same
  const SectionMap f = [&](const Eigen::VectorXd& v, Eigen::VectorXd& next, Eigen::VectorXd& out) {
    if (std::fabs(v[0] - mean) < 1e-3) return false;  // a "fall" around the mean
    next = Eigen::VectorXd::Constant(1, logistic(v[0]));
    out = Eigen::VectorXd::Zero(1);
    return true;
  };
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, 0.3);
  CHECK_FALSE(newton_fixed_point(f, Eigen::VectorXd::Constant(1, mean), set.newton_h, set.newton_tol).converged);
  const OrbitNewton o = newton_from_orbit(f, y0, set);
  REQUIRE(o.tried);
  REQUIRE(o.fixed.converged);
  CHECK(o.start.rfind("located section ", 0) == 0);
  CHECK(o.fixed.residual < 1e-12);
  const double fx = o.fixed.y[0];
  CHECK(std::min(std::fabs(fx), std::fabs(fx - 0.75)) < 1e-10);

  // where the map works at the mean, Newton from the mean is kept
  const SectionMap g = [&](const Eigen::VectorXd& v, Eigen::VectorXd& next, Eigen::VectorXd& out) {
    next = Eigen::VectorXd::Constant(1, logistic(v[0]));
    out = Eigen::VectorXd::Zero(1);
    return true;
  };
  const OrbitNewton m = newton_from_orbit(g, y0, set);
  REQUIRE(m.fixed.converged);
  CHECK(m.start == "mean of the located sections");

  // a map that fails at y0 is not tried
  const SectionMap dead = [](const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::VectorXd&) { return false; };
  CHECK_FALSE(newton_from_orbit(dead, y0, set).tried);
}
