// The NetCDF-4 map format (sweep/store/map_netcdf.h): a map, a compact shard and a sampled map
// read back as the documents they were written from; the streaming merge of NetCDF shards gives
// the map merge_shards gives (over blocks that cut the grid's rows), and refuses what
// merge_shards refuses (an edited cell, a shard missing or given twice, a cell_index edited),
// leaving no file behind; values the format cannot hold are refused before a file is made; a
// device output stays a device. The CLI's --format, convert and mixed-format merges at the end.
#include <catch2/catch.hpp>

#include <netcdf.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sweep/run/runner.h"
#include "sweep/store/map_netcdf.h"
#include "sweep/store/survival_map.h"
#include "tests/test_util.h"

using namespace reinit;
using namespace reinit::test;
using Catch::Matchers::Contains;

namespace {

// 3 x 2 x 5 = 30 cells of short runs (a grid whose rows a small block cuts)
const char* const kThirtyCells = R"({"base": {"pushes": [{"force": 40, "onset": {"after": "left_bsp", "index": 1, "delay": 0.2}}],
      "stop": {"duration": 2.5}},
      "axes": [{"path": "pushes[0].force", "values": [0, 150, 300]}, {"path": "phi_c_schedule.values[0]", "values": [-0.2, 0.1]},
               {"path": "pushes[0].duration", "values": [0.05, 0.1, 0.15, 0.2, 0.25]}],
      "horizon": 2})";

SweepConfig thirty_cells() { return sweep_from_json(Json::parse(kThirtyCells)); }

SweepConfig sampled_cells() {
  return sweep_from_json(Json::parse(R"({"base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
      "stop": {"duration": 2.5}}, "sample": {"n": 12, "seed": 3},
      "axes": [{"path": "pushes[0].force", "uniform": [0, 300]}], "horizon": 2})"));
}

struct Run {
  Json whole;
  std::vector<Json> shards;  // compact, as reinit sweep --shard writes them
};

Run run_map(const SweepConfig& cfg, int n) {
  Run r;
  SweepOptions o;
  o.threads = 1;
  r.whole = map_to_json(cfg, run_sweep(cfg, o).map);
  for (int i = 0; i < n; ++i) {
    o.shard = Shard{i, n};
    o.sharded = true;
    r.shards.push_back(compact_shard_map(map_to_json(cfg, run_sweep(cfg, o).map)));
  }
  return r;
}

const Run& grid_run() {
  static const Run r = run_map(thirty_cells(), 3);
  return r;
}

// the document less what differs between runs (timing, threads)
Json stable(Json d) {
  for (const char* k : {"wall_time_s", "cells_per_s", "peak_rss_mb", "threads"}) d["run"].erase(k);
  return d;
}

std::string path(const std::string& name) { return temp_dir() + "/" + name; }

std::vector<std::string> write_shards(const Run& r, const std::string& stem) {
  std::vector<std::string> paths;
  for (size_t i = 0; i < r.shards.size(); ++i) {
    paths.push_back(path(stem + std::to_string(i) + ".nc"));
    std::filesystem::remove(paths.back());
    write_map_netcdf(paths.back(), r.shards[i]);
  }
  return paths;
}

std::string streaming_error(const std::vector<std::string>& paths, const std::string& out) {
  try {
    merge_map_netcdf_streaming(paths, out, false, 4);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// entry k of variable `var` of a NetCDF file set to x (an edit the checksum must catch)
void edit_entry(const std::string& file, const char* var, size_t k, double x) {
  int id = -1, v = -1;
  REQUIRE(nc_open(file.c_str(), NC_WRITE, &id) == NC_NOERR);
  REQUIRE(nc_inq_varid(id, var, &v) == NC_NOERR);
  REQUIRE(nc_put_var1_double(id, v, &k, &x) == NC_NOERR);
  REQUIRE(nc_close(id) == NC_NOERR);
}

size_t files_in(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST_CASE("a map, a compact shard and a sampled map read back from NetCDF as the documents written", "[netcdf]") {
  const Run& g = grid_run();
  const std::string whole = path("whole.nc");
  write_map_netcdf(whole, g.whole);
  CHECK(is_netcdf_file(whole));
  CHECK(read_map_netcdf(whole).dump() == g.whole.dump());  // every value, in its order
  for (size_t i = 0; i < g.shards.size(); ++i) {
    const std::string p = path("shard" + std::to_string(i) + ".nc");
    write_map_netcdf(p, g.shards[i]);
    CHECK(read_map_netcdf(p).dump() == g.shards[i].dump());
  }
  const Run s = run_map(sampled_cells(), 2);
  for (const Json& d : {s.whole, s.shards[0], s.shards[1]}) {
    const std::string p = path("sampled.nc");
    std::filesystem::remove(p);
    write_map_netcdf(p, d);
    CHECK(read_map_netcdf(p).dump() == d.dump());  // the draws made again from the config
  }
  // a JSON file is not one, and says so
  const std::string text = write_temp("map.json", g.whole.dump());
  CHECK_FALSE(is_netcdf_file(text));
  CHECK(read_result_file(text) == g.whole);
  CHECK_THROWS_WITH(read_map_netcdf(text), Contains("not a NetCDF-4 file"));
}

TEST_CASE("the streaming merge of NetCDF shards gives merge_shards' map, over blocks that cut the grid's rows", "[netcdf]") {
  const Run& g = grid_run();
  const auto paths = write_shards(g, "g");
  std::vector<std::string> names;
  for (const std::string& p : paths) names.push_back(p);
  const Json merged = merge_shards(g.shards, names);
  for (size_t block : {size_t{4}, size_t{7}, size_t{10}, size_t{64}}) {  // within a row, rows of 5, whole
    INFO("block " << block);
    const std::string out = path("merged.nc");
    std::filesystem::remove(out);
    REQUIRE(merge_map_netcdf_streaming(paths, out, false, block));
    const Json back = read_map_netcdf(out);
    CHECK(back.dump() == merged.dump());
    CHECK(stable(back)["results"] == stable(g.whole)["results"]);  // the unsplit run's cells
    CHECK(back["cell_checksums"] == g.whole["cell_checksums"]);
  }
  // a sampled map: basin stability counted as the cells stream
  const Run s = run_map(sampled_cells(), 3);
  const auto sp = write_shards(s, "s");
  const std::string out = path("sampled_merged.nc");
  REQUIRE(merge_map_netcdf_streaming(sp, out, false, 5));
  const Json back = read_map_netcdf(out);
  CHECK(back.dump() == merge_shards(s.shards, sp).dump());
  CHECK(back["basin_stability"] == s.whole["basin_stability"]);
}

TEST_CASE("the streaming merge refuses an edited cell, a missing or repeated shard and an edited cell_index, writing nothing",
          "[netcdf]") {
  const Run& g = grid_run();
  const std::string dir = temp_dir() + "/refuse";
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/merged.nc";
  auto fresh = [&] { return write_shards(g, "refuse/r"); };
  const size_t before = files_in(dir) + 3;  // the three shards written again below
  {
    auto p = fresh();
    edit_entry(p[1], "distance", 2, 1.25);  // shard 1's third cell: cell 7
    CHECK_THAT(streaming_error(p, out), Contains(p[1]) && Contains("cell 7") && Contains("checksum mismatch"));
  }
  {
    auto p = fresh();
    CHECK_THAT(streaming_error({p[0], p[2]}, out), Contains("missing shard(s) 1/3"));
    CHECK_THAT(streaming_error({p[0], p[1], p[1], p[2]}, out), Contains("given twice"));
    edit_entry(p[2], "cell_index", 1, 6);  // cell 5 listed as cell 6 (shard 0's)
    CHECK_THAT(streaming_error(p, out), Contains(p[2]) && Contains("cell_index[1]"));
  }
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(files_in(dir) == before);  // no temp file left beside the output
}

TEST_CASE("values the NetCDF format cannot hold are refused before a file is made, and a device output stays a device", "[netcdf]") {
  const Run& g = grid_run();
  const std::string p = path("refused.nc");
  Json bad = g.whole;
  bad["results"]["distance"][3] = 2;  // an integer where a map writes a real
  CHECK_THROWS_WITH(write_map_netcdf(p, bad), Contains("results.distance[3]") && Contains("not a real number"));
  bad = g.whole;
  bad["results"]["extra"] = bad["results"]["distance"];
  CHECK_THROWS_WITH(write_map_netcdf(p, bad), Contains("results.extra"));
  bad = g.whole;
  bad["cell_checksums"][0] = "12";
  CHECK_THROWS_WITH(write_map_netcdf(p, bad), Contains("cell_checksums[0]"));
  CHECK_FALSE(std::filesystem::exists(p));
  const std::string dev = private_device("null_nc", 1, 3);
  if (dev.empty()) {
    skip_visibly("not root: no private device to write to");
    return;
  }
  write_map_netcdf(dev, g.whole);  // made aside, copied in place
  CHECK(is_char_device(dev));
}

TEST_CASE("reinit sweep --format, convert and merges across formats give the same map", "[netcdf][cli]") {
  const std::string cfg = write_temp("nc_sweep.json", kThirtyCells);
  const std::string d = temp_dir();
  REQUIRE(run_reinit("sweep " + cfg + " -o " + d + "/cli.json -j 2").code == 0);
  REQUIRE(run_reinit("sweep " + cfg + " -o " + d + "/cli_map --format netcdf -j 2").code == 0);
  CHECK(is_netcdf_file(d + "/cli_map"));
  REQUIRE(run_reinit("convert " + d + "/cli_map -o " + d + "/cli_back.json").code == 0);
  const Json a = read_json_file(d + "/cli.json", kMaxMapBytes), b = read_json_file(d + "/cli_back.json", kMaxMapBytes);
  CHECK(stable(a).dump() == stable(b).dump());
  std::string nc, js;
  for (int i = 0; i < 2; ++i) {
    const std::string s = std::to_string(i);
    REQUIRE(run_reinit("sweep " + cfg + " --shard " + s + "/2 -o " + d + "/cs" + s + ".nc -j 1").code == 0);
    REQUIRE(run_reinit("sweep " + cfg + " --shard " + s + "/2 -o " + d + "/cs" + s + ".json -j 1").code == 0);
    nc += " " + d + "/cs" + s + ".nc";
    js += " " + d + "/cs" + s + ".json";
  }
  REQUIRE(run_reinit("merge" + nc + " -o " + d + "/cm.nc").code == 0);
  REQUIRE(run_reinit("merge" + js + " -o " + d + "/cm.json").code == 0);
  REQUIRE(run_reinit("merge " + d + "/cs0.nc " + d + "/cs1.json -o " + d + "/cmix.json").code == 0);
  const Json merged = stable(read_json_file(d + "/cm.json", kMaxMapBytes));
  CHECK(stable(read_map_netcdf(d + "/cm.nc")).dump() == merged.dump());
  CHECK(stable(read_json_file(d + "/cmix.json", kMaxMapBytes)).dump() == merged.dump());
  CHECK(merged["results"] == stable(a)["results"]);
  const Ran bad = run_reinit("sweep " + cfg + " -o " + d + "/x.json --format hdf");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Contains("--format") && Contains("'hdf'"));
}
