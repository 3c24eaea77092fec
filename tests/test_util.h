// Shared helpers of the test suite.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/engine/report.h"
#include "core/engine/simulate.h"
#include "core/engine/snapshot.h"
#include "core/io/config_io.h"
#include "core/model/scenario.h"

namespace reinit::test {

// one row of a bad-config table: a config text and the field its error must name
struct BadConfig {
  const char* name;
  const char* text;
  const char* field;
};

// each bad config, read by parse(Json), is refused with a ConfigError naming its field
template <size_t N, class Parse>
void check_refused(const BadConfig (&bad)[N], Parse parse) {
  for (const BadConfig& b : bad) {
    INFO(b.name);
    try {
      parse(Json::parse(b.text));
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK(e.path() == b.field);
    }
  }
}

// a push `delay` after the index-th BSP of that kind
inline Push push_after(OnsetRef after, int index, double delay, double force = 0.0) {
  Push p;
  p.force = force;
  p.onset.after = after;
  p.onset.index = index;
  p.onset.delay = delay;
  return p;
}

// a scenario that stops `horizon` BSPs after its last push, and once back at the steady gait
inline Scenario scenario_until(double duration, int horizon) {
  Scenario sc;
  sc.stop.duration = duration;
  sc.stop.horizon = horizon;
  sc.stop.stop_on_recovery = true;
  return sc;
}

inline std::string source_path(const std::string& rel) { return std::string(REINIT_SOURCE_DIR) + "/" + rel; }

// the example configs configs/PREFIX*.json, sorted: the tests that load or dry-run each
inline std::vector<std::string> example_configs(const std::string& prefix) {
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::directory_iterator(source_path("configs"))) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && name.rfind(prefix, 0) == 0) paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// reference data kept in the repository (tests/data): a fresh clone needs nothing beside it
inline std::string reference_path(const std::string& name) {
  return std::string(REINIT_SOURCE_DIR) + "/tests/data/" + name;
}

// a model with ground, damping and every torque off: a free 5-link chain under gravity
inline ModelParams conservative_params() {
  ModelParams p;
  p.ground.k_g = p.ground.b_g = 0;
  JointParams& j = p.joints;
  j.k_r = j.b_r = j.b = 0;
  j.p1 = j.p2 = j.p3 = j.p4 = j.p5 = j.p6 = 0;
  j.p_e1 = j.p_v1 = j.p_e2 = j.p_v2 = 0;
  p.posture.enabled = false;
  return p;
}

// one scratch folder per test run
inline const std::string& temp_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/reinit_test_XXXXXX";
    return std::string(mkdtemp(tmpl));
  }();
  return dir;
}

inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string p = temp_dir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

struct Ran {
  int code;         // exit status (-1 if killed by a signal)
  std::string err;  // what it wrote to stderr
  std::string out;  // what it wrote to stdout
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// run the built reinit with args; env is prepended (e.g. "OMP_NUM_THREADS=1")
inline Ran run_reinit(const std::string& args, const std::string& env = "") {
  const std::string errf = temp_dir() + "/stderr.txt", outf = temp_dir() + "/stdout.txt";
  const std::string cmd = env + " " + std::string(REINIT_BINARY) + " " + args + " >" + outf + " 2>" + errf;
  const int st = std::system(cmd.c_str());
  return Ran{WIFEXITED(st) ? WEXITSTATUS(st) : -1, read_text(errf), read_text(outf)};
}

// lines that end with a newline (a last line cut short by a kill is not one)
inline size_t count_complete_lines(const std::string& path) {
  const std::string t = read_text(path);
  return static_cast<size_t>(std::count(t.begin(), t.end(), '\n'));
}

// a private character device (e.g. 1, 3: a copy of /dev/null) in the test's folder, for the
// cases that write to devices without touching the system's own; "" when not root (mknod)
inline std::string private_device(const std::string& name, unsigned major, unsigned minor) {
  const std::string p = temp_dir() + "/" + name;
  if (std::filesystem::exists(p)) return p;
  if (::geteuid() != 0 || ::mknod(p.c_str(), S_IFCHR | 0666, makedev(major, minor)) != 0) return "";
  return p;
}

// a character device itself (not a link to one)
inline bool is_char_device(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// a test that cannot run here says so in the output CTest keeps, and CTest counts it as skipped
// (SKIP_REGULAR_EXPRESSION in CMakeLists.txt), so that it is never a silent pass
inline void skip_visibly(const std::string& why) { std::printf("reinit-test: skipped: %s\n", why.c_str()); }

inline size_t count_lines(const std::string& path) {
  std::ifstream in(path);
  size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

// run the built reinit with args (stderr discarded) and kill it with SIGKILL once `journal`
// holds `lines` complete lines; true if it reached them and died by the signal (false when it
// ended first or had not reached them in 10 minutes: a sanitizer build is many times slower)
inline bool kill_when_journalled(std::vector<std::string> args, const std::string& journal, size_t lines) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(REINIT_BINARY)};
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, 2);
    ::execv(REINIT_BINARY, argv.data());
    _exit(127);
  }
  int st = 0;
  bool reached = false, ended = false;
  for (int k = 0; k < 60000 && !reached && !ended; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    reached = count_complete_lines(journal) >= lines;
    ended = !reached && ::waitpid(pid, &st, WNOHANG) == pid;
  }
  if (ended) return false;
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &st, 0);
  return reached && WIFSIGNALED(st);
}

// `reinit COMMAND CONFIG -o OUT` on one thread killed once OUT.journal holds `lines` lines (OUT
// not written yet), `torn` appended to the journal (a last line cut short; "" for none), then
// run again on two threads to its end (the test stops unless each step goes so)
inline void kill_and_resume(const std::string& command, const std::string& config, const std::string& out,
                            size_t lines, const std::string& torn = "") {
  const std::string journal = out + ".journal";
  REQUIRE(kill_when_journalled({command, config, "-o", out, "-j", "1"}, journal, lines));
  REQUIRE(std::filesystem::exists(journal));
  REQUIRE(!std::filesystem::exists(out));
  if (!torn.empty()) std::ofstream(journal, std::ios::app) << torn;
  REQUIRE(run_reinit(command + " " + config + " -o " + out + " -j 2").code == 0);
}

// `reinit COMMAND CONFIG` split into n shards run on one thread each, shard i written to
// STEM<i>.json: the shards' paths (the test stops unless each exits 0)
inline std::vector<std::string> run_shards(const std::string& command, const std::string& config,
                                           const std::string& stem, int n) {
  std::vector<std::string> paths;
  for (int i = 0; i < n; ++i) {
    const std::string shard = std::to_string(i) + "/" + std::to_string(n);
    INFO("shard " << shard);
    paths.push_back(stem + std::to_string(i) + ".json");
    REQUIRE(run_reinit(command + " " + config + " -o " + paths.back() + " --shard " + shard + " -j 1").code == 0);
  }
  return paths;
}

// the default scenario with this stop.duration, its model and its steady gait, made once per
// duration (Catch runs tests on one thread); the test stops unless the gait converged
struct SteadyGait {
  Scenario sc;
  Model m;
  Snapshot snap;
};
inline const SteadyGait& steady_gait(double duration) {
  static std::map<double, SteadyGait> made;
  auto it = made.find(duration);
  if (it == made.end()) {
    SteadyGait g;
    g.sc.stop.duration = duration;
    g.m = make_model(g.sc.model);
    g.snap = make_snapshot(g.m, g.sc);
    it = made.emplace(duration, std::move(g)).first;
  }
  REQUIRE(it->second.snap.converged);
  return it->second;
}

}  // namespace reinit::test
