// The random push process: the Philox4x32-10 generator against Random123's known answers, the
// distributions, common random numbers (a realisation's pushes at its k-th BSP depend only on
// (seed, realisation, k)), and the config's checks.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "core/engine/report.h"
#include "core/engine/simulate.h"
#include "core/model/philox.h"
#include "core/model/push_process.h"
#include "tests/test_util.h"

using namespace reinit;

TEST_CASE("Philox4x32-10 gives Random123's known-answer vectors", "[push_process][rng]") {
  // Random123 tests/kat_vectors, the three "philox4x32 10" lines: counter, key, output
  struct Kat {
    PhiloxCounter c;
    PhiloxKey k;
    PhiloxCounter want;
  };
  const Kat kats[] = {
      {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}},
      {{0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu}, {0xffffffffu, 0xffffffffu},
       {0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}},
      {{0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}, {0xa4093822u, 0x299f31d0u},
       {0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}},
  };
  for (const Kat& t : kats) CHECK(philox4x32_10(t.c, t.k) == t.want);
}

TEST_CASE("process draws: uniforms in (0, 1) and the distributions' moments", "[push_process][rng]") {
  ProcessDistribution uni, logu, normal, choice;
  uni.uniform = {20, 80};
  logu.log_uniform = {10, 1000};
  normal.normal = {50, 10};
  choice.choice = {1, 2, 3};
  const int n = 20000;
  double su = 0, sl = 0, sn = 0, sn2 = 0;
  std::map<double, int> counts;
  for (int i = 0; i < n; ++i) {
    const double u1 = process_uniform(3, i, 7, 0), u2 = process_uniform(3, i, 7, 1);
    REQUIRE(u1 > 0.0);
    REQUIRE(u1 < 1.0);
    su += uni.at(u1, u2);
    sl += std::log10(logu.at(u1, u2));
    const double x = normal.at(u1, u2);
    sn += x, sn2 += x * x;
    ++counts[choice.at(u1, u2)];
  }
  CHECK(su / n == Approx(50).epsilon(0.01));
  CHECK(sl / n == Approx(2.0).epsilon(0.01));  // log10 uniform on [1, 3]
  CHECK(sn / n == Approx(50).epsilon(0.01));
  CHECK(std::sqrt(sn2 / n - (sn / n) * (sn / n)) == Approx(10).epsilon(0.03));
  for (double v : {1.0, 2.0, 3.0}) CHECK(counts[v] == Approx(n / 3.0).epsilon(0.05));
  // a different key, realisation, BSP or slot is a different value
  const double base = process_uniform(3, 5, 7, 0);
  CHECK(process_uniform(4, 5, 7, 0) != base);
  CHECK(process_uniform(3, 6, 7, 0) != base);
  CHECK(process_uniform(3, 5, 8, 0) != base);
  CHECK(process_uniform(3, 5, 7, 1) != base);
  CHECK(process_uniform(3, 5, 7, 0) == base);
}

namespace {

using Steady = test::SteadyGait;

const Steady& steady() { return test::steady_gait(30.0); }

Scenario with_process(const char* json) {
  Json j = Json::parse(json);
  j["stop"] = Json{{"duration", 30.0}};
  return scenario_from_json(j);
}

}  // namespace

TEST_CASE("a realisation meets at its k-th BSP the push drawn for (seed, realisation, k)", "[push_process]") {
  const Steady& g = steady();
  Scenario sc = with_process(R"({"push_process": {"probability": 0.5, "force": {"uniform": [20, 60]},
      "delay": {"uniform": [0.05, 0.2]}, "direction": "both", "duration": 0.1, "max_steps": 12, "seed": 9}})");
  const double T = 0.5 * g.snap.period;
  for (int i = 0; i < 4; ++i) {
    sc.push_process.realisation = i;
    const RunResult r = simulate(g.m, sc, &g.snap);
    INFO("realisation " << i << " " << outcome_name(r.outcome) << " after " << r.n_bsps << " BSPs");
    if (r.outcome == Outcome::walking) CHECK(r.n_bsps == 12);
    CHECK(r.stopped_early == (r.outcome == Outcome::walking));
    size_t met = 0;
    for (int k = 0; k <= r.n_bsps && k < 12; ++k) {
      const ProcessDraw d = draw_push(sc.push_process, static_cast<std::uint32_t>(k), T);
      if (!d.arrives) continue;
      const double t_bsp = k == 0 ? 0.0 : r.bsps[static_cast<size_t>(k - 1)].t;
      if (t_bsp + d.delay >= r.t_end) continue;  // its onset after the end
      REQUIRE(met < r.process_pushes.size());
      const ProcessPush& p = r.process_pushes[met++];
      CHECK(p.bsp == k);
      CHECK(p.force == d.force);
      CHECK(p.onset == Approx(t_bsp + d.delay).margin(sc.dt));
      CHECK(p.duration == Approx(0.1));
    }
    CHECK(met == r.process_pushes.size());
  }
}

TEST_CASE("common random numbers: the same pushes under another phi_c, fewer only after a fall", "[push_process]") {
  const Steady& g = steady();
  Scenario a = with_process(R"({"push_process": {"probability": 0.6, "force": {"uniform": [30, 90]},
      "phase": {"uniform": [0, 0.8]}, "max_steps": 10, "seed": 1, "realisation": 3}})");
  Scenario b = a;
  b.model.posture.phi_c_normal = a.model.posture.phi_c_normal - 0.05;
  const RunResult ra = simulate(g.m, a, &g.snap), rb = simulate(make_model(b.model), b, &g.snap);
  const size_t n = std::min(ra.process_pushes.size(), rb.process_pushes.size());
  REQUIRE(n > 0);
  for (size_t j = 0; j < n; ++j) {
    CHECK(ra.process_pushes[j].bsp == rb.process_pushes[j].bsp);
    CHECK(ra.process_pushes[j].force == rb.process_pushes[j].force);
  }
  if (ra.outcome == Outcome::walking && rb.outcome == Outcome::walking)
    CHECK(ra.process_pushes.size() == rb.process_pushes.size());
}

TEST_CASE("no push process: runs are as before", "[push_process]") {
  const Steady& g = steady();
  Scenario sc = g.sc;
  sc.stop.duration = 4.0;
  sc.pushes = {test::push_after(OnsetRef::left_bsp, 1, 0.1, 60.0)};
  Scenario off = sc;
  off.push_process.force.uniform = {10, 20};  // a distribution without probability: no process
  const RunResult a = simulate(g.m, sc, &g.snap), b = simulate(g.m, off, &g.snap);
  CHECK(a.rk4_steps == b.rk4_steps);
  CHECK(a.distance == b.distance);
  CHECK(b.process_pushes.empty());
}

TEST_CASE("push process config: short forms and the checks name the field", "[push_process][config]") {
  const Scenario s = scenario_from_json(Json::parse(R"({"push_process": {"probability": 0.3, "force": 50}})"));
  CHECK(s.push_process.force.choice == std::vector<double>{50});
  // the written form reads back the same
  CHECK(to_json(scenario_from_json(to_json(s))) == to_json(s));
  const test::BadConfig bad[] = {
      {"two distributions", R"({"push_process": {"probability": 0.3, "force": {"uniform": [1, 2], "choice": [3]}}})",
       "push_process.force"},
      {"uniform of one value", R"({"push_process": {"probability": 0.3, "force": {"uniform": [1]}}})",
       "push_process.force.uniform"},
      {"no force", R"({"push_process": {"probability": 0.3}})", "push_process.force"},
      {"probability above 1", R"({"push_process": {"probability": 1.5, "force": 3}})", "push_process.probability"},
      {"short push", R"({"push_process": {"probability": 0.3, "force": 3, "duration": 1e-5}})", "push_process.duration"},
      {"unknown after", R"({"push_process": {"probability": 0.3, "force": 3, "after": "left"}})", "push_process.after"},
      {"delay below 0", R"({"push_process": {"probability": 0.3, "force": 3, "delay": {"uniform": [-1, 0]}}})",
       "push_process.delay.uniform"},
      {"initial start", R"({"start": "initial", "push_process": {"probability": 0.3, "force": 3}})", "push_process"},
  };
  test::check_refused(bad, [](const Json& j) { return scenario_from_json(j); });
}
