// --dry-run's estimate: cells counted from the axes' sizes (a 10^7-value axis is never made),
// calibration runs cut at a wall-time cap (a cell with stop.duration 1e6 does not run for
// hours), and the warnings a dry run gives before a sweep is wasted.
#include <catch2/catch.hpp>

#include <string>

#include "core/model/model.h"
#include "sweep/boundary/critical.h"
#include "sweep/config/axis_values.h"
#include "sweep/run/estimate.h"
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

// a critical search over pushes[0].force (10 lattice values) at each of 10^6 durations: a
// lattice of 10^7 cells, the most a search takes
Json huge_critical() {
  return Json::parse(R"({"base": {"pushes": [{"force": 10, "duration": 0.1}], "stop": {"duration": 2}}, "horizon": -1,
    "axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 9}, "tolerance": 1},
             {"path": "pushes[0].duration", "linspace": {"start": 0.05, "stop": 0.2, "count": 1000000}}]})");
}

// an adaptive map of 10^7 forces (initial 4: 10^7 - 1 is a multiple of 3) at 3 durations
Json huge_adaptive() {
  Json j = huge_sweep(2);
  j["adaptive"] = {{"initial", {4, 2}}};
  return j;
}

}  // namespace

TEST_CASE("critical and adaptive dry runs make only the calibration cells' values", "[estimate]") {
  CriticalSpec s;
  const SweepProbe c = sweep_probe(critical_lattice_doc(huge_critical(), s));
  CHECK(c.cells == 10000000);
  CHECK(c.shape == std::vector<size_t>{10, 1000000});
  CHECK(c.probe.axes[1].values.size() <= 8);  // not 10^6
  CHECK(c.probe.cells() <= 64);
  CHECK_NOTHROW(check_lattice(c.probe, s, c.cells));
  CHECK_THROWS_AS(check_lattice(c.probe, s, c.cells + 1), ConfigError);  // counted, not the probe's
  Json plain = huge_adaptive();
  plain.erase("adaptive");
  const SweepProbe a = sweep_probe(plain);
  CHECK(a.cells == 30000000);
  CHECK(a.probe.axes[0].values.size() <= 8);  // not 10^7
}

TEST_CASE("reinit critical and adaptive --dry-run of a 10^7-value lattice count it", "[estimate][cli]") {
  const std::string crit = test::write_temp("dry_huge_critical.json", huge_critical().dump());
  const test::Ran c = test::run_reinit("critical " + crit + " --dry-run -j 1 --shard 2/4");
  REQUIRE(c.code == 0);
  CHECK_THAT(c.out, Contains("points: 1000000 (this shard: 250000)"));
  const std::string ad = test::write_temp("dry_huge_adaptive.json", huge_adaptive().dump());
  const test::Ran a = test::run_reinit("sweep " + ad + " --dry-run -j 1");
  REQUIRE(a.code == 0);
  CHECK_THAT(a.out, Contains("cells: 30000000 in the full grid (this shard covers 30000000)"));
  CHECK_THAT(a.out, Contains("level 0 runs 8 cells"));
  // shard 2 of 4 owns box 2 of the 3 x 1 boxes: forces [2r, 3r], r = (10^7 - 1) / 3, at all 3
  // durations; its level 0 is 2 forces x 2 durations
  const test::Ran s = test::run_reinit("sweep " + ad + " --dry-run -j 1 --shard 2/4");
  REQUIRE(s.code == 0);
  CHECK_THAT(s.out, Contains("cells: 30000000 in the full grid (this shard covers 10000002)"));
  CHECK_THAT(s.out, Contains("level 0 runs 4 cells"));
}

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

// the dry run of `command CONFIG` warns of the short stop.duration and its run says so at the end
static void check_short_duration(const std::string& command, const std::string& cfg, const std::string& out) {
  const test::Ran d = test::run_reinit(command + " " + cfg + " --dry-run -j 1");
  REQUIRE(d.code == 0);
  CHECK_THAT(d.out, Contains("warning: stop.duration 3 s cannot reach the horizon"));
  const test::Ran r = test::run_reinit(command + " " + cfg + " -j 1 -o " + test::temp_dir() + "/" + out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Contains("ended undecided"));
  CHECK_THAT(r.err, Contains("'reinit " + command + " --dry-run'"));
}

TEST_CASE("critical and adaptive runs warn of a stop.duration short of the horizon as sweeps do", "[estimate][cli]") {
  const Json base = Json::parse(R"({"base": {"start": "snapshot",
    "pushes": [{"force": 10, "duration": 0.1, "onset": {"after": "any_bsp", "index": 2, "delay": 0.1}}],
    "stop": {"duration": 3}}, "horizon": 20, "early_exit": false})");
  Json crit = base;
  crit["axes"] = Json::parse(R"([{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10},
    "tolerance": 5, "probes": 1}])");
  check_short_duration("critical", test::write_temp("dry_short_critical.json", crit.dump()), "dry_short_curve.json");
  crit["axes"][0]["bands"] = true;  // bands mode: no band, every walking run undecided
  check_short_duration("critical", test::write_temp("dry_short_bands.json", crit.dump()), "dry_short_bands_curve.json");
  Json ad = base;
  ad["axes"] = Json::parse(R"([{"path": "pushes[0].force", "linspace": {"start": 0, "stop": 10, "count": 3}}])");
  ad["adaptive"] = {{"initial", {2}}};
  check_short_duration("sweep", test::write_temp("dry_short_adaptive.json", ad.dump()), "dry_short_adaptive_map.json");
}

TEST_CASE("the probe's sub-grid spreads over every axis, its ends included, within its target", "[estimate]") {
  const std::vector<std::vector<size_t>> k = spread_subgrid({41, 26}, 64);
  REQUIRE(k.size() == 2);
  CHECK(k[0].size() * k[1].size() <= 64);
  CHECK(k[0].size() * k[1].size() >= 48);  // not far below the target
  for (size_t a = 0; a < 2; ++a) {
    INFO(a);
    CHECK(k[a].front() == 0);
    CHECK(k[a].back() == (a == 0 ? 40u : 25u));
    for (size_t i = 1; i < k[a].size(); ++i) CHECK(k[a][i] > k[a][i - 1]);
  }
  // an axis of one value keeps it; a 10^7-value axis is sampled, not made
  const std::vector<std::vector<size_t>> h = spread_subgrid({1, 10000000, 3}, 60);
  CHECK(h[0] == std::vector<size_t>{0});
  CHECK(h[1].size() * h[2].size() <= 60);
  CHECK(h[2].size() == 3);
  CHECK(h[1].back() == 9999999u);
  CHECK(spread_subgrid({5, 5}, 1000) == std::vector<std::vector<size_t>>{{0, 1, 2, 3, 4}, {0, 1, 2, 3, 4}});
}

TEST_CASE("a prefix shared by a group is priced once, the cells' own steps each time", "[estimate]") {
  ProductionProbe p;
  p.cells = 10, p.mean_steps = 1000, p.step_s = 1e-6;
  CHECK(production_cells_s(p, 100, 1, 400, false) == Approx(100 * 1000 * 1e-6));
  CHECK(production_cells_s(p, 100, 1, 400, true) == Approx((100 * 600 + 400) * 1e-6));
  CHECK(production_cells_s(p, 100, 100, 400, true) == Approx(100 * 1000 * 1e-6));  // groups of one share nothing
}

TEST_CASE("an adaptive dry run on a grid its probe covers counts the cells the run runs", "[estimate][cli]") {
  // 9 x 7 = 63 cells, fewer than the probe's target: the probe is the whole grid, so the dry
  // run's map is the run's own and its count of cells per level must be the run's exactly
  const std::string dir = test::temp_dir();
  const std::string cfg = test::write_temp("adaptive_small.json", R"({
    "base": {"pushes": [{"force": 80, "duration": 0.1, "onset": {"after": "left_bsp", "index": 0, "delay": 0.25}}],
             "phi_c_schedule": {"values": [-0.1]}, "stop": {"duration": 30}},
    "axes": [{"name": "force", "path": "pushes[0].force", "linspace": {"start": 0, "stop": 160, "count": 9}},
             {"name": "phi", "path": "phi_c_schedule.values[0]", "linspace": {"start": -0.4, "stop": 0.1, "count": 7}}],
    "horizon": 20, "adaptive": {"initial": [3, 4]}})");
  // --probe-cells 63: the whole grid however slow the build (the default sizes the probe to
  // about 2 s of this machine, fewer cells under the sanitizers)
  const test::Ran dry = test::run_reinit("sweep " + cfg + " --dry-run --probe-cells 63 -j 1");
  REQUIRE(dry.code == 0);
  const std::string out = dir + "/adaptive_small_map.json";
  const test::Ran run = test::run_reinit("sweep " + cfg + " -o " + out + " -j 1");
  REQUIRE(run.code == 0);
  const Json map = Json::parse(test::read_text(out));
  const long simulated = map["adaptive"]["simulated"].get<long>();
  INFO(dry.out);
  CHECK_THAT(dry.out, Contains("timed on") || Contains("probe cells"));
  CHECK_THAT(dry.out, Contains("about " + std::to_string(simulated) + " cells run over"));
  CHECK(simulated < 63);  // the test means something only if the refinement skipped cells
}
