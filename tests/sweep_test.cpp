// The sweep engine: cells agree with single runs, threads and shards do not change a bit,
// a killed run resumes to the same map, and bad sweep configs are refused by name.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include "sweep/config/adaptive.h"
#include "sweep/run/runner.h"
#include "sweep/store/journal.h"
#include "tests/sweep_util.h"
#include "tests/test_util.h"

using namespace reinit;
namespace fs = std::filesystem;

namespace {

// a small push x phi_c grid on short runs
Json small_sweep(int n_force, int n_phi, int horizon = 4) {
  return Json::parse(R"({
    "base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
             "phi_c_schedule": {"values": [-0.1]}, "stop": {"duration": 8}},
    "axes": [{"name": "push force", "path": "pushes[0].force", "linspace": {"start": 20, "stop": 120, "count": )" +
                     std::to_string(n_force) + R"(}},
             {"path": "phi_c_schedule.values[0]", "linspace": {"start": -0.3, "stop": 0.05, "count": )" +
                     std::to_string(n_phi) + R"(}}],
    "horizon": )" + std::to_string(horizon) + "}");
}

const std::string& tmpdir() { return test::temp_dir(); }

std::string put(const std::string& name, const Json& j) { return test::write_temp(name, j.dump(2)); }

int sh(const std::string& args, std::string* err = nullptr) {
  const test::Ran r = test::run_reinit(args);
  if (err) *err = r.err;
  return r.code;
}

}  // namespace

TEST_CASE("1-D and 2-D sweep cells equal single simulations of the same scenario", "[sweep]") {
  const Json one_d = Json::parse(R"({
    "base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
             "stop": {"duration": 8}},
    "axes": [{"name": "push force", "path": "pushes[0].force", "values": [20, 60, 100, 140]}],
    "horizon": 6})");
  for (const Json& j : {one_d, small_sweep(3, 3, 6)}) {
    const SweepConfig cfg = sweep_from_json(j);
    SweepOptions opt;
    opt.threads = 2;
    const SweepOutcome r = run_sweep(cfg, opt);
    REQUIRE(!r.interrupted);
    const Scenario& base = cfg.base;
    const Model m = make_model(base.model);
    const Snapshot snap = make_snapshot(m, base);
    bool saw_walk = false, saw_fall = false;
    for (size_t i = 0; i < cfg.cells(); ++i) {
      const Scenario sc = scenario_from_json(cfg.cell_json(i));
      const CellResult c = cell_result_from(simulate(make_model(sc.model), sc, &snap), cfg.horizon);
      INFO("cell " << i);
      CHECK(same_bits(c, r.map.cells[i]));
      saw_walk |= c.outcome == CellOutcome::walking;
      saw_fall |= c.outcome != CellOutcome::walking;
    }
    CHECK(saw_walk);  // the grids straddle the survival boundary
    CHECK(saw_fall);
  }
}

TEST_CASE("a 1-D force sweep equals scenarios built directly, not through the sweep's JSON",
          "[sweep]") {
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({
    "base": {"pushes": [{"force": 1, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
             "stop": {"duration": 12}},
    "axes": [{"path": "pushes[0].force", "values": [30, 90, 150]}], "horizon": 8})"));
  SweepOptions opt;
  const SweepOutcome r = run_sweep(cfg, opt);
  Scenario sc = test::scenario_until(12, 8);
  Push p = test::push_after(OnsetRef::left_bsp, 1, 0.25);
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  const double forces[] = {30, 90, 150};
  for (int i = 0; i < 3; ++i) {
    p.force = forces[i];
    sc.pushes = {p};
    INFO("force " << forces[i]);
    CHECK(same_bits(cell_result_from(simulate(m, sc, &snap), 8), r.map.cells[static_cast<size_t>(i)]));
  }
  CHECK(r.map.cells[0].outcome == CellOutcome::walking);
  CHECK(r.map.cells[2].outcome == CellOutcome::fell_backward);
}

TEST_CASE("an axis sets its field on the cell's scenario: list entries, integers, the field's unit",
          "[sweep]") {
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({
    "base": {"pushes": [{"force": 30}]},
    "axes": [{"path": "model.neural.weights[3].w", "values": [0.25, 2.5]},
             {"path": "pushes[0].onset.index", "values": [3]},
             {"path": "model.body.m1", "values": [40]}]})"));
  CHECK(cfg.axes[0].unit == "1");
  CHECK(cfg.axes[1].unit == "1");
  CHECK(cfg.axes[2].unit == "kg");
  for (size_t i = 0; i < cfg.cells(); ++i) {
    const Scenario sc = cfg.cell_scenario(i);
    INFO("cell " << i);
    CHECK(sc.model.neural.weights[3].w == (i == 0 ? 0.25 : 2.5));
    CHECK(sc.model.neural.weights[2].w == Scenario{}.model.neural.weights[2].w);
    CHECK(sc.pushes[0].onset.index == 3);
    CHECK(sc.model.body.m1 == 40.0);
    CHECK(sc.stop.horizon == cfg.horizon);  // the sweep's horizon and early exit in every cell
    CHECK(sc.stop.stop_on_recovery == cfg.early_exit);
    // the JSON form replays the same scenario
    CHECK(to_json(scenario_from_json(cfg.cell_json(i))) == to_json(sc));
  }
  const size_t weights = Scenario{}.model.neural.weights.size();
  std::string err;
  CHECK(sh("sweep " + put("weight_oob.json", Json::parse(R"({"axes": [{"path": "model.neural.weights[)" +
                                                          std::to_string(weights) + R"(].w", "values": [1]}]})")) +
               " -o " + tmpdir() + "/weight_oob_map.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("axes[0].path") && Catch::Matchers::Contains("no numeric field"));
}

TEST_CASE("integer fields are axes, schedule entries grow with the cell's phi_c_normal, a short "
          "duration gives undecided cells", "[sweep]") {
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({
    "base": {"pushes": [{"force": 30, "onset": {"after": "left_bsp", "index": 0, "delay": 0.2}}],
             "stop": {"duration": 4}, "snapshot": {"continuation": true}},
    "axes": [{"path": "phi_c_schedule.values[1]", "values": [-0.12]},
             {"path": "model.posture.phi_c_normal", "values": [-0.08]},
             {"path": "pushes[0].onset.index", "values": [0, 1]}],
    "horizon": 20})"));
  const Json c0 = cfg.cell_json(0), c1 = cfg.cell_json(1);
  CHECK(c0["pushes"][0]["onset"]["index"].is_number_integer());
  CHECK(c1["pushes"][0]["onset"]["index"] == 1);
  // values[0] is padded with this cell's phi_c_normal (-0.08), whatever the axis order
  CHECK(c0["phi_c_schedule"]["values"][0].get<double>() == -0.08);
  CHECK(c0["phi_c_schedule"]["values"][1].get<double>() == -0.12);
  SweepOptions opt;
  const SweepOutcome r = run_sweep(cfg, opt);
  // 4 s cannot hold 20 BSPs after the push: walking cells are undecided, not walking
  for (const CellResult& c : r.map.cells) CHECK(c.outcome == CellOutcome::undecided);
  std::string err;
  CHECK(sh("sweep " + put("frac.json", Json::parse(R"({"axes": [{"path": "pushes[0].onset.index", "values": [0.5]}],
      "base": {"pushes": [{"force": 1}]}})")) + " -o " + tmpdir() + "/frac_map.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("axes[0]") && Catch::Matchers::Contains("integer"));
}

TEST_CASE("cross-field errors are found before anything runs, journals have one writer, bad "
          "shard maps are refused", "[sweep][config]") {
  using Catch::Matchers::Contains;
  const std::string d = tmpdir();
  // dt 2e-3 with a 1e-3 push is invalid only in combination
  std::string err;
  CHECK(sh("sweep " + put("combo.json", Json::parse(R"({"base": {"pushes": [{"force": 10, "duration": 0.1}]},
      "axes": [{"path": "dt", "values": [5e-4, 2e-3]}, {"path": "pushes[0].duration", "values": [0.1, 0.001]}]})")) +
           " -o " + d + "/combo_map.json", &err) == 2);
  CHECK_THAT(err, Contains("cell 2") && Contains("dt = 0.002") && Contains("pushes[0].duration = 0.001"));
  CHECK(!fs::exists(d + "/combo_map.json.journal"));
  // a second sweep on the same output while the first holds the journal is refused
  const std::string cfg_path = put("lock.json", small_sweep(2, 2));
  const SweepConfig cfg = sweep_from_json(read_json_file(cfg_path));
  {
    std::vector<CellResult> cells(cfg.cells());
    size_t loaded = 0;
    Journal held(d + "/locked.json.journal", cfg, Shard{}, false, cells, loaded);
    CHECK(sh("sweep " + cfg_path + " -o " + d + "/locked.json", &err) == 2);
    CHECK_THAT(err, Contains("another reinit sweep"));
  }
  // merge: a truncated results array and a map without fields are refused by name
  Json bad = Json::parse(R"({"format": "reinit-survival-map", "config_hash": "x", "cells": 100000,
      "results": {"outcome": ["walking"]}, "run": {"shard": {"index": 0, "count": 1}, "wall_time_s": 1,
      "peak_rss_mb": 1, "cells_run": 1, "cells_resumed": 0}})");
  CHECK(sh("merge -o " + d + "/m.json " + put("bad_shard.json", bad), &err) == 2);
  CHECK_THAT(err, Contains("results.outcome"));
  CHECK(sh("merge -o " + d + "/m.json " + put("bare.json", Json::parse(R"({"format": "reinit-survival-map"})")), &err) == 2);
  CHECK_THAT(err, Contains("config_hash"));
}

TEST_CASE("a cell replayed through 'reinit simulate' gives the map's numbers", "[sweep][cli]") {
  const std::string cfg = put("replay.json", small_sweep(3, 2));
  REQUIRE(sh("sweep " + cfg + " -o " + tmpdir() + "/replay_map.json") == 0);
  const Json map = read_json_file(tmpdir() + "/replay_map.json");
  for (int cell : {0, 3, 5}) {
    const std::string sc = tmpdir() + "/cell.json", out = tmpdir() + "/cell_out.json";
    REQUIRE(std::system((std::string(REINIT_BINARY) + " sweep " + cfg + " --cell " + std::to_string(cell) + " > " + sc).c_str()) == 0);
    REQUIRE(sh("simulate " + sc + " -o " + out) == 0);
    const Json r = read_json_file(out)["result"];
    INFO("cell " << cell);
    CHECK(r["outcome"] == map["results"]["outcome"][cell]);
    CHECK(r["distance"] == map["results"]["distance"][cell]);
    CHECK(r["min_hip_height"] == map["results"]["min_hip_height"][cell]);
  }
}

TEST_CASE("1 thread and 2 threads give the same map, bit for bit", "[sweep][determinism]") {
  const SweepConfig cfg = sweep_from_json(small_sweep(4, 3));
  SweepOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const SweepOutcome a = run_sweep(cfg, one), b = run_sweep(cfg, two);
  CHECK(test::differing_cells(a.map, b.map) == 0);
  CHECK(map_to_json(cfg, a.map)["results"] == map_to_json(cfg, b.map)["results"]);
}

TEST_CASE("the map's rk4_steps is the sweep's work: threads do not change it, shared prefixes cut it",
          "[sweep][work]") {
  const SweepConfig cfg = sweep_from_json(small_sweep(3, 3));
  const auto r = test::run_three_ways(cfg, run_sweep);
  const SweepOutcome &a = r.one, &b = r.two, &c = r.plain;
  CHECK(a.map.run.rk4_steps == b.map.run.rk4_steps);
  CHECK(test::differing_cells(a.map, c.map) == 0);
  // without shared prefixes the work is the snapshot's walk plus each cell's whole run
  const Scenario& base = cfg.base;
  const Model m = make_model(base.model);
  const Snapshot snap = make_snapshot(m, base);
  long sum = std::lround(snap.time / snap.dt);
  for (size_t i = 0; i < cfg.cells(); ++i) {
    const Scenario sc = scenario_from_json(cfg.cell_json(i));
    sum += simulate(make_model(sc.model), sc, &snap).rk4_steps;
  }
  CHECK(c.map.run.rk4_steps == sum);
  // the 3 cells of each force share the walk to the push: 2 of every 3 walks are saved
  CHECK(a.map.run.rk4_steps < c.map.run.rk4_steps);
  CHECK(map_to_json(cfg, a.map)["run"]["rk4_steps"] == a.map.run.rk4_steps);
}

TEST_CASE("which cells share a prefix is planned, not raced: many groups, exact work", "[sweep][work]") {
  // 70 onset delays (70 prefix groups) x 2 forces: each group walks its prefix once
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({
    "base": {"pushes": [{"force": 20, "onset": {"after": "left_bsp", "index": 0, "delay": 0.0}}],
             "stop": {"duration": 2.0}},
    "axes": [{"path": "pushes[0].onset.delay", "linspace": {"start": 0.0, "stop": 0.69, "count": 70}},
             {"path": "pushes[0].force", "values": [20, 40]}],
    "horizon": 4})"));
  const auto r = test::run_three_ways(cfg, run_sweep);
  const SweepOutcome &a = r.one, &b = r.two, &c = r.plain;
  CHECK(test::differing_cells(a.map, b.map) == 0);
  CHECK(test::differing_cells(a.map, c.map) == 0);
  CHECK(a.map.run.rk4_steps == b.map.run.rk4_steps);
  // shared: each group's prefix once instead of once per cell
  const Scenario& base = cfg.base;
  const Model m = make_model(base.model);
  const Snapshot snap = make_snapshot(m, base);
  long saved = 0;
  for (size_t i = 0; i < cfg.cells(); i += 2) {
    const Scenario sc = cfg.cell_scenario(i);
    const auto p = run_prefix(make_model(sc.model), sc, &snap);
    REQUIRE(p);
    saved += prefix_steps(*p);  // the second cell of the group does not walk it again
  }
  CHECK(a.map.run.rk4_steps == c.map.run.rk4_steps - saved);
}

TEST_CASE("shards merged equal the unsplit map, missing and mismatched shards are refused",
          "[sweep][shard]") {
  const std::string cfg = put("shard.json", small_sweep(4, 3));
  const std::string d = tmpdir();
  REQUIRE(sh("sweep " + cfg + " -o " + d + "/full.json") == 0);
  const std::vector<std::string> s = test::run_shards("sweep", cfg, d + "/s", 3);
  REQUIRE(sh("merge -o " + d + "/merged.json " + s[2] + " " + s[0] + " " + s[1] + " --csv " + d + "/merged.csv") == 0);
  const Json full = read_json_file(d + "/full.json"), merged = read_json_file(d + "/merged.json");
  CHECK(full["results"] == merged["results"]);
  CHECK(full["axes"] == merged["axes"]);
  CHECK(full["config_hash"] == merged["config_hash"]);
  long shard_steps = 0;  // the merged map's work is its shards' (each walks its own snapshot)
  for (const std::string& p : s) shard_steps += read_json_file(p)["run"]["rk4_steps"].get<long>();
  CHECK(merged["run"]["rk4_steps"].get<long>() == shard_steps);
  CHECK(shard_steps > full["run"]["rk4_steps"].get<long>());
  std::ifstream csv(d + "/merged.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  CHECK(lines == 1 + 12);

  std::string err;
  CHECK(sh("merge -o " + d + "/m2.json " + d + "/s0.json " + d + "/s1.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("missing shard") && Catch::Matchers::Contains("2/3"));
  CHECK(sh("merge -o " + d + "/m2.json " + d + "/s0.json " + d + "/s0.json " + d + "/s1.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("given twice"));
  const std::string other = put("other.json", small_sweep(4, 2));
  REQUIRE(sh("sweep " + other + " -o " + d + "/o1.json --shard 1/3") == 0);
  CHECK(sh("merge -o " + d + "/m2.json " + d + "/s0.json " + d + "/o1.json " + d + "/s2.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("config hash"));
  // a shard of another build is refused unless asked for; so is an unknown outcome class
  Json s1 = read_json_file(d + "/s1.json");
  s1["git_commit"] = "0123456789ab";
  const std::string b1 = put("s1_other_build.json", s1);
  CHECK(sh("merge -o " + d + "/m2.json " + d + "/s0.json " + b1 + " " + d + "/s2.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("0123456789ab") && Catch::Matchers::Contains("--allow-mixed-builds"));
  CHECK(sh("merge --allow-mixed-builds -o " + d + "/m2.json " + d + "/s0.json " + b1 + " " + d + "/s2.json") == 0);
  CHECK(read_json_file(d + "/m2.json")["results"] == full["results"]);
  s1 = read_json_file(d + "/s1.json");
  s1["results"]["outcome"][1] = 7;
  CHECK(sh("merge -o " + d + "/m3.json " + d + "/s0.json " + put("s1_bad_outcome.json", s1) + " " + d + "/s2.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("results.outcome[1]"));
  s1 = read_json_file(d + "/s1.json");
  s1["run"]["shard"]["count"] = 4294967299LL;  // 2^32 + 3 must not wrap to 3
  CHECK(sh("merge -o " + d + "/m3.json " + d + "/s0.json " + put("s1_bad_count.json", s1) + " " + d + "/s2.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("run.shard.count"));
  CHECK(!fs::exists(d + "/m3.json"));
}

TEST_CASE("a sweep killed with SIGKILL resumes to the uninterrupted map", "[sweep][resume]") {
  const std::string d = tmpdir();
  const std::string cfg = put("kill.json", small_sweep(20, 15, 6));  // 300 cells, ~4 s on 1 thread
  REQUIRE(sh("sweep " + cfg + " -o " + d + "/ref.json -j 2") == 0);
  const std::string out = d + "/killed.json", journal = out + ".journal";
  const pid_t pid = fork();
  if (pid == 0) {
    ::execl(REINIT_BINARY, REINIT_BINARY, "sweep", cfg.c_str(), "-o", out.c_str(), "-j", "1",
            static_cast<char*>(nullptr));
    _exit(127);
  }
  // wait until some cells are journalled, then kill -9
  size_t lines = 0;
  for (int k = 0; k < 400 && lines < 20; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream in(journal);
    lines = 0;
    for (std::string l; std::getline(in, l);) ++lines;
  }
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  REQUIRE(WIFSIGNALED(st));
  REQUIRE(fs::exists(journal));
  REQUIRE(!fs::exists(out));  // no partial map
  // tear the last line as a kill during a write would
  { std::ofstream(journal, std::ios::app) << "{\"i\": 7, \"o\""; }
  REQUIRE(sh("sweep " + cfg + " -o " + out + " -j 2") == 0);
  const Json a = read_json_file(d + "/ref.json"), b = read_json_file(out);
  CHECK(a["results"] == b["results"]);
  CHECK(b["run"]["cells_resumed"].get<size_t>() >= 18);
  CHECK(b["run"]["cells_resumed"].get<size_t>() + b["run"]["cells_run"].get<size_t>() == 300);
  CHECK(!fs::exists(journal));  // removed once the map holds every cell
}

TEST_CASE("a journal from another sweep config is refused", "[sweep][resume]") {
  const std::string d = tmpdir();
  const std::string a = put("ja.json", small_sweep(2, 2)), b = put("jb.json", small_sweep(3, 2));
  const SweepConfig ca = sweep_from_json(read_json_file(a));
  {
    std::vector<CellResult> cells(ca.cells());
    size_t loaded = 0;
    Journal j(d + "/shared.json.journal", ca, Shard{}, false, cells, loaded);  // a's journal
  }
  std::string err;
  CHECK(sh("sweep " + b + " -o " + d + "/shared.json", &err) == 2);
  CHECK_THAT(err, Catch::Matchers::Contains("different sweep config"));
  CHECK(fs::exists(d + "/shared.json.journal"));  // left untouched
  CHECK(!fs::exists(d + "/shared.json"));
  // nor is a journal of another build, or one whose header is damaged, mixed in
  const auto header_line = [&](const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    return line;
  };
  const std::string path = d + "/other_build.json";
  {
    std::vector<CellResult> cells(ca.cells());
    size_t loaded = 0;
    Journal j(path + ".journal", ca, Shard{}, false, cells, loaded);
  }
  Json h = Json::parse(header_line(path + ".journal"));
  CHECK(h["git_commit"] == git_commit());
  h["git_commit"] = "0123456789ab";
  const std::string other = h.dump() + "\n";
  for (const std::string& text : {other, std::string("5\n"), std::string("{\"journal\": \"reinit-sweep\"}\n")}) {
    INFO(text);
    { std::ofstream(path + ".journal", std::ios::trunc) << text; }
    CHECK(sh("sweep " + a + " -o " + path, &err) == 2);
    CHECK_THAT(err, Catch::Matchers::Contains(path + ".journal"));
    CHECK(header_line(path + ".journal") + "\n" == text);  // left untouched
  }
  CHECK_THAT(err, Catch::Matchers::Contains("not a reinit sweep journal"));
}

TEST_CASE("bad sweep configs exit 2 naming the field", "[sweep][config]") {
  using Catch::Matchers::Contains;
  using Case = test::BadConfig;
  const Case cases[] = {
      {"unknown_path", R"({"axes": [{"path": "model.joints.k_rr", "values": [1, 2]}]})", "axes[0].path"},
      {"empty_axis", R"({"axes": [{"path": "model.joints.k_r", "values": []}]})", "axes[0].values"},
      {"bad_count", R"({"axes": [{"path": "dt", "linspace": {"start": 1e-4, "stop": 5e-4, "count": 0}}]})", "axes[0].linspace.count"},
      {"fractional_count", R"({"axes": [{"path": "dt", "linspace": {"start": 1e-4, "stop": 5e-4, "count": 2.5}}]})", "axes[0].linspace.count"},
      {"conflicting", R"({"axes": [{"path": "model.neural.gamma", "values": [0.3]}, {"path": "model.neural.gamma", "values": [0.2]}]})", "axes[1].path"},
      {"bad_value", R"({"axes": [{"path": "model.body.m1", "values": [48, -1]}]})", "axes[0].values[1]"},
      {"no_axes", R"({"base": {}})", "axes"},
      {"bad_base", R"({"base": {"dt": "x"}, "axes": [{"path": "dt", "values": [1e-4]}]})", "base.dt"},
      {"not_a_number", R"({"axes": [{"path": "model.readings.inertia", "values": [1]}]})", "axes[0].path"},
      {"horizon_axis", R"({"axes": [{"path": "stop.horizon", "values": [2, 40]}]})", "axes[0].path"},
      {"base_horizon", R"({"base": {"stop": {"horizon": 12}}, "axes": [{"path": "dt", "values": [5e-4]}], "horizon": 20})", "base.stop.horizon"},
      {"base_recovery", R"({"base": {"stop": {"stop_on_recovery": false}}, "axes": [{"path": "dt", "values": [5e-4]}]})", "base.stop.stop_on_recovery"},
      {"huge_index", R"({"axes": [{"path": "phi_c_schedule.values[99999999999999999999]", "values": [0]}]})", "axes[0].path"},
      {"long_schedule", R"({"axes": [{"path": "phi_c_schedule.values[1000000]", "values": [0]}]})", "axes[0].path"},
      {"huge_grid", R"({"axes": [{"path": "dt", "linspace": {"start": 1e-4, "stop": 5e-4, "count": 10000000}},
                                 {"path": "model.neural.gamma", "linspace": {"start": 0.2, "stop": 0.3, "count": 10000000}}]})", "axes"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    std::string err;
    CHECK(sh("sweep " + put(std::string(c.name) + ".json", Json::parse(c.text)) + " -o " + tmpdir() + "/bad.json", &err) == 2);
    CHECK_THAT(err, Contains(c.field));
  }
  std::string err;
  const std::string ok = put("ok.json", small_sweep(2, 1));
  CHECK(sh("sweep " + ok + " -o " + tmpdir() + "/x.json --shard 3/3", &err) == 2);
  CHECK_THAT(err, Contains("--shard"));
  for (const char* cell : {"17abc", "1e3", "x"}) {
    INFO("--cell '" << cell << "'");
    CHECK(sh("sweep " + ok + " --cell '" + cell + "'", &err) == 2);
    CHECK_THAT(err, Contains("--cell"));
  }
  CHECK(sh("sweep " + ok + " -o " + tmpdir() + "/x.json -j 100000", &err) == 2);
  CHECK_THAT(err, Contains("--threads"));
  // an output that cannot be written is refused before any cell runs, leaving nothing behind
  const std::string out = tmpdir() + "/early.json";
  CHECK(sh("sweep " + ok + " -o " + out + " --csv " + tmpdir() + "/no_such_dir/early.csv", &err) == 2);
  CHECK_THAT(err, Contains("--csv") && Contains("no_such_dir"));
  CHECK(!fs::exists(out));
  CHECK(!fs::exists(out + ".journal"));
}

TEST_CASE("a model axis gets one snapshot per value, and the demo config loads", "[sweep]") {
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({
    "base": {"stop": {"duration": 3}, "phi_c_schedule": {"reference": "start"}},
    "axes": [{"path": "model.joints.k_r", "values": [1500, 2000]}, {"path": "phi_c_schedule.values[0]", "values": [-0.1]}],
    "horizon": 2})"));
  const SnapshotSet s = make_snapshots(cfg, 2);
  CHECK(s.snaps.size() == 2);
  CHECK(s.index_of(cfg, 0) == 0);
  CHECK(s.index_of(cfg, 1) == 1);
  CHECK(s.snaps[0].x != s.snaps[1].x);
  const SweepConfig demo = sweep_from_json(read_json_file(test::source_path("configs/sweep_demo.json")));
  CHECK(demo.cells() > 500);
  const std::vector<std::string> configs = test::example_configs("sweep_");
  for (const std::string& path : configs) {
    INFO(path);
    CHECK_NOTHROW(adaptive_sweep_from_json(read_json_file(path)));  // with or without "adaptive"
  }
  CHECK(configs.size() >= 3);
}

TEST_CASE("early exit on recovery agrees with running to the full horizon", "[sweep][early_exit]") {
  // includes a three-push schedule whose first left-BSP section after the pushes is within the
  // tolerance although the gait then falls backward: recovery needs successive sections
  Json j = Json::parse(R"({
    "base": {"pushes": [
        {"force": 40, "onset": {"after": "any_bsp", "index": 4, "delay": 0.15}},
        {"force": 40, "onset": {"after": "any_bsp", "index": 5, "delay": 0.15}},
        {"force": 40, "onset": {"after": "any_bsp", "index": 6, "delay": 0.15}}],
      "phi_c_schedule": {"values": [0.1, -0.05, -0.2]}, "stop": {"duration": 20}},
    "axes": [{"path": "phi_c_schedule.values[0]", "values": [0.1, -0.1]},
             {"path": "phi_c_schedule.values[1]", "values": [-0.05, 0.1]},
             {"path": "phi_c_schedule.values[2]", "values": [-0.2, 0.0]}],
    "horizon": 20})");
  const SweepConfig with = sweep_from_json(j);
  j["early_exit"] = false;
  const SweepConfig without = sweep_from_json(j);
  SweepOptions opt;
  const SweepOutcome a = run_sweep(with, opt), b = run_sweep(without, opt);
  int exited = 0;
  for (size_t i = 0; i < with.cells(); ++i) {
    INFO("cell " << i);
    CHECK(a.map.cells[i].outcome == b.map.cells[i].outcome);
    exited += a.map.cells[i].steps_to_recover >= 0;
  }
  const Scenario sc = with.cell_scenario(4);  // (1, 0, 0) of the sorted axes: [0.1, -0.05, -0.2]
  CHECK(sc.phi_c_schedule.values == std::vector<double>{0.1, -0.05, -0.2});
  CHECK(a.map.cells[4].outcome == CellOutcome::fell_backward);
  CHECK(a.map.cells[4].steps_to_recover == -1);
  CHECK(exited >= 1);  // and some cells did stop early, as walking
  WARN(exited << " of " << with.cells() << " cells stopped early on recovery");
}

TEST_CASE("the default recovery rule does not call the knee-stop near miss recovered, a looser one does",
          "[sweep][early_exit]") {
  // configs/sweep_knee_stop.json, k_r = 4000 and 20 N (cell 184): two successive left-BSP
  // sections at 0.427 and 0.335 of the snapshot, then a forward fall (docs/performance.md;
  // 0.501 and 0.288 with std::sin before the lanes' SLEEF sin/cos)
  const SweepConfig cfg = sweep_from_json(read_json_file(test::source_path("configs/sweep_knee_stop.json")));
  Scenario sc = cfg.cell_scenario(184);
  REQUIRE(sc.model.joints.k_r == 4000.0);
  REQUIRE(sc.pushes[0].force == 20.0);
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  REQUIRE(snap.converged);
  sc.stop.stop_on_recovery = true;
  sc.stop.horizon = -1;
  const RunResult strict = simulate(m, sc, &snap);
  CHECK(strict.outcome == Outcome::fell_forward);
  REQUIRE(strict.section_distances.size() >= 4);
  CHECK(strict.section_distances[2] > 0.4);  // the pair that looks recovered to a loose rule
  CHECK(strict.section_distances[2] < 0.45);
  CHECK(strict.section_distances[3] < 0.34);
  sc.stop.recovery_tolerance = 0.45;
  const RunResult loose = simulate(m, sc, &snap);
  CHECK(loose.outcome == Outcome::walking);  // stopped as recovered: wrong
  CHECK(loose.stopped_early);
  CHECK(loose.steps_to_recover >= 0);
}
