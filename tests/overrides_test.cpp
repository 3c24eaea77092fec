// --set PATH=VALUE (core/model/overrides.h): paths into the document and into a sweep's base,
// values read as JSON or as a word, errors naming the path; on every command that reads a
// config; and sweep --cell by axis values.
#include <catch2/catch.hpp>

#include <string>

#include "core/io/error.h"
#include "core/model/overrides.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

TEST_CASE("set: --set puts a value at a field path, into base for a sweep's scenario fields", "[cli][set]") {
  Json sweep = Json::parse(R"({"base": {"pushes": [{"force": 10}]}, "axes": [], "horizon": 20})");
  apply_set_argument(sweep, "pushes[0].force=120");
  CHECK(sweep["base"]["pushes"][0]["force"] == 120);
  CHECK_FALSE(sweep.contains("pushes"));
  apply_set_argument(sweep, "horizon=5");  // a key of the sweep document itself
  CHECK(sweep["horizon"] == 5);
  apply_set_argument(sweep, "base.dt=1e-4");
  CHECK(sweep["base"]["dt"] == 1e-4);
  apply_set_argument(sweep, "pushes[1].force=7");  // one past the end appends
  CHECK(sweep["base"]["pushes"].size() == 2);
  apply_set_argument(sweep, "phi_c_policy.type=linear");  // a bare word is a string
  CHECK(sweep["base"]["phi_c_policy"]["type"] == "linear");
  apply_set_argument(sweep, "adaptive={\"initial\": [11, 6]}");
  CHECK(sweep["adaptive"]["initial"][1] == 6);
  apply_set_argument(sweep, "note=a=b");  // only the first '=' splits
  CHECK(sweep["note"] == "a=b");

  Json scen = Json::parse(R"({"pushes": [{"force": 10}]})");  // a scenario has no base
  apply_set_argument(scen, "stop.duration=3");
  CHECK(scen["stop"]["duration"] == 3);
}

TEST_CASE("set: --set refuses malformed paths and paths through the wrong kind, naming them", "[cli][set]") {
  Json doc = Json::parse(R"({"pushes": [{"force": 10}], "dt": 5e-4})");
  const char* bad[] = {"pushes[3].force=1", "dt.x=1", "pushes.force=1", "=3", "noequals", "a..b=1", "pushes[x]=1",
                       "pushes[0].=1", "pushes[999999]=1"};
  for (const char* b : bad) {
    INFO(b);
    Json copy = doc;
    REQUIRE_THROWS_AS(apply_set_argument(copy, b), ConfigError);
    try {
      apply_set_argument(copy, b);
    } catch (const ConfigError& e) {
      CHECK_THAT(e.what(), Contains("--set"));
    }
    CHECK(copy == doc);  // nothing half-applied
  }
}

TEST_CASE("every command that reads a config takes --set, and validates what it sets", "[cli][set]") {
  for (const char* cmd : {"simulate", "snapshot", "sweep", "critical", "mfpt", "optimize", "branch", "calibrate"}) {
    INFO(cmd);
    const test::Ran r = test::run_reinit(std::string(cmd) + " --help");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Contains("--set"));
  }
  const std::string one = test::source_path("configs/one_push.json");
  const test::Ran bad = test::run_reinit("simulate " + one + " --set pushes[0].force=1e9");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Contains("pushes[0].force: value 1e+09 out of range"));
  const test::Ran unknown = test::run_reinit("simulate " + one + " --set stop.durration=1");
  CHECK(unknown.code == 2);
  CHECK_THAT(unknown.err, Contains("stop.durration: unknown key"));
  const test::Ran ok = test::run_reinit("simulate " + one + " --set stop.duration=1.5 --no-bsps");
  REQUIRE(ok.code == 0);
  CHECK_THAT(ok.out, Contains("\"t_end\": 1.5"));
}

TEST_CASE("sweep --cell takes axis values: the nearest grid value, or an error naming the axis", "[cli][cell]") {
  const std::string demo = test::source_path("configs/sweep_demo.json");
  // 41 forces 0..160 N (step 4) x 26 phi_c -0.4..0.1 (step 0.02): 120 N, -0.22 rad is 30 * 26 + 9
  const test::Ran by_value = test::run_reinit("sweep " + demo + " --cell 'push force=121,phi_c_schedule.values[0]=-0.2201'");
  REQUIRE(by_value.code == 0);
  CHECK_THAT(by_value.err, Contains("is cell 789"));
  const test::Ran by_index = test::run_reinit("sweep " + demo + " --cell 789");
  CHECK(by_index.out == by_value.out);
  CHECK_THAT(by_index.out, Contains("\"force\": 120.0"));
  CHECK_THAT(by_index.out, Contains("-0.22"));
  CHECK_THAT(by_index.out, !Contains("-0.22000000000000"));  // written as the value it is
  const char* bad[][2] = {{"push force=120", "is not given"},
                          {"push force=900,phi_c_schedule.values[0]=0", "lies outside its values"},
                          {"pushforce=120,phi_c_schedule.values[0]=0", "no axis named 'pushforce'"},
                          {"push force=abc,phi_c_schedule.values[0]=0", "expected a number"}};
  for (const auto& b : bad) {
    INFO(b[0]);
    const test::Ran r = test::run_reinit("sweep " + demo + " --cell '" + b[0] + "'");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(b[1]));
  }
}
