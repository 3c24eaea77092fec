// reinit critical: the scan and bisection find the boundary a full grid of the same lattice
// shows, in at most 2 + ceil(log2 intervals) runs; intervals without a boundary are reported
// as such; bands; threads, kill -9 + resume and shards do not change a bit; bad configs exit 2.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "sweep/boundary/critical_curve.h"
#include "tests/sweep_util.h"
#include "tests/test_util.h"

using namespace reinit;
namespace fs = std::filesystem;

namespace {

CriticalSpec spec(size_t intervals, int probes, bool bands = false) {
  CriticalSpec s;
  s.start = 0;
  s.stop = static_cast<double>(intervals);
  s.tolerance = 1;
  s.intervals = intervals;
  s.probes = probes;
  s.bands = bands;
  return s;
}

// a synthetic axis: walking on the given lattice intervals [lo, hi], fell_backward elsewhere
struct Line {
  std::vector<std::pair<long, long>> walking;
  int calls = 0;
  CellOutcome operator()(long k) {
    ++calls;
    for (const auto& [lo, hi] : walking)
      if (k >= lo && k <= hi) return CellOutcome::walking;
    return CellOutcome::fell_backward;
  }
};

CriticalPoint search(const CriticalSpec& s, Line& line) {
  return search_point(s, [&](long k) { return line(k); });
}

// a push-phase x force search on short runs: force 20-180 N to 5 N
Json small_critical(int probes = 3) {
  return Json::parse(R"({
    "base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
             "stop": {"duration": 8}},
    "axes": [{"name": "push delay", "path": "pushes[0].onset.delay", "values": [0.1, 0.3]},
             {"name": "push force", "path": "pushes[0].force", "critical": true,
              "linspace": {"start": 20, "stop": 180}, "tolerance": 5, "probes": )" + std::to_string(probes) + R"(}],
    "horizon": 4})");
}

std::string put(const std::string& name, const Json& j) { return test::write_temp(name, j.dump(2)); }

bool walks(const SurvivalMap& m, size_t cell) { return m.cells[cell].outcome == CellOutcome::walking; }

bool same_points(const CriticalRun& a, const CriticalRun& b) {
  for (size_t p = 0; p < a.points.size(); ++p) {
    const CriticalPoint &x = a.points[p], &y = b.points[p];
    if (x.status != y.status || x.survived != y.survived || x.fell != y.fell || x.outcome != y.outcome ||
        x.islands != y.islands || x.runs != y.runs || x.bands.size() != y.bands.size())
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE("bisection finds every boundary of a step in 2 + ceil(log2 intervals) runs", "[critical]") {
  // 0-200 N to 0.25 N: 800 lattice intervals, 12 runs without probes
  const CriticalSpec s = spec(800, 0);
  for (long edge = 0; edge <= 801; ++edge) {
    Line line{{{0, edge - 1}}};
    const CriticalPoint p = search(s, line);
    INFO("walking below " << edge);
    CHECK(p.runs == line.calls);  // each value run once
    CHECK(p.runs <= 12);
    if (edge == 0) {
      CHECK(p.status == PointStatus::fails_at_start);
      CHECK(p.survived == -1);
      CHECK(p.fell == 0);
    } else if (edge == 801) {
      CHECK(p.status == PointStatus::all_walk);
      CHECK(p.survived == 800);
      CHECK(p.fell == -1);
    } else {
      CHECK(p.status == PointStatus::boundary);
      CHECK(p.survived == edge - 1);
      CHECK(p.fell == edge);
      CHECK(p.outcome == CellOutcome::fell_backward);
    }
  }
  // with 7 probes: the scan's 9 values, then one bracket of 100 intervals
  Line line{{{0, 436}}};
  const CriticalPoint p = search(spec(800, 7), line);
  CHECK(p.fell == 437);
  CHECK(p.probe_runs == 7);
  CHECK(p.runs - p.probe_runs <= 12);
  CHECK(p.runs == 9 + 7);
}

TEST_CASE("walking above the boundary is reported as islands, and an island between probes is missed",
          "[critical]") {
  const CriticalSpec s = spec(800, 7);  // scan every 100
  Line line{{{0, 150}, {480, 520}, {640, 660}}};
  CriticalPoint p = search(s, line);
  CHECK(p.status == PointStatus::boundary);
  CHECK(p.fell == 151);
  CHECK(p.islands == std::vector<long>{500});  // 640-660 holds no scan value
  line = Line{{{300, 420}}};                  // the start falls: no boundary, walking above it
  p = search(s, line);
  CHECK(p.status == PointStatus::fails_at_start);
  CHECK(p.survived == -1);
  CHECK(p.islands == (std::vector<long>{300, 400}));
}

TEST_CASE("bands: every walking interval that holds a scan value, to the lattice step", "[critical]") {
  const CriticalSpec s = spec(800, 7, true);
  Line line{{{0, 40}, {199, 450}, {600, 610}, {720, 730}, {790, 800}}};
  const CriticalPoint p = search(s, line);
  REQUIRE(p.status == PointStatus::bands);
  REQUIRE(p.bands.size() == 4);  // 720-730 lies between the scan values 700 and 800
  const long want[4][4] = {{0, 40, -1, 41}, {199, 450, 198, 451}, {600, 610, 599, 611}, {790, 800, 789, -1}};
  for (size_t b = 0; b < 4; ++b) {
    INFO("band " << b);
    CHECK(p.bands[b].from == want[b][0]);
    CHECK(p.bands[b].to == want[b][1]);
    CHECK(p.bands[b].below == want[b][2]);
    CHECK(p.bands[b].above == want[b][3]);
  }
  Line none{{}};
  CHECK(search(s, none).bands.empty());
}

TEST_CASE("critical points equal the boundary of the full lattice grid, whatever the threads and prefixes",
          "[critical]") {
  const CriticalConfig cfg = critical_from_json(small_critical());
  REQUIRE(cfg.spec.intervals == 32);
  REQUIRE(cfg.points() == 2);
  const auto r3 = test::run_three_ways(cfg, run_critical);
  const CriticalRun &a = r3.one, &b = r3.two, &c = r3.plain;
  SweepOptions two;
  two.threads = 2;
  const SweepOutcome full = run_sweep(cfg.lattice, two);
  for (size_t p = 0; p < cfg.points(); ++p) {
    INFO("point " << p);
    long first_fall = 0;
    while (first_fall <= 32 && walks(full.map, cfg.cell(p, static_cast<size_t>(first_fall)))) ++first_fall;
    REQUIRE(first_fall > 0);
    REQUIRE(first_fall <= 32);  // the interval holds the boundary at both phases
    const CriticalPoint& r = a.points[p];
    CHECK(r.status == PointStatus::boundary);
    CHECK(r.fell == first_fall);
    CHECK(r.survived == first_fall - 1);
    CHECK(r.outcome == full.map.cells[cfg.cell(p, static_cast<size_t>(first_fall))].outcome);
    std::vector<long> islands;  // walking scan values above the boundary, as the full grid has them
    for (long k : scan_indices(cfg.spec))
      if (k > first_fall && walks(full.map, cfg.cell(p, static_cast<size_t>(k)))) islands.push_back(k);
    CHECK(r.islands == islands);
    CHECK(r.runs <= 2 + 3 + 3);  // ends, 3 probes, a bracket of 8 intervals
  }
  CHECK(same_points(a, b));
  CHECK(same_points(a, c));
  CHECK(a.run.rk4_steps == b.run.rk4_steps);
  CHECK(a.run.rk4_steps < c.run.rk4_steps);  // one walk to the push per point
  const Json doc = curve_to_json(cfg, a);
  CHECK(doc["results"][0]["pushes[0].onset.delay"] == 0.1);
  CHECK(doc["results"][1]["fell"].get<double>() == 20.0 + 5.0 * static_cast<double>(a.points[1].fell));
}

TEST_CASE("an interval without a boundary is reported as such, not as a bracket", "[critical][cli]") {
  const std::string d = test::temp_dir();
  Json walk = small_critical(1), fall = small_critical(1);
  walk["axes"][1]["linspace"] = {{"start", 0}, {"stop", 20}};  // every push walks
  fall["axes"][1]["linspace"] = {{"start", 160}, {"stop", 220}};  // every push falls
  fall["axes"][1]["tolerance"] = 20;
  REQUIRE(test::run_reinit("critical " + put("walk.json", walk) + " -o " + d + "/walk_curve.json").code == 0);
  REQUIRE(test::run_reinit("critical " + put("fall.json", fall) + " -o " + d + "/fall_curve.json --csv " + d + "/fall.csv").code == 0);
  const Json walk_curve = read_json_file(d + "/walk_curve.json");  // alive through the loop
  for (const Json& r : walk_curve["results"]) {
    CHECK(r["status"] == "all_walk");
    CHECK(r["survived"] == 20.0);
    CHECK(r["fell"].is_null());
    CHECK(r["outcome"].is_null());
  }
  const Json fall_curve = read_json_file(d + "/fall_curve.json");
  for (const Json& r : fall_curve["results"]) {
    CHECK(r["status"] == "fails_at_start");
    CHECK(r["survived"].is_null());
    CHECK(r["fell"] == 160.0);
    CHECK(r["outcome"] == "fell_backward");
    CHECK(r["islands"].empty());
    CHECK(r["runs"] == 3);  // 160, 180 (the probe) and 220
  }
  CHECK(test::count_lines(d + "/fall.csv") == 1 + 2);
}

TEST_CASE("bands of phi_c equal the walking intervals of the full lattice grid", "[critical]") {
  // phi_c of the first BSP after a push: too little and too much knee flexion both fall
  const CriticalConfig cfg = critical_from_json(Json::parse(R"({
    "base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 0, "delay": 0.25}}],
             "phi_c_schedule": {"values": [-0.1]}, "stop": {"duration": 8}},
    "axes": [{"path": "pushes[0].force", "values": [0, 60]},
             {"path": "phi_c_schedule.values[0]", "critical": true, "linspace": {"start": -0.7, "stop": 0.3},
              "tolerance": 0.05, "probes": 4, "bands": true}],
    "horizon": 4})"));
  SweepOptions opt;
  opt.threads = 2;
  const CriticalRun r = run_critical(cfg, opt);
  const SweepOutcome full = run_sweep(cfg.lattice, opt);
  const std::vector<long> scan = scan_indices(cfg.spec);
  for (size_t p = 0; p < cfg.points(); ++p) {
    INFO("point " << p);
    std::vector<std::pair<long, long>> want;  // maximal walking runs holding a scan value
    for (long k = 0; k <= 20; ++k) {
      if (!walks(full.map, cfg.cell(p, static_cast<size_t>(k)))) continue;
      long e = k;
      while (e + 1 <= 20 && walks(full.map, cfg.cell(p, static_cast<size_t>(e + 1)))) ++e;
      if (std::any_of(scan.begin(), scan.end(), [&](long s) { return s >= k && s <= e; })) want.emplace_back(k, e);
      k = e;
    }
    const CriticalPoint& pt = r.points[p];
    REQUIRE(pt.bands.size() == want.size());
    CHECK(!want.empty());
    for (size_t b = 0; b < want.size(); ++b) {
      CHECK(pt.bands[b].from == want[b].first);
      CHECK(pt.bands[b].to == want[b].second);
      CHECK(pt.bands[b].above == (want[b].second == 20 ? -1 : want[b].second + 1));
    }
  }
}

TEST_CASE("a critical search killed with SIGKILL resumes to the same curve, and shards merge to it",
          "[critical][resume][shard]") {
  const std::string d = test::temp_dir();
  Json j = small_critical(3);
  j["axes"][0]["values"] = Json::array();
  for (int i = 0; i < 24; ++i) j["axes"][0]["values"].push_back(0.025 * i);  // 24 points, ~200 runs
  const std::string cfg = put("kill_critical.json", j);
  REQUIRE(test::run_reinit("critical " + cfg + " -o " + d + "/ref_curve.json -j 2").code == 0);
  const std::string out = d + "/killed_curve.json";
  test::kill_and_resume("critical", cfg, out, 20, "{\"i\": 3, \"o\"");
  const Json ref = read_json_file(d + "/ref_curve.json"), b = read_json_file(out);
  CHECK(ref["results"] == b["results"]);
  CHECK(b["run"]["cells_resumed"].get<size_t>() >= 18);
  CHECK(!fs::exists(out + ".journal"));

  std::string parts;
  for (const std::string& s : test::run_shards("critical", cfg, d + "/crit_s", 3)) parts += " " + s;
  REQUIRE(test::run_reinit("merge -o " + d + "/crit_merged.json --csv " + d + "/crit_merged.csv" + parts).code == 0);
  const Json merged = read_json_file(d + "/crit_merged.json");
  CHECK(merged["results"] == ref["results"]);
  CHECK(merged["config_hash"] == ref["config_hash"]);
  CHECK(test::count_lines(d + "/crit_merged.csv") == 1 + 24);
  const test::Ran missing = test::run_reinit("merge -o " + d + "/m.json " + d + "/crit_s0.json " + d + "/crit_s1.json");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Catch::Matchers::Contains("missing shard") && Catch::Matchers::Contains("2/3"));
}

TEST_CASE("bad critical configs exit 2 naming the field", "[critical][config]") {
  using Catch::Matchers::Contains;
  const std::string base = R"("base": {"pushes": [{"force": 1}]}, )";
  const test::BadConfig cases[] = {
      {"none", R"({"axes": [{"path": "pushes[0].force", "linspace": {"start": 0, "stop": 10, "count": 3}}]})", "axes"},
      {"two", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}, "tolerance": 1},
                           {"path": "pushes[0].duration", "critical": true, "linspace": {"start": 0.1, "stop": 0.2}, "tolerance": 0.01}]})", "axes[1].critical"},
      {"values", R"({"axes": [{"path": "pushes[0].force", "critical": true, "values": [1, 2], "tolerance": 1}]})", "axes[0].values"},
      {"count", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10, "count": 5}, "tolerance": 1}]})", "axes[0].linspace.count"},
      {"no_tolerance", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}}]})", "axes[0].tolerance"},
      {"zero_tolerance", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}, "tolerance": 0}]})", "axes[0].tolerance"},
      {"fine_tolerance", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}, "tolerance": 1e-9}]})", "axes[0].tolerance"},
      {"reversed", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 10, "stop": 0}, "tolerance": 1}]})", "axes[0].linspace.stop"},
      {"probes", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}, "tolerance": 1, "probes": -1}]})", "axes[0].probes"},
      {"bands", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}, "tolerance": 1, "bands": "yes"}]})", "axes[0].bands"},
      {"flag", R"({"axes": [{"path": "pushes[0].force", "critical": 1, "linspace": {"start": 0, "stop": 10}, "tolerance": 1}]})", "axes[0].critical"},
      {"stray_tolerance", R"({"axes": [{"path": "pushes[0].duration", "values": [0.1], "tolerance": 1},
                                       {"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}, "tolerance": 1}]})", "axes[0].tolerance"},
      {"model_axis", R"({"axes": [{"path": "model.joints.k_r", "critical": true, "linspace": {"start": 100, "stop": 4000}, "tolerance": 10}]})", "axes[0].path"},
      {"bad_value", R"({"axes": [{"path": "pushes[0].duration", "critical": true, "linspace": {"start": -1, "stop": 1}, "tolerance": 0.1}]})", "axes[0].linspace"},
      {"unknown", R"({"axes": [{"path": "pushes[0].force", "critical": true, "linspace": {"start": 0, "stop": 10}, "tolerance": 1, "tol": 1}]})", "axes[0].tol"},
  };
  for (const test::BadConfig& c : cases) {
    INFO(c.name);
    std::string text = c.text;
    text.insert(1, base);
    const test::Ran r = test::run_reinit("critical " + test::write_temp(std::string("crit_") + c.name + ".json", text) + " -o " +
                                         test::temp_dir() + "/bad_curve.json");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(c.field));
  }
  CHECK(!fs::exists(test::temp_dir() + "/bad_curve.json.journal"));
  const std::string ok = put("crit_ok.json", small_critical());
  const test::Ran shard = test::run_reinit("critical " + ok + " -o " + test::temp_dir() + "/x.json --shard 2/2");
  CHECK(shard.code == 2);
  CHECK_THAT(shard.err, Contains("--shard"));
  const test::Ran dry = test::run_reinit("critical " + ok + " --dry-run");
  CHECK(dry.code == 0);
  // a curve and a survival map are not shards of one run
  const std::string d = test::temp_dir();
  REQUIRE(test::run_reinit("critical " + ok + " -o " + d + "/c0.json --shard 0/2").code == 0);
  const test::Ran mixed = test::run_reinit("merge -o " + d + "/mm.json " + d + "/c0.json " + put("not_curve.json", Json::parse(R"({"format": "reinit-survival-map"})")));
  CHECK(mixed.code == 2);
  CHECK_THAT(mixed.err, Contains("not_curve.json") && Contains("format"));
}

TEST_CASE("critical --dt-check: each point searched again at dt/2, as a run at dt/2 finds it, its shift reported",
          "[critical][cli][dtcheck]") {
  const std::string dir = test::temp_dir(), cfg = test::source_path("configs/critical_phase.json");
  const std::string small = " --set axes[0].linspace.count=3 --set axes[1].tolerance=1";
  const test::Ran r = test::run_reinit("critical " + cfg + small + " --dt-check -o " + dir + "/dtc.json --csv " + dir + "/dtc.csv");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Catch::Matchers::Contains("dt check: boundaries resolved to +-"));
  const test::Ran half = test::run_reinit("critical " + cfg + small + " --set base.dt=0.00025 -o " + dir + "/dtc_half.json");
  REQUIRE(half.code == 0);
  const Json a = read_json_file(dir + "/dtc.json"), b = read_json_file(dir + "/dtc_half.json");
  const Json& n = a["numerical"];
  CHECK(n["dt2"].get<double>() == 0.00025);
  REQUIRE(n["points"].size() == 3);
  double worst = 0;
  for (size_t p = 0; p < 3; ++p) {
    INFO("point " << p);
    CHECK(n["points"][p]["survived_dt2"] == b["results"][p]["survived"]);
    CHECK(n["points"][p]["fell_dt2"] == b["results"][p]["fell"]);
    const double mid = 0.5 * (a["results"][p]["survived"].get<double>() + a["results"][p]["fell"].get<double>());
    const double mid2 = 0.5 * (b["results"][p]["survived"].get<double>() + b["results"][p]["fell"].get<double>());
    CHECK(n["points"][p]["shift"].get<double>() == Approx(mid2 - mid));
    worst = std::max(worst, std::fabs(mid2 - mid));
  }
  CHECK(n["max_shift"].get<double>() == Approx(worst));
  CHECK(test::read_text(dir + "/dtc.csv").find(",shift_dt2\n") != std::string::npos);
  const test::Ran sharded = test::run_reinit("critical " + cfg + small + " --dt-check --shard 0/2 -o " + dir + "/x.json");
  CHECK(sharded.code == 2);
  CHECK_THAT(sharded.err, Catch::Matchers::Contains("--dt-check"));
}
