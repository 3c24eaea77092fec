// The reinit executable and the paths it is given: an output that is an input (or another
// output) is refused before anything runs, by file identity, whatever its spelling.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "tests/test_util.h"

using namespace reinit;

using Catch::Matchers::Contains;
using test::Ran;
using test::read_text;
using test::temp_dir;
using test::write_temp;

namespace {

Ran run(const std::string& args) { return test::run_reinit(args); }

// a folder of its own per test case, so that file names do not collide
std::string fresh_dir(const std::string& name) {
  const std::string d = temp_dir() + "/" + name;
  std::filesystem::create_directories(d);
  return d;
}

// the command was refused with exit 2 naming both paths, and the input is as it was
void check_refused(const std::string& args, const std::string& input, const std::string& text, const std::string& out_path,
                   const std::string& option) {
  INFO(args);
  const Ran r = run(args);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(option) && Contains(input) && Contains(out_path) && Contains("same file"));
  CHECK(read_text(input) == text);
}

const char* kSweep = R"({"base": {"pushes": [{"force": 10, "duration": 0.1}], "stop": {"duration": 2}}, "horizon": 1,
  "axes": [{"path": "pushes[0].force", "values": [0, 10]}]})";

const char* kCritical = R"({"base": {"pushes": [{"force": 10, "duration": 0.1}], "stop": {"duration": 3}}, "horizon": 2,
  "axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 100}, "tolerance": 50}]})";

}  // namespace

TEST_CASE("simulate and snapshot refuse an output that is the config or its snapshot file", "[cli][paths]") {
  const std::string d = fresh_dir("same_sim");
  const std::string text = R"({"stop": {"duration": 0.5}})";
  const std::string cfg = write_temp("same_sim/c.json", text);
  const std::string null = test::private_device("null", 1, 3);  // never the system's /dev/null
  check_refused("simulate " + cfg + " -o " + cfg, cfg, text, cfg, "--output");
  check_refused("simulate " + cfg + " -o " + d + "/refused.json -t " + d + "/../same_sim/c.json", cfg, text, "c.json",
                "--trajectory");
  // through a symbolic link and a hard link: the same file by identity, not by name
  std::filesystem::create_symlink(cfg, d + "/link.json");
  check_refused("simulate " + cfg + " -o " + d + "/link.json", cfg, text, "link.json", "--output");
  REQUIRE(::link(cfg.c_str(), (d + "/hard.json").c_str()) == 0);
  check_refused("simulate " + cfg + " -t " + d + "/hard.json", cfg, text, "hard.json", "--trajectory");
  check_refused("snapshot " + cfg + " -o " + cfg, cfg, text, cfg, "--output");
  // the standard input is the config file
  const Ran piped = run("simulate - -o " + cfg + " < " + cfg);
  CHECK(piped.code == 2);
  CHECK_THAT(piped.err, Contains("--output") && Contains("same file"));
  CHECK(read_text(cfg) == text);
  // the snapshot file a config names is an input too
  const std::string snap_text = "{\"not\": \"read\"}";
  const std::string snap = write_temp("same_sim/s.json", snap_text);
  const std::string with_snap = write_temp("same_sim/w.json", R"({"snapshot": {"file": ")" + snap + R"("}})");
  check_refused("simulate " + with_snap + " -o " + snap, snap, snap_text, snap, "--output");
  check_refused("snapshot " + with_snap + " -o " + snap, snap, snap_text, snap, "--output");
  // a path not yet there is no input; the run goes ahead
  CHECK(run("simulate " + cfg + " -o " + d + "/new.json -t " + (null.empty() ? d + "/new.csv" : null)).code == 0);
  CHECK(std::filesystem::exists(d + "/new.json"));
  // one character device for both outputs discards both: allowed
  if (null.empty()) {
    test::skip_visibly("not root: no private /dev/null copy (mknod) for two outputs on one device");
  } else {
    CHECK(run("simulate " + cfg + " -o " + null + " -t " + null).code == 0);
    CHECK(test::is_char_device(null));
  }
}

TEST_CASE("sweep, critical and merge refuse an output that is an input or another output", "[cli][paths]") {
  const std::string d = fresh_dir("same_sweep");
  const std::string cfg = write_temp("same_sweep/sweep.json", kSweep);
  check_refused("sweep " + cfg + " -o " + cfg, cfg, kSweep, cfg, "--output");
  check_refused("sweep " + cfg + " -o " + d + "/m.json --csv " + d + "/./sweep.json", cfg, kSweep, "/./sweep.json", "--csv");
  const Ran two = run("sweep " + cfg + " -o " + d + "/x --csv " + d + "/../same_sweep/x");
  CHECK(two.code == 2);
  CHECK_THAT(two.err, Contains("--csv") && Contains("--output") && Contains("same file"));
  CHECK(!std::filesystem::exists(d + "/x"));
  CHECK(!std::filesystem::exists(d + "/x.journal"));
  const Ran journal = run("sweep " + cfg + " -o " + d + "/y --csv " + d + "/y.journal");
  CHECK(journal.code == 2);
  CHECK_THAT(journal.err, Contains("--csv") && Contains("journal"));
  const std::string crit = write_temp("same_sweep/crit.json", kCritical);
  check_refused("critical " + crit + " -o " + crit, crit, kCritical, crit, "--output");
  check_refused("critical " + crit + " -o " + d + "/c.json --csv " + crit, crit, kCritical, crit, "--csv");
  const Ran crit_two = run("critical " + crit + " -o " + d + "/z --csv " + d + "/z");
  CHECK(crit_two.code == 2);
  CHECK_THAT(crit_two.err, Contains("--csv") && Contains("same file"));
  // merge: refused before any shard is read (these are not even maps)
  const std::string s0 = write_temp("same_sweep/s0.json", "{}"), s1 = write_temp("same_sweep/s1.json", "[]");
  check_refused("merge -o " + s1 + " " + s0 + " " + s1, s1, "[]", s1, "--output");
  check_refused("merge -o " + d + "/merged.json --csv " + s0 + " " + s0 + " " + s1, s0, "{}", s0, "--csv");
}

TEST_CASE("optimize refuses an output that is its config", "[cli][paths]") {
  fresh_dir("same_opt");
  const std::string text = read_text(test::source_path("configs/optimize_constant.json"));
  const std::string cfg = write_temp("same_opt/opt.json", text);
  check_refused("optimize " + cfg + " -o " + cfg, cfg, text, cfg, "--output");
}

TEST_CASE("two outputs on the standard output are refused before anything runs", "[cli][paths]") {
  fresh_dir("two_stdout");
  const std::string text = read_text(test::source_path("configs/optimize_constant.json"));
  const std::string cfg = write_temp("two_stdout/opt.json", text);
  // -o defaults to '-': --scenario - would interleave the two documents on stdout
  for (const std::string& args : {"optimize " + cfg + " --scenario -", "optimize " + cfg + " -o - --scenario -"}) {
    INFO(args);
    const Ran r = run(args);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("--scenario") && Contains("--output") && Contains("standard output"));
    CHECK(r.out.empty());
  }
  // a result resumed from its journal is a file: '-' is refused, and no file named '-' is made
  const std::string d = fresh_dir("two_stdout"), sw = write_temp("two_stdout/sweep.json", kSweep);
  const std::vector<std::string> commands = {
      "sweep " + sw, "critical " + write_temp("two_stdout/critical.json", kCritical),
      "mfpt " + test::source_path("configs/mfpt_example.json"),
      "branch " + test::source_path("configs/steady_walking.json") + " --param model.joints.k_r --from 2000 --to 1900 --steps 1",
      "calibrate " + test::source_path("configs/calibrate_paper.json")};
  for (const std::string& cmd : commands) {
    INFO(cmd);
    const Ran r = test::run_reinit(cmd + " -o -", "cd " + d + " &&");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("--output") && Contains("standard output"));
    CHECK_FALSE(std::filesystem::exists(d + "/-"));
  }
  // a merge goes to the standard output when asked, but only one of its outputs can
  const std::string shards = d + "/s0.json " + d + "/s1.json";
  REQUIRE(run("sweep " + sw + " -o " + d + "/m.json").code == 0);
  REQUIRE(run("sweep " + sw + " --shard 0/2 -o " + d + "/s0.json").code == 0);
  REQUIRE(run("sweep " + sw + " --shard 1/2 -o " + d + "/s1.json").code == 0);
  const Ran m = test::run_reinit("merge -o - " + shards, "cd " + d + " &&");
  CHECK(m.code == 0);
  CHECK(Json::parse(m.out)["results"] == Json::parse(read_text(d + "/m.json"))["results"]);
  CHECK_FALSE(std::filesystem::exists(d + "/-"));
  const Ran two = run("merge -o - --csv - " + shards);
  CHECK(two.code == 2);
  CHECK_THAT(two.err, Contains("--csv") && Contains("standard output"));
}

TEST_CASE("mfpt and policy fit refuse an output that is their input", "[cli][paths]") {
  fresh_dir("same_mfpt");
  const std::string text = read_text(test::source_path("configs/mfpt_example.json"));
  const std::string cfg = write_temp("same_mfpt/m.json", text);
  check_refused("mfpt " + cfg + " -o " + cfg, cfg, text, cfg, "--output");
  check_refused("mfpt " + cfg + " -o " + temp_dir() + "/same_mfpt/r.json --csv " + cfg, cfg, text, cfg, "--csv");
  const std::string map = write_temp("same_mfpt/map.json", "{}");
  check_refused("policy fit " + map + " -o " + map, map, "{}", map, "--output");
}

TEST_CASE("branch and calibrate keep a file at OUT.journal that is not their journal", "[cli][paths][journal]") {
  const std::string d = fresh_dir("foreign_journal");
  const std::vector<std::string> commands = {
      "branch " + test::source_path("configs/steady_walking.json") + " --param model.joints.k_r --from 2000 --to 1900 --steps 1",
      "calibrate " + test::source_path("configs/calibrate_paper.json")};
  for (const std::string& cmd : commands)
    for (const std::string& text : {std::string(), std::string("notes, no newline")}) {
      INFO(cmd << " over a journal holding '" << text << "'");
      const std::string out = d + "/r.json", journal = out + ".journal";
      { std::ofstream(journal) << text; }
      const Ran r = run(cmd + " -o " + out);
      CHECK(r.code == 2);
      CHECK_THAT(r.err, Contains(journal));
      CHECK(read_text(journal) == text);
      CHECK_FALSE(std::filesystem::exists(out));
    }
  // a FIFO there is refused, not opened for writing (which would block) nor replaced
  const std::string out = d + "/f.json", fifo = out + ".journal";
  ::unlink(fifo.c_str());
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  const Ran r = run(commands[0] + " -o " + out);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("not a regular file"));
  struct stat st {};
  CHECK((::stat(fifo.c_str(), &st) == 0 && S_ISFIFO(st.st_mode)));
}

TEST_CASE("a config whose file name is not UTF-8 runs to its end, the name written with \\xHH escapes", "[cli][paths]") {
  const std::string d = fresh_dir("not_utf8");
  const std::string bad = "x\xff";  // not UTF-8
  const std::string mfpt = R"({"push_process": {"probability": 0.5, "force": {"uniform": [20, 60]}, "max_steps": 3},
    "stop": {"duration": 4}, "realisations": 4, "seed": 1})";
  struct Case {
    const char* command;
    std::string config;
    const char* field;  // where the name is written: run.config_file or config_file
  };
  const Case cases[] = {
      {"simulate", R"({"stop": {"duration": 0.5}})", "config_file"},
      {"sweep", kSweep, "run"},
      {"critical", kCritical, "run"},
      {"mfpt", mfpt, "run"},
  };
  for (const Case& c : cases) {
    INFO(c.command);
    const std::string cfg = write_temp("not_utf8/" + std::string(c.command) + bad + ".json", c.config);
    const std::string out = d + "/" + c.command + "_out.json";
    const test::Ran r = run(std::string(c.command) + " '" + cfg + "' -o " + out + (std::string(c.command) == "simulate" ? "" : " -j 1"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const Json j = Json::parse(read_text(out));
    const Json& name = std::string(c.field) == "run" ? j["run"]["config_file"] : j["config_file"];
    CHECK(name.get<std::string>() == d + "/" + c.command + "x\\xFF.json");
  }
  // a map named so: policy fit names it in its output the same way
  const std::string grid = write_temp("not_utf8/grid.json", R"({"base": {"pushes": [{"force": 40, "onset": {"after": "left_bsp",
      "index": 1, "delay": 0.2}}], "phi_c_schedule": {"reference": "push", "values": [-0.1]}, "stop": {"duration": 4}},
    "axes": [{"path": "pushes[0].force", "values": [0, 60]}, {"path": "phi_c_schedule.values[0]", "values": [-0.2, 0.0]}],
    "horizon": 3})");
  const std::string map = d + "/map" + bad + ".json", fit = d + "/fit.json";
  REQUIRE(run("sweep " + grid + " -j 1 -o '" + map + "'").code == 0);
  const test::Ran f = run("policy fit '" + map + "' -o " + fit);
  INFO(f.err);
  REQUIRE(f.code == 0);
  CHECK(Json::parse(read_text(fit))["_fitted_from"].get<std::string>() == d + "/mapx\\xFF.json");
}
