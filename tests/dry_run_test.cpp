// --dry-run's estimate: cells counted from the axes' sizes (a 10^7-value axis is never made),
// calibration runs cut at a wall-time cap (a cell with stop.duration 1e6 does not run for
// hours), and the warnings a dry run gives before a sweep is wasted.
#include <catch2/catch.hpp>

#include <string>

#include "core/model.h"
#include "sweep/axis_values.h"
#include "sweep/estimate.h"
#include "tests/test_util.h"

using namespace reinit;

using Catch::Matchers::Contains;

namespace {

Json huge_sweep(double duration) {
  return Json::parse(R"({"base": {"pushes": [{"force": 10, "duration": 0.1}], "stop": {"duration": )" +
                     format_number(duration) + R"(}}, "early_exit": false, "horizon": -1,
    "axes": [{"path": "pushes[0].force", "linspace": {"start": 0, "stop": 10, "count": 10000000}},
             {"path": "pushes[0].duration", "values": [0.05, 0.1, 0.2]}]})");
}

}  // namespace

TEST_CASE("the calibration probe makes only the values of the cells it runs", "[estimate]") {
  const std::vector<size_t> shape{10000000, 3};
  const Probe p = calibration_probe(shape, 8);
  REQUIRE(p.cells.size() == 8);
  CHECK(p.keep[0].size() <= 8);
  CHECK(p.keep[1].size() <= 3);
  const SweepConfig probe = sweep_from_json(huge_sweep(5), &p.keep);
  CHECK(probe.axes[0].values.size() == p.keep[0].size());  // not 10^7
  CHECK(probe.cells() <= 24);
  // each probe cell is the full grid's cell it stands for: the same axis values
  const AxisValues force = AxisValues::linspace(0, 10, 10000000);
  const std::vector<double> duration{0.05, 0.1, 0.2};
  const Grid full{shape};
  for (size_t q = 0; q < p.cells.size(); ++q) {
    const std::vector<size_t> at = probe.coords(p.cells[q]);
    const std::vector<size_t> c = full.coords(q * full.cells() / 8);
    CHECK(probe.axes[0].values[at[0]] == force.at(c[0]));
    CHECK(probe.axes[1].values[at[1]] == duration[c[1]]);
  }
}

TEST_CASE("a calibration run longer than its cap is cut and extrapolated", "[estimate]") {
  Scenario sc;
  sc.stop.duration = 1e6;  // walks without end: no early exit, no push
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  REQUIRE(snap.converged);
  const RunCost c = timed_run(m, sc, &snap, 0.05);
  CHECK(c.capped);
  CHECK(c.run.t_end < 1e3);  // what ran: a small part of the 1e6 s
  CHECK(c.wall_s > 0);
  // a run that ends by itself (a fall) is measured whole, not capped
  Scenario fall = sc;
  fall.pushes.push_back(test::push_after(OnsetRef::any_bsp, 1, 0.1, 1500.0));
  const RunCost f = timed_run(m, fall, &snap, 0.05);
  CHECK(!f.capped);
  CHECK(f.run.outcome != Outcome::walking);
}

TEST_CASE("reinit sweep --dry-run of a 10^7-value axis with stop.duration 1e6 counts and caps", "[estimate][cli]") {
  const std::string cfg = test::write_temp("dry_huge.json", huge_sweep(1e6).dump());
  const test::Ran r = test::run_reinit("sweep " + cfg + " --dry-run -j 1");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("cells: 30000000 (this shard: 30000000)"));
  CHECK_THAT(r.out, Contains("over 8 cells (8 cut at the wall-time cap"));
  CHECK_THAT(r.out, Contains("at most"));
  const test::Ran s = test::run_reinit("sweep " + cfg + " --dry-run -j 1 --shard 1/4");
  REQUIRE(s.code == 0);
  CHECK_THAT(s.out, Contains("(this shard: 7500000)"));
}

TEST_CASE("a dry run warns of a stop.duration short of the horizon and of model axes without continuation",
          "[estimate][cli]") {
  const std::string short_cfg = test::write_temp("dry_short.json", R"({"base": {"start": "snapshot",
    "pushes": [{"force": 10, "duration": 0.1, "onset": {"after": "any_bsp", "index": 2, "delay": 0.1}}],
    "stop": {"duration": 3}}, "horizon": 20, "early_exit": false, "axes": [{"path": "pushes[0].force", "values": [0, 10]}]})");
  const test::Ran r = test::run_reinit("sweep " + short_cfg + " --dry-run -j 1");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("warning: stop.duration 3 s cannot reach the horizon"));
  // the sweep itself then says so at the end
  const test::Ran run = test::run_reinit("sweep " + short_cfg + " -j 1 -o " + test::temp_dir() + "/dry_short_map.json");
  REQUIRE(run.code == 0);
  CHECK_THAT(run.err, Contains("ended undecided"));
  const std::string model_cfg = test::write_temp("dry_model.json", R"({"base": {"pushes": [{"force": 0, "duration": 0.1}],
    "stop": {"duration": 1}}, "horizon": 1, "axes": [{"path": "model.joints.k_r", "values": [1900, 2100]}]})");
  const test::Ran m = test::run_reinit("sweep " + model_cfg + " --dry-run -j 1");
  REQUIRE(m.code == 0);
  CHECK_THAT(m.out, Contains("warning: axis model.joints.k_r changes the model but snapshot.continuation is off"));
  CHECK_THAT(r.out, !Contains("continuation"));
}
