// The reinit executable: exit codes and messages for bad input, and a working simulate.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "core/engine/simulate.h"
#include "core/io/config_io.h"
#include "sweep/random/mfpt.h"
#include "tests/test_util.h"

using namespace reinit;

using test::Ran;
using test::temp_dir;
using test::write_temp;

namespace {
Ran run(const std::string& args) { return test::run_reinit(args); }
}  // namespace

TEST_CASE("each bad config class exits 2 naming the field", "[cli]") {
  using Catch::Matchers::Contains;
  using Case = test::BadConfig;
  const Case cases[] = {
      {"wrong_type", R"({"model": {"ground": {"k_g": "stiff"}}})", "model.ground.k_g"},
      {"unknown_key", R"({"stop": {"durration": 3}})", "stop.durration"},
      {"out_of_range", R"({"model": {"neural": {"time_scale": -1}}})", "model.neural.time_scale"},
      {"bad_enum", R"({"start": "standing"})", "start"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const Ran r = run("simulate " + write_temp(std::string(c.name) + ".json", c.text));
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(c.field));
  }
  const Ran missing = run("simulate " + temp_dir() + "/no_such_file.json");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Contains("no_such_file.json") && Contains("cannot open"));
  const Ran malformed = run("simulate " + write_temp("malformed.json", "{\"dt\": 0.0005,,}"));
  CHECK(malformed.code == 2);
  CHECK_THAT(malformed.err, Contains("malformed.json") && Contains("malformed JSON"));
  const Ran no_arg = run("simulate");
  CHECK(no_arg.code == 2);
  // an output that cannot be written fails before the run, and nothing is written
  const std::string ok = write_temp("short_ok.json", R"({"stop": {"duration": 1.0}})");
  const std::string summary = temp_dir() + "/unwritten_summary.json";
  const Ran bad_traj = run("simulate " + ok + " -o " + summary + " -t " + temp_dir() + "/no_such_dir/t.csv");
  CHECK(bad_traj.code == 2);
  CHECK_THAT(bad_traj.err, Contains("--trajectory") && Contains("no_such_dir"));
  CHECK(!std::filesystem::exists(summary));
  const Ran bad_out = run("simulate " + ok + " -o " + temp_dir() + "/no_such_dir/s.json");
  CHECK(bad_out.code == 2);
  CHECK_THAT(bad_out.err, Contains("--output"));
  // a directory as output or trajectory, the same file for both, a directory as the config
  const Ran dir_out = run("simulate " + ok + " -o " + temp_dir());
  CHECK(dir_out.code == 2);
  CHECK_THAT(dir_out.err, Contains("--output") && Contains("directory"));
  const Ran dir_traj = run("simulate " + ok + " -o " + summary + " -t " + temp_dir());
  CHECK(dir_traj.code == 2);
  CHECK_THAT(dir_traj.err, Contains("--trajectory") && Contains("directory"));
  CHECK(!std::filesystem::exists(summary));
  const Ran same = run("simulate " + ok + " -o " + summary + " -t " + temp_dir() + "/./unwritten_summary.json");
  CHECK(same.code == 2);
  CHECK_THAT(same.err, Contains("--trajectory") && Contains("summary"));
  const Ran dir_cfg = run("simulate " + temp_dir());
  CHECK(dir_cfg.code == 2);
  CHECK_THAT(dir_cfg.err, Contains("is a directory"));
  // absurd magnitudes are refused by name, not integrated into NaN
  const Ran heavy = run("simulate " + write_temp("heavy.json", R"({"model": {"body": {"m1": 1e300}}})"));
  CHECK(heavy.code == 2);
  CHECK_THAT(heavy.err, Contains("model.body.m1") && Contains("1e+300"));
}

TEST_CASE("simulate writes a summary that walks for the example config", "[cli]") {
  const std::string out = temp_dir() + "/summary.json", traj = temp_dir() + "/traj.csv";
  const std::string cfg = write_temp("short.json", R"({"stop": {"duration": 5.0}, "output": {"every": 50}})");
  const Ran r = run("simulate " + cfg + " -o " + out + " -t " + traj);
  REQUIRE(r.code == 0);
  const Json j = read_json_file(out);
  CHECK(j["result"]["outcome"] == "walking");
  CHECK(j["result"]["steps"].get<int>() >= 8);
  CHECK(j["config"]["stop"]["duration"].get<double>() == 5.0);
  CHECK(j.contains("git_commit"));
  std::ifstream t(traj);
  std::string header;
  std::getline(t, header);
  CHECK(header.rfind("t,x1,x2", 0) == 0);
  int rows = 0;
  for (std::string line; std::getline(t, line);) ++rows;
  CHECK(rows == 5.0 / 5e-4 / 50);
}

TEST_CASE("every example scenario in configs/ loads and runs", "[cli][configs]") {
  // scenario configs are those not named sweep_*, optimize_*, critical_*, calibrate_*, shock_* or basin_*
  // (those have their own tests); mfpt_* are scenarios with realisations and a seed: realisation 0 runs here
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("configs"))) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".json" || name.rfind("sweep_", 0) == 0 || name.rfind("optimize_", 0) == 0 ||
        name.rfind("critical_", 0) == 0 || name.rfind("calibrate_", 0) == 0 || name.rfind("shock_", 0) == 0 ||
        name.rfind("basin_", 0) == 0)
      continue;
    INFO(name);
    const Json doc = read_json_file(e.path().string());
    const Scenario sc = name.rfind("mfpt_", 0) == 0 ? mfpt_from_json(doc).sc : scenario_from_json(doc);
    const Model m = make_model(sc.model);
    Snapshot snap;
    if (sc.start == StartKind::snapshot) {
      snap = make_snapshot(m, sc);
      REQUIRE(snap.converged);
    }
    const RunResult r = simulate(m, sc, sc.start == StartKind::snapshot ? &snap : nullptr);
    CHECK(r.t_end > 0.0);
    CHECK(r.n_bsps > 0);
    CHECK(r.outcome != Outcome::diverged);
    ++n;
  }
  CHECK(n >= 3);
}

TEST_CASE("every example critical config in configs/ is dry-run by reinit critical", "[cli][configs][critical]") {
  const std::vector<std::string> configs = test::example_configs("critical_");
  for (const std::string& path : configs) {
    INFO(path);
    const Ran r = run("critical " + path + " --dry-run -j 1");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Matchers::Contains("runs per point"));
  }
  CHECK(configs.size() >= 2);
}
