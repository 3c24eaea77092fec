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

// another outcome for cell 3
void flip(Json& j) {
  Json& o = j["results"]["outcome"][3];
  o = o == "walking" ? "fell_forward" : "walking";
}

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
