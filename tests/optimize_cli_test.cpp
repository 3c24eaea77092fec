// reinit optimize on the command line: the found schedule as a runnable scenario, --dry-run,
// progress lines; and reinit defaults --describe.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "core/model/field_docs.h"
#include "tests/test_util.h"

using namespace reinit;

using Catch::Matchers::Contains;
using test::Ran;
using test::temp_dir;
using test::write_temp;

namespace {

const char* kTiny = R"({
  "scenario": {
    "pushes": [
      {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 4, "delay": 0.15}},
      {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 5, "delay": 0.15}}
    ],
    "stop": {"duration": 8.0, "horizon": 5}
  },
  "optimize": {"window": {"length": 2}, "lower": -0.3, "upper": 0.0,
               "maxeval": 8, "local_maxeval": 4, "starts": 1, "seed": 2},
  "verify": {"duration": 8.0, "pushes_stop": false}
})";

}  // namespace

TEST_CASE("optimize --scenario writes a scenario that simulate runs to the reported outcome", "[optimizer][cli]") {
  const std::string cfg = write_temp("tiny_opt.json", kTiny);
  const std::string out = temp_dir() + "/tiny_out.json", sc = temp_dir() + "/tiny_found.json",
                    sim = temp_dir() + "/tiny_sim.json";
  const Ran o = test::run_reinit("optimize " + cfg + " -o " + out + " --scenario " + sc);
  REQUIRE(o.code == 0);
  // not a terminal: plain progress lines with the evaluation count and an ETA
  CHECK_THAT(o.err, Contains("optimize: ") && Contains("/12 evaluations") && Contains("ETA"));
  REQUIRE(test::run_reinit("simulate " + sc + " -o " + sim).code == 0);
  const Json j = read_json_file(out), s = read_json_file(sim);
  const Json& v = j["verified"];
  CHECK(s["result"]["outcome"] == v["outcome"]);
  CHECK(s["result"]["t_end"] == v["result"]["t_end"]);
  CHECK(s["result"]["steps"] == v["result"]["steps"]);
  CHECK(s["result"]["min_hip_height"] == v["result"]["min_hip_height"]);
  CHECK(s["config"]["phi_c_schedule"]["values"] == j["schedule"]);
}

TEST_CASE("optimize --dry-run says what it would run and writes nothing", "[optimizer][cli]") {
  const std::string cfg = write_temp("tiny_dry.json", kTiny);
  const std::string out = temp_dir() + "/tiny_dry_out.json";
  const Ran r = test::run_reinit("optimize " + cfg + " --dry-run -o " + out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("1 start(s)") && Contains("at most 12 evaluations"));
  CHECK_THAT(r.out, Contains("calibration: one evaluation") && Contains("estimated wall time"));
  CHECK(!std::filesystem::exists(out));
}

TEST_CASE("defaults --describe prints every field with its unit and description", "[cli][config]") {
  const Ran r = test::run_reinit("defaults --describe");
  REQUIRE(r.code == 0);
  CHECK(r.out == fields_markdown());  // the table docs/config.md holds
  size_t n = 0;
  for (const FieldDoc& f : scenario_fields()) {
    INFO(f.path);
    CHECK(!f.description.empty());
    ++n;
    // a perturbation's 40 state coordinates (delta, direction, scale) share one row
    const size_t dot = f.path.rfind('.');
    const std::string parent = f.path.substr(0, dot + 1);
    if (parent == "perturb[].delta." || parent == "perturb[].direction." || parent == "perturb[].scale." ||
        parent == "push_process.kick.direction." || parent == "push_process.kick.scale.") {
      CHECK_THAT(r.out, Contains("| `" + parent + "NAME` | " + f.default_text + " | NAME's |"));
      continue;
    }
    CHECK_THAT(r.out, Contains("| `" + f.path + "` | " + f.default_text + " | " + f.unit + " |"));
    CHECK_THAT(r.out, Contains(f.description));
  }
  CHECK(n > 50);
}
