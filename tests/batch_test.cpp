// The batch engine (core/engine/batch.h) against the scalar engine: every cell of a sweep equal bit
// for bit (all result columns and the work), at every width, on 1 and 2 threads, on the demo's
// grid thinned out and on a grid whose cells change the model (lanes wait for their model);
// run_jobs returns each run's result in order, equal to simulate(). critical, mfpt and the
// optimiser's lists of runs: the batch engine's results equal the scalar engine's, on 1 and 2
// threads.
#include <catch2/catch.hpp>

#include <cstring>

#include "core/engine/batch.h"
#include "core/engine/report.h"
#include "optimizer/optimize.h"
#include "sweep/boundary/critical_curve.h"
#include "sweep/boundary/critical_run.h"
#include "sweep/random/mfpt.h"
#include "sweep/run/batch.h"
#include "sweep/run/runner.h"
#include "tests/batch_jobs.h"
#include "tests/sweep_util.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// the demo sweep on a coarser grid: forces 0..160 N in 9 values, phi_c in 6
SweepConfig thin_demo() {
  Json j = read_json_file(test::source_path("configs/sweep_demo.json"));
  j["axes"][0]["linspace"]["count"] = 9;
  j["axes"][1]["linspace"]["count"] = 6;
  return sweep_from_json(j);
}

// the options of a run on engine e with this many threads and lanes (0: the instruction set's)
SweepOptions engine_options(Engine e, int threads, int width = 0) {
  SweepOptions opt;
  opt.engine = e;
  opt.width = width;
  opt.threads = threads;
  return opt;
}

SweepOutcome sweep_with(const SweepConfig& cfg, Engine e, int width, int threads) {
  return run_sweep(cfg, engine_options(e, threads, width));
}

}  // namespace

TEST_CASE("the batch engine gives the scalar engine's map bit for bit at every width and thread count",
          "[batch]") {
  const SweepConfig cfg = thin_demo();
  const SweepOutcome ref = sweep_with(cfg, Engine::scalar, 0, 1);
  REQUIRE(ref.map.cells.size() == 54);
  for (int width : {1, 2, 4, 8}) {
    for (int threads : {1, 2}) {
      INFO("width " << width << ", " << threads << " thread(s)");
      const SweepOutcome b = sweep_with(cfg, Engine::batch, width, threads);
      CHECK(test::differing_cells(ref.map, b.map) == 0);
      CHECK(b.map.run.rk4_steps == ref.map.run.rk4_steps);
      CHECK(b.map.run.engine == "batch");
    }
  }
  CHECK(ref.map.run.engine == "scalar");
}

TEST_CASE("lanes of the batch engine wait for their model: a grid over a model parameter", "[batch]") {
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({
    "base": {"start": "snapshot", "pushes": [{"force": 40, "onset": {"after": "left_bsp", "index": 0, "delay": 0.2}}],
             "stop": {"duration": 6}},
    "axes": [{"path": "model.joints.k_r", "values": [500, 1000, 2000]},
             {"path": "pushes[0].force", "values": [0, 30, 60, 90, 120]}],
    "horizon": 6})"));
  const SweepOutcome ref = sweep_with(cfg, Engine::scalar, 0, 1);
  for (int width : {2, 8}) {
    INFO("width " << width);
    const SweepOutcome b = sweep_with(cfg, Engine::batch, width, 2);
    CHECK(test::differing_cells(ref.map, b.map) == 0);
  }
}

TEST_CASE("run_jobs returns every run's result in the jobs' order, equal to simulate()", "[batch]") {
  Scenario base;
  base.start = StartKind::snapshot;
  base.stop.duration = 3.0;
  const Model m = make_model(base.model);
  const Snapshot snap = make_snapshot(m, base);
  const std::vector<BatchJob> jobs = test::timed_push_jobs(m, base, snap, 11, 15.0, 0.3);
  const std::vector<RunResult> got = run_jobs(jobs, Engine::batch, 4);
  REQUIRE(got.size() == jobs.size());
  for (size_t k = 0; k < jobs.size(); ++k) {
    INFO("job " << k);
    const RunResult want = simulate(m, jobs[k].sc, &snap);
    CHECK(got[k].outcome == want.outcome);
    CHECK(got[k].rk4_steps == want.rk4_steps);
    CHECK(got[k].n_bsps == want.n_bsps);
    CHECK(std::memcmp(&got[k].distance, &want.distance, sizeof(double)) == 0);
    CHECK(std::memcmp(&got[k].peak_torque, &want.peak_torque, sizeof(Peaks)) == 0);
  }
}

namespace {

// a run's result as JSON (every number, as the reports write it), for whole-result comparisons
Json result_json(const RunResult& r) { return result_to_json(r, true); }

CriticalRun critical_with(const CriticalConfig& cfg, Engine e, int threads) {
  return run_critical(cfg, engine_options(e, threads));
}

}  // namespace

TEST_CASE("critical: the batch engine gives the scalar engine's points and work, on 1 and 2 threads",
          "[batch][critical]") {
  // 6 points of push delay, force searched on 20..180 N to 5 N: 6 rounds of lanes across points
  const CriticalConfig cfg = critical_from_json(Json::parse(R"({
    "base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
             "stop": {"duration": 8}},
    "axes": [{"path": "pushes[0].onset.delay", "values": [0.05, 0.1, 0.15, 0.2, 0.25, 0.3]},
             {"path": "pushes[0].force", "critical": true, "linspace": {"start": 20, "stop": 180},
              "tolerance": 5, "probes": 3}],
    "horizon": 4})"));
  const CriticalRun ref = critical_with(cfg, Engine::scalar, 1);
  const Json want = curve_to_json(cfg, ref)["results"];
  REQUIRE(want.size() == 6);
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    const CriticalRun b = critical_with(cfg, Engine::batch, threads);
    CHECK(curve_to_json(cfg, b)["results"] == want);
    CHECK(b.run.rk4_steps == ref.run.rk4_steps);
    CHECK(b.run.cells_run == ref.run.cells_run);
    CHECK(b.run.engine == "batch");
  }
  const CriticalRun s2 = critical_with(cfg, Engine::scalar, 2);
  CHECK(curve_to_json(cfg, s2)["results"] == want);
  CHECK(ref.run.engine == "scalar");
}

TEST_CASE("mfpt: the batch engine gives the scalar engine's realisations bit for bit, on 1 and 2 threads",
          "[batch][mfpt]") {
  const MfptConfig cfg = mfpt_from_json(Json::parse(R"({
    "push_process": {"probability": 0.7, "force": {"uniform": [40, 140]}, "delay": {"uniform": [0.05, 0.25]},
                     "duration": 0.1, "max_steps": 6},
    "stop": {"duration": 10}, "realisations": 12, "seed": 7})"));
  const auto run = [&](Engine e, int threads) {
    const MfptRun r = run_mfpt(cfg, engine_options(e, threads));
    Json doc = mfpt_to_json(cfg, r);
    CHECK(doc["run"]["engine"] == engine_name(e));
    CHECK(doc["run"]["rk4_steps"] == r.rk4_steps);
    for (const char* k : {"run", "reinit_version", "git_commit"}) doc.erase(k);
    return std::make_pair(doc, r.rk4_steps);
  };
  const auto ref = run(Engine::scalar, 1);
  REQUIRE(ref.first["records"].size() == 12);
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    const auto b = run(Engine::batch, threads);
    CHECK(b.first == ref.first);
    CHECK(b.second == ref.second);
  }
  CHECK(run(Engine::scalar, 2).first == ref.first);
}

TEST_CASE("run_scenarios and the optimiser's lists: batch equals scalar, whatever the threads", "[batch][optimizer]") {
  OptimizeConfig c = optimize_config_from_json(Json::parse(R"({
    "scenario": {"pushes": [{"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 4, "delay": 0.15}},
                            {"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 5, "delay": 0.15}}],
                 "stop": {"duration": 6.0, "horizon": 5}},
    "optimize": {"mode": "constant", "lower": -0.3, "upper": 0.1, "scan_points": 9, "scan_tolerance": 0.02,
                 "maxeval": 6, "local_maxeval": 4, "starts": 1},
    "verify": {"duration": 6.0}})"));
  const WalkerObjective obj(c);
  std::vector<Scenario> list;
  for (int i = 0; i < 11; ++i) list.push_back(obj.scheduled(obj.schedule({-0.3 + 0.04 * i}), obj.scenario()));
  const std::vector<Evaluation> one = obj.evaluate_all(list, RunEngine{Engine::scalar, 0});
  for (size_t k = 0; k < list.size(); ++k) {
    INFO("run " << k);
    CHECK(result_json(one[k].run) == result_json(obj.evaluate_schedule(list[k].phi_c_schedule.values).run));
  }
  const Model m = make_model(obj.scenario().model);
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    const std::vector<RunResult> b = run_scenarios(m, list, obj.snapshot(), threads, RunEngine{Engine::batch, 0});
    for (size_t k = 0; k < list.size(); ++k) CHECK(result_json(b[k]) == result_json(one[k].run));
  }
  // the whole output but its timings, with each engine
  const auto out = [&](Engine e) {
    Json j = run_optimize(c, nullptr, false, {}, RunEngine{e, 0}).json;
    for (const char* k : {"wall_time_s", "search_wall_time_s", "starts", "engine"}) j.erase(k);
    return j;
  };
  const Json s = out(Engine::scalar), b = out(Engine::batch);
  REQUIRE(s.contains("constant_scan"));
  REQUIRE(s.contains("pushes_stop"));
  CHECK(s == b);
}
