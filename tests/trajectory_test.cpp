// A trajectory's columns hold what their names say, and horizontal positions count from the
// run's own start (x1 = 0), not from where the walk to the steady gait began.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/engine/simulate.h"

using namespace reinit;

TEST_CASE("a trajectory from the steady gait starts at x1 = 0 and its ankle columns follow the body",
          "[trajectory]") {
  Scenario sc;
  sc.stop.duration = 2.0;
  sc.output.every = 1;
  const Model m = make_model(sc.model);
  const Snapshot s = make_snapshot(m, sc);
  REQUIRE(s.converged);
  REQUIRE(s.x[ix::x1] > 5.0);  // the walk to the gait went far
  Trajectory tr;
  simulate(m, sc, &s, &tr);
  REQUIRE(tr.rows.size() > 100);
  const auto col = [&](const char* name) {
    return static_cast<size_t>(std::find(tr.columns.begin(), tr.columns.end(), name) - tr.columns.begin());
  };
  const size_t x1 = col("x1"), x3 = col("x3"), x4 = col("x4"), alx = col("ankle_lx"), t = col("t");
  REQUIRE(alx < tr.columns.size());
  // the first row is one step in: x1 is the hip's travel over that step
  CHECK(std::fabs(tr.rows[0][x1]) < 2.0 * sc.dt * 2.0);
  CHECK(tr.rows[0][t] == Approx(sc.dt));
  for (const auto& r : tr.rows) {
    // ankle x = hip x + l1 sin x3 + l2 sin x4 in the run's own frame
    const double expect = r[x1] + m.params.body.l1 * std::sin(r[x3]) + m.params.body.l2 * std::sin(r[x4]);
    REQUIRE(r[alx] == Approx(expect).margin(1e-12));
  }
}
