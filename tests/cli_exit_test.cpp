// The reinit executable's exit codes: 1 for a run or I/O failure (a full disk, no steady gait),
// 2 for bad input only.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/test_util.h"

using namespace reinit;

using Catch::Matchers::Contains;
using test::Ran;
using test::temp_dir;
using test::write_temp;

namespace {

Ran run(const std::string& args) { return test::run_reinit(args); }

// reinit args with its standard output sent to `out`
Ran run_stdout_to(const std::string& args, const std::string& out) {
  const std::string errf = temp_dir() + "/exit_stderr.txt";
  const int st = std::system((std::string(REINIT_BINARY) + " " + args + " >" + out + " 2>" + errf).c_str());
  return Ran{WIFEXITED(st) ? WEXITSTATUS(st) : -1, test::read_text(errf), ""};
}

// a private copy of /dev/full (every write fails with ENOSPC), or "" when not root
std::string full_device() { return test::private_device("full", 1, 7); }

const char* kSweep = R"({"base": {"pushes": [{"force": 10, "duration": 0.1}], "stop": {"duration": 2}}, "horizon": 1,
  "axes": [{"path": "pushes[0].force", "values": [0, 10]}]})";

}  // namespace

TEST_CASE("a write that fails for want of space exits 1, not 2", "[cli][exit]") {
  const std::string full = full_device();
  const std::string null = test::private_device("null", 1, 3);
  if (full.empty() || null.empty()) {
    test::skip_visibly("not root: no private /dev/full and /dev/null copies (mknod), the ENOSPC cases do not run");
    return;
  }
  const std::string d = temp_dir();
  const std::string sim = write_temp("exit_sim.json", R"({"stop": {"duration": 0.5}})");
  const std::string sweep = write_temp("exit_sweep.json", kSweep);
  const std::string map = d + "/exit_map.json";
  REQUIRE(run("sweep " + sweep + " -o " + map + " -j 1 --shard 0/1").code == 0);
  struct Case {
    const char* what;
    std::string args;
  };
  const Case cases[] = {
      {"summary", "simulate " + sim + " -o " + full},
      {"trajectory", "simulate " + sim + " -o " + null + " -t " + full},
      {"snapshot", "snapshot " + sim + " -o " + full},
      {"map", "sweep " + sweep + " -j 1 -o " + full},
      {"map CSV", "sweep " + sweep + " -j 1 -o " + d + "/exit_map2.json --csv " + full},
      {"merge", "merge -o " + full + " " + map},
      {"merge CSV", "merge -o " + d + "/exit_merged.json --csv " + full + " " + map},
  };
  for (const Case& c : cases) {
    INFO(c.what << ": reinit " << c.args);
    const Ran r = run(c.args);
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("No space left on device"));
  }
  for (const char* args : {"defaults", "defaults --describe"}) {
    INFO(args << " > " << full);
    const Ran r = run_stdout_to(args, full);
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("standard output") && Contains("No space left on device"));
  }
  const Ran summary = run_stdout_to("simulate " + sim + " -o -", full);
  CHECK(summary.code == 1);
  CHECK_THAT(summary.err, Contains("standard output") && Contains("No space left on device"));
  std::filesystem::remove(full + ".journal");
}

TEST_CASE("optimize with no steady gait exits 1 like simulate", "[cli][exit]") {
  const char* scenario = R"("start": "snapshot", "snapshot": {"min_strides": 2, "max_strides": 3},
    "pushes": [{"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 4, "delay": 0.15}}],
    "stop": {"duration": 5.0, "horizon": 3})";
  const Ran sim = run("simulate " + write_temp("nogait_sim.json", std::string("{") + scenario + "}"));
  CHECK(sim.code == 1);
  CHECK_THAT(sim.err, Contains("steady gait was not reached"));
  const std::string opt = std::string(R"({"scenario": {)") + scenario +
                          R"(}, "optimize": {"window": {"length": 1}, "maxeval": 4, "local_maxeval": 2, "starts": 1}})";
  const Ran o = run("optimize -q " + write_temp("nogait_opt.json", opt) + " -o " + temp_dir() + "/nogait_out.json");
  CHECK(o.code == 1);
  CHECK_THAT(o.err, Contains("steady gait was not reached"));
}
