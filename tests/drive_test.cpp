// The drive of a run: push onsets given as a phase of the steady gait's step period, and the
// push times a run reports (only pushes that began).
#include <catch2/catch.hpp>

#include <cmath>

#include "core/engine/report.h"
#include "core/engine/simulate.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

using Steady = test::SteadyGait;

const Steady& steady() { return test::steady_gait(6.0); }

}  // namespace

TEST_CASE("a push onset as a phase is that fraction of the steady gait's step period after the BSP",
          "[drive]") {
  const Steady& g = steady();
  const double step_period = 0.5 * g.snap.period;
  for (double phase : {0.1, 0.4, 0.75}) {
    Scenario by_phase = g.sc, by_delay = g.sc;
    by_phase.pushes = {test::push_after(OnsetRef::left_bsp, 1, 0.0, 60.0)};
    by_phase.pushes[0].onset.phase = phase;
    by_delay.pushes = {test::push_after(OnsetRef::left_bsp, 1, phase * step_period, 60.0)};
    const RunResult a = simulate(g.m, by_phase, &g.snap), b = simulate(g.m, by_delay, &g.snap);
    INFO("phase " << phase);
    REQUIRE(std::isfinite(a.first_push_time));
    CHECK(a.first_push_time == b.first_push_time);
    CHECK(a.outcome == b.outcome);
    CHECK(a.rk4_steps == b.rk4_steps);
    // the onset lies that far after the second left BSP of the run
    int left = 0;
    double t_bsp = NAN;
    for (const BspRecord& r : a.bsps)
      if (r.leg == kLeft && left++ == 1) t_bsp = r.t;
    CHECK(a.first_push_time - t_bsp == Approx(phase * step_period).margin(g.sc.dt));
  }
}

TEST_CASE("a phase onset needs a BSP reference and a steady-gait start", "[drive]") {
  const auto bad = [](const char* text) {
    try {
      scenario_from_json(Json::parse(text));
    } catch (const ConfigError& e) {
      return e.path();
    }
    return std::string("(accepted)");
  };
  CHECK(bad(R"({"pushes": [{"onset": {"after": "time", "time": 1, "phase": 0.3}}]})") == "pushes[0].onset.phase");
  CHECK(bad(R"({"start": "initial", "pushes": [{"onset": {"phase": 0.3}}]})") == "pushes[0].onset.phase");
  CHECK(bad(R"({"pushes": [{"onset": {"phase": -0.1}}]})") == "pushes[0].onset.phase");
  CHECK(bad(R"({"pushes": [{"onset": {"phase": 0.3}}]})") == "(accepted)");
}

TEST_CASE("a run that falls before a push begins reports no push time, so no negative time to fall",
          "[drive]") {
  // from the start state with the body thrown backward, the run falls within a second; the
  // push is set for t = 5 s
  Scenario sc;
  sc.start = StartKind::initial;
  sc.initial.xd1 = -3.0;
  sc.stop.duration = 8.0;
  Push p;
  p.force = 50.0;
  p.onset.after = OnsetRef::time;
  p.onset.time = 5.0;
  sc.pushes = {p};
  const RunResult r = simulate(make_model(sc.model), sc, nullptr);
  REQUIRE(r.outcome != Outcome::walking);
  REQUIRE(r.fall_time < 5.0);
  CHECK(std::isnan(r.first_push_time));
  CHECK(std::isnan(r.last_push_end));
  // a push that began is reported, and a fall after it comes after its onset
  sc.pushes[0].onset.time = 0.1;
  sc.pushes[0].force = 0.0;
  const RunResult q = simulate(make_model(sc.model), sc, nullptr);
  REQUIRE(q.outcome != Outcome::walking);
  CHECK(q.first_push_time == Approx(0.1));
  CHECK(q.fall_time > q.first_push_time);
}
