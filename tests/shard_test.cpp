// Shard maps are checked, not trusted: merge refuses a shard whose config does not match its
// config_hash, whose axes are not its config's, or whose cells were edited (checksums) or hold
// values no run gives, naming the file and the cell. A model without a steady gait gives
// no_gait cells that say why.
#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <vector>

#include "sweep/run/runner.h"
#include "sweep/store/shard_check.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

namespace {

SweepConfig six_cells() {
  return sweep_from_json(Json::parse(R"({"base": {"pushes": [{"force": 40, "onset": {"after": "left_bsp", "index": 1, "delay": 0.2}}],
      "stop": {"duration": 4}},
      "axes": [{"path": "pushes[0].force", "values": [0, 60, 250]}, {"path": "phi_c_schedule.values[0]", "values": [-0.2, 0.0]}],
      "horizon": 3})"));
}

struct Shards {
  std::vector<Json> docs;
  std::vector<std::string> names;
  Json full;
};

const Shards& shards() {
  static const Shards s = [] {
    const SweepConfig cfg = six_cells();
    Shards out;
    SweepOptions o;
    o.threads = 1;
    out.full = map_to_json(cfg, run_sweep(cfg, o).map);
    for (int i = 0; i < 2; ++i) {
      o.shard = Shard{i, 2};
      o.sharded = true;
      out.docs.push_back(map_to_json(cfg, run_sweep(cfg, o).map));
      out.names.push_back("s" + std::to_string(i) + ".json");
    }
    return out;
  }();
  return s;
}

std::string merge_error(const std::vector<Json>& docs) {
  try {
    merge_shards(docs, shards().names);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// shard 1 with cell 3 (one of its own) changed by `edit`; reseal: recompute its checksum
std::vector<Json> edited(const std::function<void(Json&)>& edit, bool reseal = false) {
  std::vector<Json> d = shards().docs;
  edit(d[1]);
  if (reseal) d[1]["cell_checksums"] = cell_checksums(d[1]["results"], 6);
  return d;
}

// another outcome for entry k
void flip_entry(Json& j, size_t k) {
  Json& o = j["results"]["outcome"][k];
  o = o == "walking" ? "fell_forward" : "walking";
}
// for cell 3 of a whole-grid shard, and of compact shard 1 (its entry 1)
void flip(Json& j) { flip_entry(j, 3); }
void flip_entry_1(Json& j) { flip_entry(j, 1); }

}  // namespace

TEST_CASE("merged shards carry the unsplit map's cell checksums", "[sweep][shard]") {
  const Json merged = merge_shards(shards().docs, shards().names);
  CHECK(merged["results"] == shards().full["results"]);
  CHECK(merged["cell_checksums"] == shards().full["cell_checksums"]);
  CHECK(shards().full["cell_checksums"].size() == 6);
  CHECK(shards().docs[1]["cell_checksums"][0].is_null());  // not this shard's cell
}

TEST_CASE("an edited or implausible shard cell is refused naming the file and the cell", "[sweep][shard]") {
  // a flipped outcome, t = -5, d = 1e308, a string for a number: each entered the map
  CHECK_THAT(merge_error(edited(flip)),
             Contains("s1.json") && Contains("cell 3") && Contains("checksum"));
  CHECK_THAT(merge_error(edited([](Json& j) { j["results"]["distance"][3] = 1e308; })), Contains("cell 3: checksum"));
  // with the checksum made to match, the values are still checked
  CHECK_THAT(merge_error(edited([](Json& j) { j["results"]["distance"][3] = 1e308; }, true)),
             Contains("cell 3") && Contains("distance 1e+308"));
  CHECK_THAT(merge_error(edited([](Json& j) {
               j["results"]["outcome"][3] = "fell_backward";
               j["results"]["time_to_fall"][3] = -5;
             }, true)),
             Contains("cell 3") && Contains("time_to_fall -5"));
  CHECK_THAT(merge_error(edited([](Json& j) { j["results"]["bsps_survived"][3] = "4"; }, true)),
             Contains("cell 3") && Contains("bsps_survived"));
  CHECK_THAT(merge_error(edited([](Json& j) { j["results"]["bsps_survived"][3] = 2.5; }, true)),
             Contains("cell 3") && Contains("not a value of its type"));
  CHECK_THAT(merge_error(edited([](Json& j) { j["results"]["outcome"][2] = "walking"; }, true)),
             Contains("cell 2") && Contains("another shard"));
  CHECK_THAT(merge_error(edited([](Json& j) { j.erase("cell_checksums"); })), Contains("cell_checksums"));
}

TEST_CASE("a shard's config, axes and shape must be those its config_hash names", "[sweep][shard]") {
  CHECK_THAT(merge_error(edited([](Json& j) { j["config"]["base"]["dt"] = 0.001; })),
             Contains("s1.json") && Contains("config") && Contains("config_hash"));
  CHECK_THAT(merge_error(edited([](Json& j) { j["axes"][0]["values"][0] = 1.0; })),
             Contains("s1.json") && Contains("axes") && Contains("config.axes"));
  // a config edited and hashed again is another sweep's
  CHECK_THAT(merge_error(edited([](Json& j) {
               j["config"]["base"]["dt"] = 0.001;
               j["config_hash"] = fnv1a_hex(j["config"].dump());
             })),
             Contains("differs"));
  // through the command line: exit 2 naming the file
  std::vector<Json> d = edited(flip);
  const std::string a = test::write_temp("cli_s0.json", d[0].dump()), b = test::write_temp("cli_s1.json", d[1].dump());
  const test::Ran r = test::run_reinit("merge -o " + test::temp_dir() + "/cli_merged.json " + a + " " + b);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("cli_s1.json") && Contains("cell 3"));
}

TEST_CASE("no_gait cells say why the model has no steady gait", "[sweep][no_gait]") {
  // a huge ankle gain: the walk to the steady gait falls (a fixed start reaches no gait)
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({"base": {"pushes": [{"force": 10}], "stop": {"duration": 2},
      "snapshot": {"min_strides": 2, "max_strides": 3}},
      "axes": [{"path": "model.joints.p5", "values": [18, 400]}]})"));
  SweepOptions o;
  o.threads = 1;
  const SweepOutcome r = run_sweep(cfg, o);
  const Json map = map_to_json(cfg, r.map);
  for (size_t i = 0; i < 2; ++i) {
    INFO("cell " << i << " " << map["results"]["outcome"][i]);
    CHECK(map["results"]["outcome"][i] == "no_gait");
    CHECK(map["results"]["no_gait_reason"][i].is_string());
  }
  CHECK(map["results"]["no_gait_reason"][0] == "no steady gait within snapshot.max_strides");
  CHECK(map["results"]["no_gait_reason"][1] == "the walk to the steady gait fell or diverged");
  CHECK(map_json_to_csv(map).find(",no_gait_reason\n") != std::string::npos);
  CHECK(shards().full["results"]["no_gait_reason"] == Json::parse("[null, null, null, null, null, null]"));
}

namespace {

// the shard maps as `reinit sweep --shard` writes them: their own cells only
std::vector<Json> compact_docs() {
  std::vector<Json> d;
  for (const Json& s : shards().docs) d.push_back(compact_shard_map(s));
  return d;
}

// compact shard 1 (cells 1, 3, 5) changed by `edit`; reseal: recompute its checksums
std::vector<Json> compact_edited(const std::function<void(Json&)>& edit, bool reseal = false) {
  std::vector<Json> d = compact_docs();
  edit(d[1]);
  if (reseal) d[1]["cell_checksums"] = cell_checksums(d[1]["results"], d[1]["cell_index"].size(), &d[1]["cell_index"]);
  return d;
}

// drop cell 3 (entry 1) from compact shard 1: the index, every column and its checksum
void drop_cell_3(Json& j) {
  j["cell_index"].erase(1);
  for (auto& [key, col] : j["results"].items()) col.erase(1);
  j["cell_checksums"].erase(1);
}

}  // namespace

TEST_CASE("a shard map holds only its own cells and merges to the unsplit map, bit for bit", "[sweep][shard]") {
  const std::vector<Json> d = compact_docs();
  CHECK(d[1]["cell_index"] == Json::array({1, 3, 5}));
  CHECK(d[0]["cell_index"] == Json::array({0, 2, 4}));
  for (const Json& s : d) {
    CHECK(s["cells"] == 6);  // the map's cells; the shard stores 3
    CHECK(s["cell_checksums"].size() == 3);
    for (auto& [key, col] : s["results"].items()) CHECK(col.size() == 3);
  }
  // a cell's checksum is the same in a compact shard and in the whole map
  CHECK(d[1]["cell_checksums"][1] == shards().full["cell_checksums"][3]);
  const Json merged = merge_shards(d, shards().names);
  CHECK(merged["results"] == shards().full["results"]);
  CHECK(merged["cell_checksums"] == shards().full["cell_checksums"]);
  CHECK(!merged.contains("cell_index"));
  // in either order, and a compact shard beside one that holds the whole grid
  CHECK(merge_shards({d[1], d[0]}, {"s1.json", "s0.json"})["results"] == shards().full["results"]);
  CHECK(merge_shards({shards().docs[0], d[1]}, shards().names) == merged);
  // its CSV has a row per own cell
  CHECK(map_json_to_csv(d[1]).find("\n3,") != std::string::npos);
  CHECK(map_json_to_csv(d[1]).find("\n2,") == std::string::npos);
}

TEST_CASE("a compact shard with an edited, missing, duplicated or foreign cell is refused naming it", "[sweep][shard]") {
  CHECK_THAT(merge_error(compact_edited(flip_entry_1)), Contains("s1.json") && Contains("cell 3: checksum"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["results"]["distance"][1] = 1e308; }, true)),
             Contains("cell 3") && Contains("distance 1e+308"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["cell_index"][1] = 2; }, true)),
             Contains("cell 2: listed in cell_index but another shard's"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["cell_index"][1] = 5; })),
             Contains("cell_index[2]: 5 does not follow 5"));  // [1, 5, 5]: cell 5 twice
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["cell_index"] = Json::array({1, 5, 3}); })),
             Contains("cell_index[2]: 3 does not follow 5"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["cell_index"][2] = 99; })),
             Contains("cell_index[2]: 99 is not a cell of the map"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["cell_index"][2] = "5"; })), Contains("cell_index[2]"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["cell_index"] = 7; })), Contains("cell_index: not an array"));
  CHECK_THAT(merge_error(compact_edited(drop_cell_3)), Contains("s1.json") && Contains("cell 3 has no result"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["results"]["outcome"].erase(1); })),
             Contains("results.outcome") && Contains("not an array of 3 cells"));
  CHECK_THAT(merge_error(compact_edited([](Json& j) { j["cell_checksums"].erase(0); })), Contains("cell_checksums"));
}

TEST_CASE("shard files of the demo sweep add up to at most 1.2x the merged map", "[sweep][shard][cli]") {
  // each shard file holds its own cells and a fixed part (config, axes, snapshots: 5.5 kB here);
  // 3 shards of the demo's 1066 cells measured 1.16x (4: 1.19x, 10: 1.50x)
  const std::string cfg = test::source_path("configs/sweep_demo.json");
  const std::vector<std::string> paths = test::run_shards("sweep", cfg, test::temp_dir() + "/demo_shard", 3);
  const std::string merged = test::temp_dir() + "/demo_merged.json";
  std::string args = "merge -o " + merged;
  size_t total = 0;
  for (size_t s = 0; s < paths.size(); ++s) {
    args += " " + paths[s];
    const std::string text = test::read_text(paths[s]);
    total += text.size();
    const Json j = Json::parse(text);
    size_t own = 0;
    for (size_t i = 0; i < 1066; ++i) own += i % 3 == s;
    CHECK(j["cell_index"].size() == own);
    CHECK(j["results"]["outcome"].size() == own);
  }
  REQUIRE(test::run_reinit(args).code == 0);
  const size_t whole = test::read_text(merged).size();
  INFO("shards " << total << " bytes, merged " << whole);
  CHECK(static_cast<double>(total) <= 1.2 * static_cast<double>(whole));
  // and the merged map is the unsplit run's
  const std::string unsplit = test::temp_dir() + "/demo_unsplit.json";
  REQUIRE(test::run_reinit("sweep " + cfg + " -j 2 -o " + unsplit).code == 0);
  const Json a = Json::parse(test::read_text(merged)), b = Json::parse(test::read_text(unsplit));
  CHECK(a["results"] == b["results"]);
  CHECK(a["cell_checksums"] == b["cell_checksums"]);
  CHECK(a["config_hash"] == b["config_hash"]);
}
