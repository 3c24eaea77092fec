// Adaptive maps: the cells an adaptive map runs equal the full grid's bit for bit, and the
// cells it fills agree with the full grid wherever the region is uniform; an island that holds
// a point of the initial grid is refined, one that holds none is missed (docs/critical.md,
// "What an initial grid can miss"); 1 vs 2 threads, kill -9 + resume and shards + merge give
// the same map; bad "adaptive" blocks exit 2 naming the field.
#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>

#include "sweep/boundary/adaptive_fill.h"
#include "sweep/boundary/adaptive_map.h"
#include "sweep/boundary/adaptive_run.h"
#include "tests/test_util.h"

using namespace reinit;
namespace fs = std::filesystem;

namespace {

// a push force x phi_c grid on short runs (the demo's axes over a wider force range)
Json small_adaptive(size_t n_force, size_t n_phi, size_t i_force, size_t i_phi, double verify = 0) {
  Json j = Json::parse(R"({
    "base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
             "phi_c_schedule": {"values": [-0.1]}, "stop": {"duration": 8}},
    "axes": [{"name": "push force", "path": "pushes[0].force", "linspace": {"start": 20, "stop": 180}},
             {"path": "phi_c_schedule.values[0]", "linspace": {"start": -0.4, "stop": 0.1}}],
    "horizon": 4})");
  j["axes"][0]["linspace"]["count"] = n_force;
  j["axes"][1]["linspace"]["count"] = n_phi;
  j["adaptive"] = {{"initial", {i_force, i_phi}}, {"verify", verify}};
  return j;
}

std::string put(const std::string& name, const Json& j) { return test::write_temp(name, j.dump(2)); }

SweepOptions threads(int n) {
  SweepOptions o;
  o.threads = n;
  return o;
}

// the outcome of every cell of the closure of box b in the full map agrees
bool box_uniform(const Refinement& ref, const SurvivalMap& full, size_t b) {
  bool first = true;
  CellOutcome o = CellOutcome::walking;
  for (size_t c = 0; c < ref.cells(); ++c) {
    if (!ref.in_owned_box(c, [b](size_t x) { return x == b; })) continue;
    if (first) o = full.cells[c].outcome, first = false;
    if (full.cells[c].outcome != o) return false;
  }
  return true;
}

// refinement of a synthetic 2-D map: truth(i, j) on a grid of shape[0] x shape[1]
std::vector<CellOutcome> refine(const Refinement& ref, const std::function<CellOutcome(size_t, size_t)>& truth,
                                size_t* run = nullptr) {
  AdaptiveFill fill(ref);
  const size_t n1 = ref.shape()[1];
  size_t ran = 0;
  for (int level = 0; level <= ref.levels(); ++level)
    for (size_t c : fill.decide(level)) fill.set_run(c, truth(c / n1, c % n1)), ++ran;
  if (run) *run = ran;
  std::vector<CellOutcome> out;
  for (size_t c = 0; c < ref.cells(); ++c) {
    REQUIRE(fill.state(c) != CellState::open);
    out.push_back(fill.outcome(c));
  }
  return out;
}

size_t wrong_cells(const Refinement& ref, const std::vector<CellOutcome>& map,
                   const std::function<CellOutcome(size_t, size_t)>& truth) {
  const size_t n1 = ref.shape()[1];
  size_t wrong = 0;
  for (size_t c = 0; c < ref.cells(); ++c) wrong += map[c] != truth(c / n1, c % n1) ? 1 : 0;
  return wrong;
}

// walking inside [i0, i1] x [j0, j1], falling elsewhere
std::function<CellOutcome(size_t, size_t)> island(size_t i0, size_t i1, size_t j0, size_t j1) {
  return [=](size_t i, size_t j) {
    return i >= i0 && i <= i1 && j >= j0 && j <= j1 ? CellOutcome::walking : CellOutcome::fell_backward;
  };
}

}  // namespace

TEST_CASE("adaptive cells that run equal the full grid's bit for bit, filled cells agree where the region is uniform",
          "[adaptive]") {
  const AdaptiveSweep s = adaptive_sweep_from_json(small_adaptive(17, 17, 5, 5));
  REQUIRE(s.adaptive);
  const AdaptiveRun a = run_adaptive(s, threads(2));
  const SweepOutcome full = run_sweep(s.cfg, threads(2));
  const Refinement ref(s.cfg.shape(), s.spec.initial);
  size_t ran = 0, filled = 0, filled_uniform = 0;
  for (size_t c = 0; c < s.cfg.cells(); ++c) {
    INFO("cell " << c);
    REQUIRE(a.state[c] != CellState::open);
    if (a.state[c] == CellState::run) {
      ++ran;
      CHECK(same_bits(a.sweep.map.cells[c], full.map.cells[c]));
      continue;
    }
    ++filled;
    if (!box_uniform(ref, full.map, ref.box_of(c))) continue;
    ++filled_uniform;
    CHECK(a.sweep.map.cells[c].outcome == full.map.cells[c].outcome);
  }
  CHECK(ran >= 25);  // the initial grid and the refined boundary
  CHECK(filled > ran);
  CHECK(filled_uniform > 0);
  const Json map = adaptive_map_to_json(s, a);
  CHECK(map["adaptive"]["simulated"] == ran);
  CHECK(map["adaptive"]["filled"] == filled);
  const Json fj = map_to_json(s.cfg, full.map);
  for (size_t c = 0; c < s.cfg.cells(); ++c) {
    CHECK(map["results"]["simulated"][c] == (a.state[c] == CellState::run));
    if (a.state[c] == CellState::run) CHECK(map["results"]["distance"][c] == fj["results"]["distance"][c]);
    else CHECK(map["results"]["distance"][c].is_null());
  }
}

TEST_CASE("an adaptive map whose initial grid is the full grid is the full grid's map", "[adaptive][cli]") {
  const std::string d = test::temp_dir();
  const std::string cfg = put("adaptive_whole.json", small_adaptive(5, 4, 5, 4));
  REQUIRE(test::run_reinit("sweep " + cfg + " -o " + d + "/whole_ad.json").code == 0);
  REQUIRE(test::run_reinit("sweep " + cfg + " -o " + d + "/whole_full.json --no-adaptive").code == 0);
  Json a = read_json_file(d + "/whole_ad.json"), f = read_json_file(d + "/whole_full.json");
  CHECK(a["adaptive"]["simulated"] == 20);
  CHECK(a["adaptive"]["filled"] == 0);
  CHECK(!f.contains("adaptive"));
  CHECK(!f["results"].contains("simulated"));
  CHECK(a["results"]["simulated"] == Json(std::vector<bool>(20, true)));
  a["results"].erase("simulated");
  a["results"].erase("verified_fill");
  CHECK(a["results"] == f["results"]);
}

namespace {

// the levels as the definition states them, tabulated per axis value: each level halves every
// interval of the level before that is two or more grid steps long, at its integer midpoint
struct LevelTable {
  std::vector<std::vector<int>> born;
  std::vector<std::vector<std::pair<size_t, size_t>>> parent;
  int levels = 0;
};

LevelTable level_table(const std::vector<size_t>& shape, const std::vector<size_t>& initial) {
  LevelTable t;
  for (size_t k = 0; k < shape.size(); ++k) {
    const size_t ratio = initial[k] < 2 ? 1 : (shape[k] - 1) / (initial[k] - 1);
    t.born.emplace_back(shape[k], -1);
    t.parent.emplace_back(shape[k]);
    std::vector<size_t> points;
    for (size_t j = 0; j < initial[k]; ++j) points.push_back(j * ratio), t.born[k][j * ratio] = 0;
    for (int level = 1;; ++level) {
      std::vector<size_t> next;
      for (size_t i = 0; i < points.size(); ++i) {
        next.push_back(points[i]);
        if (i + 1 == points.size() || points[i + 1] - points[i] < 2) continue;
        const size_t mid = points[i] + (points[i + 1] - points[i]) / 2;
        t.born[k][mid] = level, t.parent[k][mid] = {points[i], points[i + 1]};
        next.push_back(mid);
      }
      if (next.size() == points.size()) break;
      t.levels = std::max(t.levels, level);
      points = std::move(next);
    }
  }
  return t;
}

}  // namespace

TEST_CASE("refinement levels, faces and a shard's cell counts equal a per-value table's", "[adaptive]") {
  const std::vector<std::pair<std::vector<size_t>, std::vector<size_t>>> cases = {
      {{33, 33}, {9, 9}}, {{13, 7}, {4, 4}}, {{10, 1, 9}, {4, 1, 2}}, {{21}, {21}}, {{25, 5}, {2, 5}}, {{64}, {4}}};
  for (const auto& [shape, initial] : cases) {
    CAPTURE(shape, initial);
    const Refinement ref(shape, initial);
    const LevelTable t = level_table(shape, initial);
    CHECK(ref.levels() == t.levels);
    std::vector<size_t> corners;
    for (size_t cell = 0; cell < ref.cells(); ++cell) {
      size_t rest = cell;
      std::vector<size_t> c(shape.size());
      int level = 0;
      for (size_t k = shape.size(); k-- > 0;) c[k] = rest % shape[k], rest /= shape[k];
      for (size_t k = 0; k < c.size(); ++k) level = std::max(level, t.born[k][c[k]]);
      REQUIRE(ref.level_of(cell) == level);
      if (level == 0) continue;
      ref.corners(cell, corners);
      for (size_t corner : corners) REQUIRE(ref.level_of(corner) < level);
      // the face's corners bracket the cell on every axis new at its level, per the table
      for (size_t k = 0; k < c.size(); ++k)
        if (t.born[k][c[k]] == level) {
          const size_t stride = [&] { size_t s = 1; for (size_t j = k + 1; j < shape.size(); ++j) s *= shape[j]; return s; }();
          CHECK(corners.front() / stride % shape[k] == t.parent[k][c[k]].first);
          CHECK(corners.back() / stride % shape[k] == t.parent[k][c[k]].second);
        }
    }
    size_t total = 0;
    for (int level = 0; level <= ref.levels(); ++level) {
      const std::vector<size_t> at = ref.cells_at(level);
      total += at.size();
      for (size_t cell : at) REQUIRE(ref.level_of(cell) == level);
    }
    CHECK(total == ref.cells());
    for (int n = 1; n <= 4; ++n)
      for (int i = 0; i < n; ++i) {
        const std::function<bool(size_t)> owns = [&](size_t box) { return static_cast<int>(box % n) == i; };
        size_t covered = 0, first = 0;
        for (size_t cell = 0; cell < ref.cells(); ++cell)
          if (ref.in_owned_box(cell, owns)) ++covered, first += ref.level_of(cell) == 0;
        CHECK(ref.count_covered(owns, false) == covered);
        CHECK(ref.count_covered(owns, true) == first);
      }
  }
}

TEST_CASE("refinement does not skip an island the initial grid resolves, and misses one strictly inside a box",
          "[adaptive]") {
  // 33 x 33 cells, initial grid 9 x 9: boxes of 4 x 4 steps; falling everywhere but the island
  const Refinement ref({33, 33}, {9, 9});
  REQUIRE(ref.levels() == 2);
  // holds the initial point (16, 16); the corners of its boxes' outer square (12..20)^2 all fall
  const auto found = island(14, 18, 15, 17);
  size_t run = 0;
  CHECK(wrong_cells(ref, refine(ref, found, &run), found) == 0);
  CHECK(run < 33 * 33 / 2);
  // one cell on an initial point: found, and the map exact
  const auto point = island(8, 8, 24, 24);
  CHECK(wrong_cells(ref, refine(ref, point), point) == 0);
  // 3 x 3 cells strictly inside the box (12..16)^2: none of its cells is on the initial grid
  const auto inside = island(13, 15, 13, 15);
  const std::vector<CellOutcome> missed = refine(ref, inside, &run);
  CHECK(wrong_cells(ref, missed, inside) == 9);
  CHECK(run == 81);  // the initial grid only: every face's corners agree
  // wider than a box along one axis but between initial values on the other: missed as well;
  // shifted by two cells so that it holds initial values on both axes: found
  const auto strip = island(13, 15, 11, 17);
  CHECK(wrong_cells(ref, refine(ref, strip), strip) == 21);
  const auto shifted = island(11, 13, 11, 17);
  CHECK(wrong_cells(ref, refine(ref, shifted), shifted) == 0);
}

TEST_CASE("adaptive maps: 1 vs 2 threads, kill -9 + resume, and shards + merge give the same map bit for bit",
          "[adaptive][resume][shard]") {
  const std::string d = test::temp_dir();
  const std::string cfg = put("adaptive_kill.json", small_adaptive(33, 33, 9, 9, 0.05));
  REQUIRE(test::run_reinit("sweep " + cfg + " -o " + d + "/ad_ref.json -j 2").code == 0);
  REQUIRE(test::run_reinit("sweep " + cfg + " -o " + d + "/ad_one.json -j 1").code == 0);
  const Json ref = read_json_file(d + "/ad_ref.json");
  CHECK(read_json_file(d + "/ad_one.json")["results"] == ref["results"]);
  CHECK(read_json_file(d + "/ad_one.json")["adaptive"] == ref["adaptive"]);
  const size_t ran = ref["adaptive"]["simulated"].get<size_t>();
  CHECK(ran > 81);
  CHECK(ran < 33 * 33 / 2);
  CHECK(ref["adaptive"]["verify"]["cells"].get<size_t>() > 0);

  const std::string out = d + "/ad_killed.json";
  test::kill_and_resume("sweep", cfg, out, 100, "{\"i\": 5, \"o\"");
  const Json resumed = read_json_file(out);
  CHECK(resumed["results"] == ref["results"]);
  CHECK(resumed["adaptive"] == ref["adaptive"]);
  CHECK(resumed["run"]["cells_resumed"].get<size_t>() >= 90);
  CHECK(!fs::exists(out + ".journal"));

  std::string parts;
  for (const std::string& s : test::run_shards("sweep", cfg, d + "/ad_s", 3)) parts += " " + s;
  REQUIRE(test::run_reinit("merge -o " + d + "/ad_merged.json" + parts).code == 0);
  const Json merged = read_json_file(d + "/ad_merged.json");
  CHECK(merged["results"] == ref["results"]);
  CHECK(merged["adaptive"] == ref["adaptive"]);
  CHECK(merged["config_hash"] == ref["config_hash"]);
}

TEST_CASE("bad adaptive configs exit 2 naming the field", "[adaptive][config]") {
  using Catch::Matchers::Contains;
  const std::string d = test::temp_dir();
  struct Case {
    const char* name;
    Json adaptive;
    const char* field;
  };
  const Case cases[] = {
      {"not_multiple", {{"initial", {5, 4}}}, "adaptive.initial[1]"},  // 17 - 1 = 16 is no multiple of 3
      {"not_multiple0", {{"initial", {4, 5}}}, "adaptive.initial[0]"},
      {"short", {{"initial", {5}}}, "adaptive.initial"},
      {"long", {{"initial", {5, 5, 5}}}, "adaptive.initial"},
      {"one_point", {{"initial", {1, 5}}}, "adaptive.initial[0]"},
      {"too_many", {{"initial", {5, 33}}}, "adaptive.initial[1]"},
      {"not_integer", {{"initial", {5, 2.5}}}, "adaptive.initial[1]"},
      {"no_initial", {{"verify", 0.1}}, "adaptive.initial"},
      {"verify", {{"initial", {5, 5}}, {"verify", 1.5}}, "adaptive.verify"},
      {"verify_text", {{"initial", {5, 5}}, {"verify", "some"}}, "adaptive.verify"},
      {"unknown", {{"initial", {5, 5}}, {"levels", 3}}, "adaptive.levels"},
      {"not_object", Json::array({5, 5}), "adaptive"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    Json j = small_adaptive(17, 17, 5, 5);
    j["adaptive"] = c.adaptive;
    const std::string out = d + "/bad_ad_" + c.name + ".json";
    const test::Ran r = test::run_reinit("sweep " + put(std::string("ad_") + c.name + ".json", j) + " -o " + out);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(c.field));
    CHECK(!fs::exists(out));
    CHECK(!fs::exists(out + ".journal"));
    // --no-adaptive checks the block too
    const test::Ran nd = test::run_reinit("sweep " + test::temp_dir() + "/ad_" + c.name + ".json --no-adaptive --dry-run");
    CHECK(nd.code == 2);
    CHECK_THAT(nd.err, Contains(c.field));
  }
  const test::Ran dry = test::run_reinit("sweep " + put("ad_ok.json", small_adaptive(17, 17, 5, 5)) + " --dry-run");
  CHECK(dry.code == 0);
  // --no-adaptive: the full grid's estimate (a bad block is refused above for its own field)
  const test::Ran full = test::run_reinit("sweep " + test::temp_dir() + "/ad_ok.json --no-adaptive --dry-run");
  CHECK(full.code == 0);
  CHECK_THAT(full.out, Contains("cells: 289"));
  CHECK_THAT(dry.out, Contains("level 0 runs 25 cells") && Contains("at most 289 cells"));
}
