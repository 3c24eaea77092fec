// phi_c policies: table interpolation (clamped, bilinear), a table set at the sensed push's
// onset and phi_c_normal from the next BSP, the linear policy at t1 against the steady gait,
// `policy fit` on a hand-made map, and the config's checks.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/engine/drive.h"
#include "core/engine/report.h"
#include "core/engine/simulate.h"
#include "core/model/phi_policy.h"
#include "sweep/config/grid.h"
#include "sweep/random/policy_fit.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

using Steady = test::SteadyGait;

const Steady& steady() { return test::steady_gait(6.0); }

}  // namespace

TEST_CASE("table policy: linear in impulse, bilinear with phase, clamped at the ends", "[policy]") {
  PhiPolicy p;
  p.type = PolicyType::table;
  p.impulse = {0, 4, 8};
  p.phi_c = {-0.1, -0.3, -0.2};
  CHECK(table_phi_c(p, 2, 0) == Approx(-0.2));
  CHECK(table_phi_c(p, 6, 0) == Approx(-0.25));
  CHECK(table_phi_c(p, -5, 0) == Approx(-0.1));
  CHECK(table_phi_c(p, 50, 0) == Approx(-0.2));
  p.phase = {0.0, 1.0};
  p.phi_c = {0.0, 0.1,   // impulse 0
             0.2, 0.3,   // impulse 4
             0.4, 0.9};  // impulse 8
  CHECK(table_phi_c(p, 4, 0.5) == Approx(0.25));
  CHECK(table_phi_c(p, 6, 0.5) == Approx(0.5 * 0.25 + 0.5 * 0.65));
  CHECK(table_phi_c(p, 6, 3.0) == Approx(0.6));  // phase clamped to 1
}

TEST_CASE("a table policy sets phi_c at the push's onset for the coming BSP, then phi_c_normal", "[policy]") {
  const Steady& g = steady();
  Scenario sc = g.sc;
  sc.pushes = {test::push_after(OnsetRef::left_bsp, 0, 0.1, 40.0)};
  sc.phi_c_policy.type = PolicyType::table;
  sc.phi_c_policy.impulse = {0.0, 8.0};  // the push's impulse 40 N x 0.1 s = 4 N s: phi_c -0.2
  sc.phi_c_policy.phi_c = {-0.1, -0.3};
  const RunResult r = simulate(g.m, sc, &g.snap);
  REQUIRE(std::isfinite(r.first_push_time));
  int after = 0;
  for (const BspRecord& b : r.bsps) {
    if (b.t < r.first_push_time) {
      CHECK(b.phi_c == Approx(-0.1));
    } else {
      CHECK(b.phi_c == Approx(after++ == 0 ? -0.2 : -0.1));
    }
  }
  CHECK(after >= 2);
}

TEST_CASE("linear policy: y* from the steady gait at t1, legs mirrored, zero gains change nothing", "[policy]") {
  const Steady& g = steady();
  Observables ys[2];
  steady_observables(g.m, g.snap, g.sc.dt, ys);
  for (int leg = 0; leg < 2; ++leg)
    for (int j = 0; j < kPolicyObservables; ++j) CHECK(std::isfinite(ys[leg][j]));
  CHECK(ys[0][5] > 0.1);  // walking forward at t1
  PhiPolicy p;
  p.type = PolicyType::linear;
  p.steady_set = true;
  p.steady[0] = ys[0], p.steady[1] = ys[1];
  p.gains.k[5] = 0.5;  // xd1
  p.gains.k[1] = -1.0;  // x3: the onset leg's thigh
  State x = State::Zero();
  x[ix::xd1] = ys[1][5] + 0.1;
  x[ix::x5] = ys[1][1] + 0.02;  // a right onset reads x5 as its own thigh
  x[ix::x3] = ys[1][3];
  x[ix::x2] = ys[1][0];
  CHECK(linear_phi_c(p, -0.1, x, kRight) == Approx(-0.1 + 0.5 * 0.1 - 1.0 * 0.02));
  // in a run: zero gains give the run without a policy, bit for bit
  Scenario sc = g.sc, lin = g.sc;
  sc.pushes = lin.pushes = {test::push_after(OnsetRef::left_bsp, 1, 0.1, 50.0)};
  lin.phi_c_policy.type = PolicyType::linear;
  const RunResult a = simulate(g.m, sc, &g.snap), b = simulate(g.m, lin, &g.snap);
  CHECK(a.distance == b.distance);
  CHECK(a.rk4_steps == b.rk4_steps);
  // a gain on the hip speed moves phi_c after the push (the speed departs from y*), and not before
  lin.phi_c_policy.gains.k[5] = 0.5;
  const RunResult c = simulate(g.m, lin, &g.snap);
  bool moved = false;
  for (const BspRecord& r : c.bsps) {
    if (r.t < c.first_push_time) CHECK(r.phi_c == Approx(-0.1).margin(0.01));
    if (r.t > c.first_push_time && std::fabs(r.phi_c + 0.1) > 0.01) moved = true;
  }
  CHECK(moved);
}

namespace {

// 3 forces x 6 phi_c values; W = walking
Json hand_map() {
  const char* rows[3] = {"WWWWWF", "FWWFWF", "FFFFFF"};
  const std::vector<double> phi = {-0.5, -0.4, -0.3, -0.2, -0.1, 0.0};
  Json outcome = Json::array();
  for (const char* r : rows)
    for (int k = 0; k < 6; ++k) outcome.push_back(r[k] == 'W' ? "walking" : "fell_forward");
  return {{"axes", Json::array({Json{{"path", "pushes[0].force"}, {"values", {0.0, 50.0, 100.0}}},
                                    Json{{"path", "phi_c_schedule.values[0]"}, {"values", phi}}})},
              {"shape", {3, 6}},
              {"results", {{"outcome", outcome}}},
              {"config", {{"base", {{"pushes", Json::array({Json{{"force", 10.0}, {"duration", 0.1}}})},
                                    {"phi_c_schedule", {{"values", {-0.1}}}}}}}}};
}

}  // namespace

TEST_CASE("policy fit returns the walking band's centre for each push", "[policy][fit]") {
  Json map = hand_map();
  const Json p = fit_table_policy(map, "hand.json");
  REQUIRE(p["phi_c"].size() == 3);
  CHECK(p["phi_c"][0].get<double>() == Approx(-0.3));   // run -0.5..-0.1
  CHECK(p["phi_c"][1].get<double>() == Approx(-0.35));  // -0.4..-0.3 (first of two runs of 2)
  CHECK(p["phi_c"][2].get<double>() == Approx(-0.1));   // none walks: phi_c_normal
  CHECK(p["impulse"][1].get<double>() == Approx(5.0));  // 50 N x 0.1 s
  // the fitted policy is a valid phi_c_policy
  CHECK_NOTHROW(scenario_from_json(Json{{"phi_c_policy", p}}));
  // an axis the table cannot hold is refused naming the map
  map["axes"].push_back(Json{{"path", "model.joints.k_r"}, {"values", {1.0, 2.0}}});
  CHECK_THROWS_AS(fit_table_policy(map, "hand.json"), ConfigError);
}

TEST_CASE("policy fit with a phase axis", "[policy][fit]") {
  // force (2) x phi_c (3) x phase (2), last axis fastest
  const char* cells = "WF" "WW" "FW"   // force 0: phase 0 walks at phi 0..1, phase 1 at 1..2
                      "FF" "WF" "FF";  // force 10: phase 0 at phi 1, phase 1 none
  Json outcome = Json::array();
  for (int i = 0; i < 12; ++i) outcome.push_back(cells[i] == 'W' ? "walking" : "fell_backward");
  const Json map = {{"axes", Json::array({Json{{"path", "pushes[0].force"}, {"values", {0.0, 10.0}}},
                                          Json{{"path", "phi_c_schedule.values[0]"}, {"values", {-0.3, -0.2, -0.1}}},
                                          Json{{"path", "pushes[0].onset.phase"}, {"values", {0.2, 0.6}}}})},
                    {"shape", {2, 3, 2}},
                    {"results", {{"outcome", outcome}}},
                    {"config", {{"base", {{"pushes", Json::array({Json{{"duration", 0.2}, {"shape", "half_sine"}}})}}}}}};
  const Json p = fit_table_policy(map, "phase.json");
  CHECK(p["phase"] == Json({0.2, 0.6}));
  CHECK(p["phi_c"][0][0].get<double>() == Approx(-0.25));
  CHECK(p["phi_c"][0][1].get<double>() == Approx(-0.15));
  CHECK(p["phi_c"][1][0].get<double>() == Approx(-0.2));
  CHECK(p["phi_c"][1][1].get<double>() == Approx(-0.1));
  CHECK(p["impulse"][1].get<double>() == Approx(10.0 * 0.2 * 2 / kPi).epsilon(1e-4));  // half sine
  CHECK_NOTHROW(scenario_from_json(Json{{"phi_c_policy", p}}));
}

TEST_CASE("reinit policy fit writes the policy", "[policy][fit][cli]") {
  const std::string map = test::write_temp("fit_map.json", hand_map().dump()), out = test::temp_dir() + "/fit_policy.json";
  const test::Ran r = test::run_reinit("policy fit " + map + " -o " + out);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Json p = Json::parse(test::read_text(out));
  CHECK(p["phi_c"] == fit_table_policy(hand_map(), map)["phi_c"]);
  CHECK(scenario_from_json(Json{{"phi_c_policy", p}}).phi_c_policy.impulse.size() == 3);
  const test::Ran bad = test::run_reinit("policy fit " + test::write_temp("not_a_map.json", "{}") + " -o " + out);
  CHECK(bad.code == 2);
  CHECK(bad.err.find("axes") != std::string::npos);
}

TEST_CASE("phi_c policy config: the checks name the field", "[policy][config]") {
  const test::BadConfig bad[] = {
      {"table size", R"({"phi_c_policy": {"type": "table", "impulse": [0, 1], "phi_c": [0.1]}})", "phi_c_policy.phi_c"},
      {"impulse order", R"({"phi_c_policy": {"type": "table", "impulse": [1, 0], "phi_c": [0, 0]}})", "phi_c_policy.impulse[1]"},
      {"no impulse", R"({"phi_c_policy": {"type": "table"}})", "phi_c_policy.impulse"},
      {"ragged rows", R"({"phi_c_policy": {"type": "table", "impulse": [0, 1], "phase": [0, 1], "phi_c": [[0, 0], [0]]}})",
       "phi_c_policy.phi_c[1]"},
      {"with a schedule", R"({"phi_c_policy": {"type": "linear"}, "phi_c_schedule": {"reference": "start", "values": [-0.1]}})",
       "phi_c_policy.type"},
      {"unknown gain", R"({"phi_c_policy": {"type": "linear", "gains": {"trunk": 1}}})", "phi_c_policy.gains.trunk"},
      {"phi_c out of range", R"({"phi_c_policy": {"type": "table", "impulse": [0], "phi_c": [3]}})", "phi_c_policy.phi_c[0]"},
  };
  test::check_refused(bad, [](const Json& j) { return scenario_from_json(j); });
  const Scenario rows = scenario_from_json(Json::parse(
      R"({"phi_c_policy": {"type": "table", "impulse": [0, 1], "phase": [0, 1], "phi_c": [[0, 0.1], [0.2, 0.3]]}})"));
  CHECK(rows.phi_c_policy.phi_c == std::vector<double>{0, 0.1, 0.2, 0.3});
  // a sweep's base reads the same short forms (a fitted policy pasted into a sweep config)
  const SweepConfig sw = sweep_from_json(Json::parse(R"({
      "base": {"start": "snapshot", "pushes": [{"force": 40, "duration": 0.1}],
               "phi_c_policy": {"type": "table", "impulse": [0, 1], "phase": [0, 1], "phi_c": [[0, 0.1], [0.2, 0.3]]}},
      "axes": [{"path": "pushes[0].force", "values": [20, 40]}]})"));
  CHECK(sw.base.phi_c_policy.phi_c == std::vector<double>{0, 0.1, 0.2, 0.3});
  try {
    sweep_from_json(Json::parse(R"({"base": {"phi_c_policy": {"type": "table", "impulse": [0, 1], "phi_c": [[0], 1]}},
                                    "axes": [{"path": "dt", "values": [0.0005]}]})"));
    FAIL("accepted");
  } catch (const ConfigError& e) {
    CHECK(e.path() == "base.phi_c_policy.phi_c[1]");
  }
}
