// reinit mfpt: the config's checks, seed reproducibility (1 vs 2 threads, shards merged, resume
// after kill -9), common random numbers across policies, and the report's fields.
#include <catch2/catch.hpp>

#include <cstdio>

#include "core/engine/report.h"
#include "sweep/random/mfpt.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

const char* kConfig = R"({
  "push_process": {"probability": 0.7, "force": {"uniform": [40, 140]}, "delay": {"uniform": [0.05, 0.25]},
                   "duration": 0.1, "max_steps": 6},
  "stop": {"duration": 10},
  "realisations": 10, "seed": 5
})";

Json report(const std::string& name, const std::string& args, const std::string& env = "") {
  const std::string out = test::temp_dir() + "/" + name;
  const test::Ran r = test::run_reinit("mfpt " + args + " -o " + out, env);
  INFO(r.err);
  REQUIRE(r.code == 0);
  return Json::parse(test::read_text(out));
}

// kConfig with a table policy: phi_c -0.1 at no impulse to -0.25 at 14 N s
Json with_table_policy() {
  Json b = Json::parse(kConfig);
  b["phi_c_policy"] = Json{{"type", "table"}, {"impulse", {0, 14}}, {"phi_c", {-0.1, -0.25}}};
  return b;
}

// the reports of kConfig without and with the table policy, run once for the tests that compare them
const std::pair<Json, Json>& policy_reports() {
  static const std::pair<Json, Json> r{
      report("policy_a.json", test::write_temp("policy_a_cfg.json", kConfig)),
      report("policy_b.json", test::write_temp("policy_b_cfg.json", with_table_policy().dump()))};
  return r;
}

// what must agree bit for bit between two runs of one config
Json results(const Json& doc) {
  Json j;
  for (const char* k : {"mfpt_steps", "mfpt_seconds", "survival", "fall_classes", "records", "config_hash"}) j[k] = doc[k];
  return j;
}

}  // namespace

TEST_CASE("mfpt config: realisations and seed at the top, the process's own seed refused", "[mfpt][config]") {
  const MfptConfig c = mfpt_from_json(Json::parse(kConfig));
  CHECK(c.realisations == 10);
  CHECK(c.sc.push_process.seed == 5);
  CHECK(realisation_scenario(c, 3).push_process.realisation == 3);
  const test::BadConfig bad[] = {
      {"no realisations", R"({"push_process": {"probability": 0.5, "force": 10}})", "realisations"},
      {"zero realisations", R"({"realisations": 0, "push_process": {"probability": 0.5, "force": 10}})", "realisations"},
      {"seed not an integer", R"({"realisations": 3, "seed": 1.5, "push_process": {"probability": 0.5, "force": 10}})", "seed"},
      {"no process", R"({"realisations": 3})", "push_process"},
      {"no pushes", R"({"realisations": 3, "push_process": {"force": 10}})", "push_process.probability"},
      {"its own seed", R"({"realisations": 3, "push_process": {"probability": 0.5, "force": 10, "seed": 2}})",
       "push_process.seed"},
      {"unknown key", R"({"realisations": 3, "push_process": {"probability": 0.5, "force": 10, "forse": 2}})",
       "push_process.forse"},
  };
  test::check_refused(bad, mfpt_from_json);
  // on the command line: exit 2 naming the field
  const std::string path = test::write_temp("mfpt_bad.json", R"({"realisations": 3, "push_process": {"probability": 2, "force": 1}})");
  const test::Ran r = test::run_reinit("mfpt " + path + " -o " + test::temp_dir() + "/bad_out.json");
  CHECK(r.code == 2);
  CHECK(r.err.find("push_process.probability") != std::string::npos);
}

TEST_CASE("mfpt: the same bits on 1 and 2 threads, merged shards and after a kill -9", "[mfpt][determinism]") {
  const std::string cfg = test::write_temp("mfpt.json", kConfig);
  const Json one = report("mfpt1.json", cfg + " -j 1");
  const Json two = report("mfpt2.json", cfg + " -j 2 --csv " + test::temp_dir() + "/mfpt2.csv");
  CHECK(results(one) == results(two));
  REQUIRE(one["records"].size() == 10);
  CHECK(test::count_lines(test::temp_dir() + "/mfpt2.csv") == 11);
  // the report's parts
  CHECK(one["mfpt_steps"]["ci95"][0].get<double>() <= one["mfpt_steps"]["estimate"].get<double>());
  CHECK(one["survival"]["s"].size() == 7);  // k = 0..max_steps
  CHECK(one["survival"]["s"][0] == 1.0);
  int classes = 0;
  for (const auto& c : one["fall_classes"].items()) classes += c.value().get<int>();
  CHECK(classes == 10);

  const Json s0 = report("mfpt_s0.json", cfg + " --shard 0/2"), s1 = report("mfpt_s1.json", cfg + " --shard 1/2");
  CHECK(s0["records"].size() == 5);
  const std::string merged = test::temp_dir() + "/mfpt_merged.json";
  const test::Ran m = test::run_reinit("merge " + test::temp_dir() + "/mfpt_s1.json " + test::temp_dir() + "/mfpt_s0.json -o " + merged);
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(results(Json::parse(test::read_text(merged))) == results(one));
  const test::Ran missing = test::run_reinit("merge " + test::temp_dir() + "/mfpt_s1.json -o " + merged);
  CHECK(missing.code == 2);

  // killed after 4 of 200 realisations (10 would end before the kill on a loaded machine)
  Json many = Json::parse(kConfig);
  many["realisations"] = 200;
  const std::string many_cfg = test::write_temp("mfpt_many.json", many.dump());
  const Json whole = report("mfpt_many_whole.json", many_cfg + " -j 2");
  const std::string out = test::temp_dir() + "/mfpt_killed.json";
  CHECK(test::kill_when_journalled({"mfpt", many_cfg, "-j", "1", "-o", out}, out + ".journal", 4));
  REQUIRE(test::count_lines(out + ".journal") >= 2);
  const test::Ran resumed = test::run_reinit("mfpt " + many_cfg + " -j 2 -o " + out);
  INFO(resumed.err);
  REQUIRE(resumed.code == 0);
  const Json r = Json::parse(test::read_text(out));
  CHECK(r["run"]["cells_resumed"].get<size_t>() >= 1);
  CHECK(r["run"]["cells_resumed"].get<size_t>() < 200);
  CHECK(results(r) == results(whole));
}

TEST_CASE("mfpt: with and without a policy, the same seed meets the same pushes (common random numbers)", "[mfpt][crn]") {
  const Json &ra = policy_reports().first, &rb = policy_reports().second;
  int compared = 0;
  for (size_t i = 0; i < 10; ++i) {
    const Json &pa = ra["records"][i]["pushes"], &pb = rb["records"][i]["pushes"];
    for (size_t k = 0; k < std::min(pa.size(), pb.size()); ++k, ++compared) {
      CHECK(pa[k]["bsp"] == pb[k]["bsp"]);
      CHECK(pa[k]["force"] == pb[k]["force"]);
      CHECK(pa[k]["direction"] == pb[k]["direction"]);
    }
    if (ra["records"][i]["censored"].get<bool>() && rb["records"][i]["censored"].get<bool>()) CHECK(pa.size() == pb.size());
  }
  CHECK(compared > 5);
}

TEST_CASE("mfpt records: the phi_c each BSP walked with, a table policy's choice at the pushed ones", "[mfpt][policy]") {
  const Json &ra = policy_reports().first, &rb = policy_reports().second;
  int pushed = 0;
  for (size_t i = 0; i < 10; ++i) {
    const Json &na = ra["records"][i], &nb = rb["records"][i];
    // one per BSP walked: all of them when censored, those before the falling step otherwise
    CHECK(na["phi_c"].size() == static_cast<size_t>(na["steps"].get<int>() - (na["censored"].get<bool>() ? 0 : 1)));
    for (const Json& v : na["phi_c"]) CHECK(v.get<double>() == -0.1);
    // a push after process BSP k (its delay < 0.25 s is within the step) sets the value for the
    // run's BSP k + 1: -0.1 - 0.15 F 0.1 / 14 from the table; the other BSPs phi_c_normal
    for (size_t k = 0; k < nb["phi_c"].size(); ++k) {
      double want = -0.1;
      for (const Json& p : nb["pushes"])
        if (p["bsp"].get<size_t>() == k) want = -0.1 - 0.15 * p["force"].get<double>() * 0.1 / 14.0, ++pushed;
      CHECK(nb["phi_c"][k].get<double>() == Approx(want).margin(1e-9));
    }
  }
  CHECK(pushed > 3);
  const std::string csv = test::temp_dir() + "/phis_b.csv";
  const std::string cfg = test::write_temp("phis_b_cfg.json", with_table_policy().dump());
  REQUIRE(test::run_reinit("mfpt " + cfg + " --csv " + csv + " -o " + test::temp_dir() + "/phis_b2.json").code == 0);
  CHECK(test::read_text(csv).find(",phi_c\n") != std::string::npos);
}

TEST_CASE("mfpt --dry-run estimates and writes nothing", "[mfpt]") {
  const std::string cfg = test::write_temp("mfpt_dry.json", kConfig);
  const test::Ran r = test::run_reinit("mfpt " + cfg + " --dry-run -j 1");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(r.out.find("realisations: 10") != std::string::npos);
  CHECK(r.out.find("estimated wall time") != std::string::npos);
}
