// reinit optimize of a phi_c policy (optimizer/policy_tune): the config's checks name the field,
// a small tuning run ends no worse than its start on its own realisations (run again by
// reinit mfpt of the written config), and 1 and 2 threads give the same search.
#include <catch2/catch.hpp>

#include "optimizer/policy_tune.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// a small linear-policy tuning: 8 realisations of 6 steps, one gain, a short search in 2 starts
Json tune_config() {
  return Json::parse(R"({
    "scenario": {
      "push_process": {"probability": 0.7, "force": {"uniform": [40, 140]}, "delay": {"uniform": [0.05, 0.25]},
                       "duration": 0.1, "max_steps": 6},
      "phi_c_policy": {"type": "linear", "gains": {"xd1": 0.0}},
      "stop": {"duration": 10}
    },
    "realisations": 8, "seed": 5, "objective": "mfpt",
    "tune": {"gains": {"xd1": [-1.5, 1.5]}},
    "optimize": {"algorithm": "GN_CRS2_LM", "maxeval": 8, "local_algorithm": "LN_SBPLX", "local_maxeval": 4, "starts": 2}
  })");
}

// the config with one change at a JSON pointer
std::string with(const std::string& pointer, const Json& value) {
  Json j = tune_config();
  j[Json::json_pointer(pointer)] = value;
  return j.dump();
}

std::string without(const std::string& pointer) {
  Json j = tune_config();
  j[Json::json_pointer(pointer).parent_pointer()].erase(Json::json_pointer(pointer).back());
  return j.dump();
}

}  // namespace

TEST_CASE("policy tuning config: the checks name the field", "[optimizer][policy_tune][config]") {
  const PolicyTuneConfig c = policy_tune_from_json(tune_config());
  REQUIRE(c.params.size() == 1);
  CHECK(c.params[0].name == "gains.xd1");
  CHECK(c.mfpt.realisations == 8);
  CHECK(c.objective == TuneObjective::mfpt);
  const Json table = Json{{"type", "table"}, {"impulse", {0, 14}}, {"phi_c", {-0.1, -0.2}}};
  const std::string t[] = {
      with("/bogus", 1),
      with("/objective", "speed"),
      with("/tune/gains/xd9", Json{0, 1}),
      with("/tune/gains/xd1", Json{2, 1}),
      with("/tune/gains/xd1", Json{0}),
      with("/tune/phi_c", Json{-0.3, 0.1}),
      with("/tune/sd", 1),
      with("/tune", 3),
      with("/scenario/phi_c_policy/type", "none"),
      with("/scenario/phi_c_policy", table),
      with("/scenario/push_process/probability", 0),
      with("/scenario/seed", 2),
      without("/realisations"),
      with("/realisations", 0),
      with("/optimize/algorithm", "GN_FOO"),
      with("/optimize/maxevals", 3),
  };
  Json table_cfg = tune_config();
  table_cfg["scenario"]["phi_c_policy"] = table;
  table_cfg["tune"] = Json{{"phi_c", {-3, 0}}};
  const std::string table_bad = table_cfg.dump();
  const test::BadConfig bad[] = {
      {"unknown key", t[0].c_str(), "bogus"},
      {"objective", t[1].c_str(), "objective"},
      {"unknown observable", t[2].c_str(), "tune.gains.xd9"},
      {"inverted bounds", t[3].c_str(), "tune.gains.xd1"},
      {"one bound", t[4].c_str(), "tune.gains.xd1"},
      {"table values of a linear policy", t[5].c_str(), "tune.phi_c"},
      {"unknown tune key", t[6].c_str(), "tune.sd"},
      {"tune not an object", t[7].c_str(), "tune"},
      {"no policy", t[8].c_str(), "scenario.phi_c_policy.type"},
      {"gains of a table", t[9].c_str(), "tune.gains"},
      {"no pushes", t[10].c_str(), "scenario.push_process.probability"},
      {"seed inside the scenario", t[11].c_str(), "scenario.seed"},
      {"no realisations", t[12].c_str(), "realisations"},
      {"zero realisations", t[13].c_str(), "realisations"},
      {"unknown algorithm", t[14].c_str(), "optimize.algorithm"},
      {"unknown optimize key", t[15].c_str(), "optimize.maxevals"},
      {"table bounds beyond pi/2", table_bad.c_str(), "tune.phi_c"},
  };
  test::check_refused(bad, [](const Json& j) { return policy_tune_from_json(j); });
  // on the command line: exit 2 naming the field and the value
  const test::Ran r = test::run_reinit("optimize " + test::write_temp("tune_bad.json", t[1]) + " -o " + test::temp_dir() + "/tune_bad_out.json");
  CHECK(r.code == 2);
  CHECK(r.err.find("objective") != std::string::npos);
  CHECK(r.err.find("speed") != std::string::npos);
}

TEST_CASE("policy tuning: no worse than the start on its realisations, the same on 1 and 2 threads", "[optimizer][policy_tune]") {
  const std::string cfg = test::write_temp("tune.json", tune_config().dump());
  const std::string dir = test::temp_dir();
  const test::Ran one = test::run_reinit("optimize " + cfg + " -q -j 1 -o " + dir + "/tune1.json --scenario " + dir + "/tune1_mfpt.json");
  INFO(one.err);
  REQUIRE(one.code == 0);
  const test::Ran two = test::run_reinit("optimize " + cfg + " -q -j 2 -o " + dir + "/tune2.json");
  INFO(two.err);
  REQUIRE(two.code == 0);
  const Json a = Json::parse(test::read_text(dir + "/tune1.json")), b = Json::parse(test::read_text(dir + "/tune2.json"));
  for (const char* k : {"x", "objective", "history", "policy", "paired"}) {
    INFO(k);
    CHECK(a[k] == b[k]);
  }
  CHECK(a["tuned"]["records"] == b["tuned"]["records"]);
  CHECK(a["evaluations"].get<int>() == 24);
  CHECK(a["history"].size() == 24);
  // the tuned policy run again is the search's best, and no worse than the starting gains
  CHECK(a["tuned"]["matches_search"] == true);
  CHECK(a["tuned"]["objective"].get<double>() <= a["baseline"]["objective"].get<double>());
  CHECK(a["tuned"]["mfpt_steps"]["estimate"].get<double>() >= a["baseline"]["mfpt_steps"]["estimate"].get<double>());
  CHECK(a["baseline"]["x"] == Json{0.0});
  const int paired = a["paired"]["tuned_longer"].get<int>() + a["paired"]["baseline_longer"].get<int>() + a["paired"]["equal"].get<int>();
  CHECK(paired == 8);
  // reinit mfpt of the written config gives the tuned policy's report
  const test::Ran m = test::run_reinit("mfpt " + dir + "/tune1_mfpt.json -j 2 -o " + dir + "/tune1_check.json");
  INFO(m.err);
  REQUIRE(m.code == 0);
  const Json check = Json::parse(test::read_text(dir + "/tune1_check.json"));
  CHECK(check["mfpt_steps"] == a["tuned"]["mfpt_steps"]);
  CHECK(check["records"] == a["tuned"]["records"]);
}
