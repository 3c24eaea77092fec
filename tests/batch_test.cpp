// The batch engine (core/batch.h) against the scalar engine: every cell of a sweep equal bit
// for bit (all result columns and the work), at every width, on 1 and 2 threads, on the demo's
// grid thinned out and on a grid whose cells change the model (lanes wait for their model);
// run_jobs returns each run's result in order, equal to simulate().
#include <catch2/catch.hpp>

#include <cstring>

#include "core/batch.h"
#include "sweep/runner.h"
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

SweepOutcome sweep_with(const SweepConfig& cfg, Engine e, int width, int threads) {
  SweepOptions opt;
  opt.engine = e;
  opt.width = width;
  opt.threads = threads;
  return run_sweep(cfg, opt);
}

int differing_cells(const SurvivalMap& a, const SurvivalMap& b) {
  int n = 0;
  for (size_t i = 0; i < a.cells.size(); ++i) n += !same_bits(a.cells[i], b.cells[i]);
  return n;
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
      CHECK(differing_cells(ref.map, b.map) == 0);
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
    CHECK(differing_cells(ref.map, b.map) == 0);
  }
}

TEST_CASE("run_jobs returns every run's result in the jobs' order, equal to simulate()", "[batch]") {
  Scenario base;
  base.start = StartKind::snapshot;
  base.stop.duration = 3.0;
  const Model m = make_model(base.model);
  const Snapshot snap = make_snapshot(m, base);
  std::vector<BatchJob> jobs;
  for (int k = 0; k < 11; ++k) {
    BatchJob j;
    j.sc = base;
    Push p;
    p.force = 15.0 * k;
    p.onset.after = OnsetRef::time;
    p.onset.time = 0.3;
    j.sc.pushes.push_back(p);
    j.m = m;
    j.start = &snap;
    jobs.push_back(j);
  }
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
