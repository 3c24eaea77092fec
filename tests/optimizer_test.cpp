// reinit optimize: the NLopt driver on a known minimum, its stops (exception, non-finite values,
// interrupt), determinism over thread counts, the walker objective's ordering, a short search
// that re-simulates to what it reports, and bad optimise configs exiting 2 naming the field.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <omp.h>
#include <sys/wait.h>
#include <csignal>
#include <cstdio>
#include <unistd.h>

#include "core/engine/report.h"
#include "optimizer/nlopt_driver.h"
#include "optimizer/optimize.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

double rosenbrock(const std::vector<double>& x) {
  return (1 - x[0]) * (1 - x[0]) + 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
}

const std::string& opt_temp_dir() { return test::temp_dir(); }

std::string opt_write_temp(const std::string& name, const std::string& text) {
  return test::write_temp(name, text);
}

using OptRan = test::Ran;
using test::run_reinit;

// three 40 N pushes on consecutive steps (phi_c_normal falls), short horizon, tiny budget
const char* kShortConfig = R"({
  "scenario": {
    "pushes": [
      {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 4, "delay": 0.15}},
      {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 5, "delay": 0.15}},
      {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 6, "delay": 0.15}}
    ],
    "stop": {"duration": 10.0, "horizon": 7}
  },
  "optimize": {"window": {"length": 2}, "lower": -0.3, "upper": 0.0,
               "maxeval": 24, "local_maxeval": 12, "starts": 2, "seed": 3},
  "verify": {"duration": 8.0}
})";

}  // namespace

TEST_CASE("the driver finds the Rosenbrock minimum with each algorithm it offers by default",
          "[optimizer][driver]") {
  struct Case {
    const char* global;
    const char* local;
  };
  // the default (CRS2 then SBPLX), the deterministic global alternative, and each stage alone
  const Case cases[] = {{"GN_CRS2_LM", "LN_SBPLX"}, {"GN_DIRECT_L", "LN_SBPLX"}, {"", "LN_SBPLX"},
                        {"GN_CRS2_LM", ""}};
  for (const Case& c : cases) {
    INFO(c.global << " + " << c.local);
    opt::DriverSettings s;
    s.algorithm = c.global;
    s.local_algorithm = c.local;
    s.maxeval = std::string(c.local).empty() ? 20000 : 1500;
    s.local_maxeval = 3000;
    s.xtol_abs = 1e-10;
    s.local_step = 0.1;
    s.starts = 2;
    const opt::DriverResult r = opt::minimize(rosenbrock, {-2.0, -2.0}, {2.0, 2.0}, s);
    CHECK(r.error.empty());
    CHECK_FALSE(r.interrupted);
    CHECK(r.x[0] == Approx(1.0).margin(2e-3));
    CHECK(r.x[1] == Approx(1.0).margin(4e-3));
    CHECK(r.f < 1e-5);
    CHECK(r.f == rosenbrock(r.x));
    CHECK(r.evaluations > 0);
    CHECK(static_cast<int>(r.history.size()) == r.evaluations);
    CHECK_FALSE(r.result.empty());
    CHECK(r.result != "FORCED_STOP");
    for (size_t i = 1; i < r.starts[0].history.size(); ++i) REQUIRE(r.starts[0].history[i] <= r.starts[0].history[i - 1]);
  }
}

TEST_CASE("every algorithm the driver accepts runs a few evaluations without failing", "[optimizer][driver]") {
  for (const bool local : {false, true}) {
    for (const std::string& alg : opt::usable_algorithms(local)) {
      INFO((local ? "local " : "global ") << alg);
      REQUIRE(opt::algorithm_unusable(alg, local).empty());
      opt::DriverSettings s;
      s.algorithm = local ? "" : alg;
      s.local_algorithm = local ? alg : "";
      s.maxeval = 60;
      s.local_maxeval = 60;
      s.starts = 1;
      const opt::DriverResult r = opt::minimize(rosenbrock, {-2.0, -2.0}, {2.0, 2.0}, s);
      CHECK(r.error.empty());
      CHECK(r.evaluations > 0);
      CHECK(std::isfinite(r.f));
    }
  }
}

TEST_CASE("a throwing objective stops every start cleanly with the best point so far",
          "[optimizer][driver]") {
  std::atomic<int> calls{0};
  const auto f = [&](const std::vector<double>& x) {
    if (++calls > 60) throw std::runtime_error("simulated failure");
    return rosenbrock(x);
  };
  opt::DriverSettings s;
  s.starts = 3;
  s.maxeval = 1000;
  s.local_maxeval = 1000;
  const opt::DriverResult r = opt::minimize(f, {-2.0, -2.0}, {2.0, 2.0}, s);
  CHECK(r.error == "simulated failure");
  CHECK(r.result == "FORCED_STOP");
  CHECK(r.evaluations == 60);  // exactly the calls that returned
  REQUIRE(r.best_start >= 0);
  CHECK(std::isfinite(r.f));
  CHECK(r.f == rosenbrock(r.x));  // the best point is one that was evaluated, with its value
  double seen = HUGE_VAL;
  for (const auto& st : r.starts)
    for (double v : st.history) seen = std::min(seen, v);
  CHECK(r.f == seen);
}

TEST_CASE("non-finite values count as bad, and an interrupt ends the search with the best so far",
          "[optimizer][driver]") {
  opt::DriverSettings s;
  s.starts = 2;
  s.maxeval = 400;
  s.local_maxeval = 200;
  s.bad_value = 1e6;
  // NaN left of 0.5, inf right of 1.5: the search stays in between
  const auto f = [](const std::vector<double>& x) {
    if (x[0] < 0.5) return std::nan("");
    if (x[0] > 1.5) return HUGE_VAL;
    return rosenbrock(x);
  };
  const opt::DriverResult r = opt::minimize(f, {-2.0, -2.0}, {2.0, 2.0}, s);
  CHECK(r.error.empty());
  CHECK(r.x[0] >= 0.5);
  CHECK(r.x[0] <= 1.5);
  CHECK(r.f < 1e-3);
  for (double v : r.history) REQUIRE(std::isfinite(v));

  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  s.interrupt = &stop;
  const auto g = [&](const std::vector<double>& x) {
    if (++calls == 25) stop = true;  // as SIGINT would
    return rosenbrock(x);
  };
  const opt::DriverResult q = opt::minimize(g, {-2.0, -2.0}, {2.0, 2.0}, s);
  CHECK(q.interrupted);
  CHECK(q.result == "FORCED_STOP");
  CHECK(q.evaluations >= 25);
  CHECK(q.evaluations <= 26);  // the other start may finish the call it is in
  REQUIRE(q.best_start >= 0);
  CHECK(q.f == rosenbrock(q.x));
}

TEST_CASE("the driver gives the same result with 1 and 2 threads", "[optimizer][driver][determinism]") {
  // Rastrigin: many local minima, so the random global stage (CRS2) matters
  const auto f = [](const std::vector<double>& x) {
    double v = 20;
    for (double xi : x) v += xi * xi - 10 * std::cos(2 * kPi * xi);
    return v;
  };
  opt::DriverSettings s;
  s.starts = 4;
  s.maxeval = 300;
  s.local_maxeval = 100;
  s.seed = 11;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const opt::DriverResult a = opt::minimize(f, {-5.0, -5.0}, {5.0, 5.0}, s);
  omp_set_num_threads(2);
  const opt::DriverResult b = opt::minimize(f, {-5.0, -5.0}, {5.0, 5.0}, s);
  omp_set_num_threads(saved);
  CHECK(a.x == b.x);
  CHECK(a.f == b.f);
  CHECK(a.history == b.history);
  CHECK(a.best_start == b.best_start);
  // and the seed matters: another seed gives other start points
  s.seed = 12;
  const opt::DriverResult c = opt::minimize(f, {-5.0, -5.0}, {5.0, 5.0}, s);
  CHECK(c.starts[1].x0 != a.starts[1].x0);
}

TEST_CASE("the walker objective ranks recovered above walking above a late fall above an early one",
          "[optimizer][objective]") {
  OptimizeConfig c = optimize_config_from_json(Json::parse(kShortConfig));
  const WalkerObjective obj(c);
  RunResult walk;  // walking at the end, not back at the steady gait
  walk.outcome = Outcome::walking;
  walk.min_hip_height = 0.51;  // barely above the fall height
  walk.last_section_distance = 5.0;
  RunResult rec = walk;  // back at the gait, but with the worst margin
  rec.steps_to_recover = 6;
  RunResult early, late;
  early.outcome = late.outcome = Outcome::fell_backward;
  early.fall_time = 3.0;
  late.fall_time = 9.9;
  RunResult div;
  div.outcome = Outcome::diverged;
  CHECK(obj.score(rec) <= 1.0);
  CHECK(obj.score(walk) > obj.score(rec));
  CHECK(obj.score(walk) <= 2.0);
  CHECK(obj.score(late) > obj.score(walk));
  CHECK(obj.score(early) > obj.score(late));
  CHECK(obj.score(early) < 3.0);
  CHECK(obj.score(div) == 4.0);
  RunResult good = rec;
  good.min_hip_height = obj.hip_reference();
  good.last_section_distance = 0.02;
  CHECK(obj.score(good) < obj.score(rec));
  CHECK(obj.score(good) == Approx(0.5 * 0.02));
  RunResult nan = good;
  nan.last_section_distance = NAN;  // no section seen: the worst section term
  CHECK(obj.score(nan) == Approx(0.5));
  // phi_c_normal falls in this scenario: the case the search must improve on
  const Evaluation base = obj.evaluate_schedule({});
  CHECK_FALSE(base.survives);
  CHECK(base.objective > 2.0);
  // the window maps to the schedule; constant mode repeats one value
  CHECK(obj.schedule({-0.2, -0.15}) == std::vector<double>{-0.2, -0.15});
  c.optimize.window = {1, 3};
  c.optimize.mode = OptMode::constant;
  const WalkerObjective cst(c);
  CHECK(cst.dimension() == 1);
  CHECK(cst.schedule({-0.05}) == std::vector<double>{-0.1, -0.05, -0.05, -0.05});
}

TEST_CASE("on a short scenario the found schedule re-simulates to the reported outcome",
          "[optimizer][walker]") {
  const OptimizeConfig c = optimize_config_from_json(Json::parse(kShortConfig));
  const OptimizeOutput o = run_optimize(c);
  const Json& j = o.json;
  CHECK(o.error.empty());
  CHECK_FALSE(o.interrupted);
  REQUIRE(j["schedule"].size() == 2);
  CHECK(j["verified"]["matches_search"] == true);
  CHECK(j["evaluations"].get<int>() == static_cast<int>(j["history"].size()));
  CHECK(j["evaluations"].get<int>() > 2 * 12);
  CHECK(j["result"].is_string());
  CHECK(j["baseline"]["survives"] == false);
  // an independent plain simulate() of the scenario with the reported schedule
  Scenario sc = c.scenario;
  sc.phi_c_schedule.values = j["schedule"].get<std::vector<double>>();
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  const RunResult r = simulate(m, sc, &snap);
  CHECK(outcome_name(r.outcome) == j["verified"]["outcome"].get<std::string>());
  CHECK(r.t_end == j["verified"]["result"]["t_end"].get<double>());
  CHECK(r.n_bsps == j["verified"]["result"]["steps"].get<int>());
  CHECK((r.outcome == Outcome::walking) == j["survives"].get<bool>());
  CHECK((r.outcome == Outcome::walking && r.steps_to_recover >= 0) == j["recovered"].get<bool>());
  const WalkerObjective fresh(c);
  CHECK(fresh.score(r) == j["objective"].get<double>());
  // the search improved on phi_c_normal
  CHECK(j["objective"].get<double>() < j["baseline"]["objective"].get<double>());
  WARN("short search: " << j["schedule"].dump() << " -> " << j["verified"]["outcome"].get<std::string>()
                        << ", objective " << j["objective"].get<double>() << " after "
                        << j["evaluations"].get<int>() << " evaluations");
}

TEST_CASE("reinit optimize writes the result, the same with 1 and 2 threads, and constant mode "
          "reports its range", "[optimizer][cli]") {
  const std::string cfg = opt_write_temp("short.json", kShortConfig);
  const std::string o1 = opt_temp_dir() + "/o1.json", o2 = opt_temp_dir() + "/o2.json";
  REQUIRE(run_reinit("optimize -q " + cfg + " -o " + o1, "OMP_NUM_THREADS=1").code == 0);
  REQUIRE(run_reinit("optimize -q " + cfg + " -o " + o2, "OMP_NUM_THREADS=2").code == 0);
  const Json a = read_json_file(o1), b = read_json_file(o2);
  for (const char* k : {"schedule", "objective", "survives", "verified", "result", "evaluations",
                        "wall_time_s", "history", "config", "git_commit"})
    CHECK(a.contains(k));
  CHECK(a["schedule"] == b["schedule"]);
  CHECK(a["history"] == b["history"]);
  CHECK(a["verified"]["result"] == b["verified"]["result"]);
  // the written config reloads to the same search
  CHECK(to_json(optimize_config_from_json(a["config"])) == a["config"]);

  Json cj = Json::parse(kShortConfig);
  cj["optimize"]["mode"] = "constant";
  cj["optimize"]["upper"] = 0.1;
  cj["optimize"]["scan_points"] = 12;
  cj["optimize"]["scan_tolerance"] = 0.01;
  cj["optimize"]["maxeval"] = 10;
  cj["optimize"]["local_maxeval"] = 5;
  cj["optimize"]["starts"] = 1;
  cj["verify"]["pushes_stop"] = false;
  const std::string oc = opt_temp_dir() + "/oc.json";
  REQUIRE(run_reinit("optimize -q " + opt_write_temp("const.json", cj.dump()) + " -o " + oc).code == 0);
  const Json c = read_json_file(oc);
  REQUIRE(c.contains("constant_scan"));
  const Json& scan = c["constant_scan"];
  REQUIRE(scan["points"].size() == 12);
  const auto& s = c["schedule"];
  CHECK(s[0] == s[1]);
  // every grid point inside a reported range survives; every point outside falls
  for (const Json& p : scan["points"]) {
    const double v = p["phi_c"].get<double>();
    bool inside = false;
    for (const Json& r : scan["surviving_ranges"])
      inside = inside || (v >= r["lower"].get<double>() - 1e-12 && v <= r["upper"].get<double>() + 1e-12);
    INFO("phi_c " << v);
    CHECK(p["survives"].get<bool>() == inside);
  }
}

TEST_CASE("bad optimize configs exit 2 naming the field", "[optimizer][cli][config]") {
  using Catch::Matchers::Contains;
  struct Case {
    const char* name;
    const char* key;
    const char* value;
    const char* expect;
  };
  const Case cases[] = {
      {"unknown_algorithm", "algorithm", R"("GN_FOO")", "optimize.algorithm: unknown NLopt algorithm 'GN_FOO'"},
      {"gradient_algorithm", "algorithm", R"("LD_LBFGS")", "optimize.algorithm"},
      {"global_as_local", "local_algorithm", R"("GN_DIRECT_L")", "optimize.local_algorithm"},
      {"empty_window", "window", R"({"length": 0})", "optimize.window.length"},
      {"inverted_bounds", "upper", "-0.4", "optimize.upper"},
      {"unknown_key", "maxevals", "10", "optimize.maxevals"},
      {"bad_mode", "mode", R"("random")", "optimize.mode"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    Json j = Json::parse(kShortConfig);
    j["optimize"][c.key] = Json::parse(c.value);
    const OptRan r = run_reinit("optimize " + opt_write_temp(std::string(c.name) + ".json", j.dump()));
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(c.expect));
  }
  Json j = Json::parse(kShortConfig);
  j["scenario"]["pushes"] = Json::array();
  OptRan r = run_reinit("optimize " + opt_write_temp("no_push.json", j.dump()));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("scenario.pushes"));
  j = Json::parse(kShortConfig);
  j["scenario"]["phi_c_schedule"] = {{"values", {-0.1}}};
  r = run_reinit("optimize " + opt_write_temp("sched.json", j.dump()));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("scenario.phi_c_schedule.values"));
  j = Json::parse(kShortConfig);
  j["scenario"]["model"] = {{"joints", {{"k_r", "stiff"}}}};
  r = run_reinit("optimize " + opt_write_temp("scen.json", j.dump()));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("scenario.model.joints.k_r"));
}

TEST_CASE("the example optimize configs load", "[optimizer][configs]") {
  const std::vector<std::string> configs = test::example_configs("optimize_");
  for (const std::string& path : configs) {
    INFO(path);
    CHECK_NOTHROW(optimize_config_from_json(read_json_file(path)));
  }
  CHECK(configs.size() >= 2);
}

TEST_CASE("Ctrl-C (SIGINT) and SIGTERM end reinit optimize with the best so far written",
          "[optimizer][cli][interrupt]") {
  Json j = Json::parse(kShortConfig);
  j["optimize"]["maxeval"] = 100000;  // far more than 1.5 s of work
  j["optimize"]["maxtime"] = 60.0;
  j["verify"]["pushes_stop"] = false;
  const std::string cfg = opt_write_temp("long.json", j.dump());
  // SIGTERM is what scancel and Slurm preemption send
  const int sig = GENERATE(SIGINT, SIGTERM);
  INFO("signal " << (sig == SIGINT ? "SIGINT" : "SIGTERM"));
  const std::string out = opt_temp_dir() + "/interrupted-" + std::to_string(sig) + ".json";
  const std::string err = out + ".stderr";
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::freopen(err.c_str(), "w", stderr);
    execl(REINIT_BINARY, REINIT_BINARY, "optimize", cfg.c_str(), "-o", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // the signal once the search has evaluated a point (its first progress line, "optimize: 1/..."),
  // however slow the machine (a sanitizer build under load needs seconds for the snapshot)
  for (int k = 0; k < 1200 && test::read_text(err).find("optimize: ") == std::string::npos; ++k) usleep(50 * 1000);
  usleep(300 * 1000);
  kill(pid, sig);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 130);
  const Json o = read_json_file(out);
  CHECK(o["interrupted"] == true);
  CHECK(o["result"] == "FORCED_STOP");
  CHECK(o["evaluations"].get<int>() > 0);
  CHECK(o["evaluations"].get<int>() == static_cast<int>(o["history"].size()));
  CHECK(o["schedule"].size() == 2);
  CHECK(o["verified"]["matches_search"] == true);
}
