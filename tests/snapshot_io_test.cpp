// A snapshot written to a file and read back starts a run that is bit for bit the run from the
// computed snapshot; a file of another model or dt is refused, naming what differs.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/engine/report.h"
#include "core/engine/simulate.h"
#include "sweep/config/grid.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

std::string written_snapshot(const Scenario& sc, const Snapshot& s, const char* name) {
  Json doc;
  doc["snapshot"] = snapshot_to_json(s, sc.model);
  return test::write_temp(name, doc.dump(2));
}

std::string refusal(const Scenario& sc) {
  try {
    make_snapshot(make_model(sc.model), sc);
  } catch (const ConfigError& e) {
    return e.path() + ": " + e.message();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("a run from a snapshot file equals the run from the computed snapshot, bit for bit", "[snapshot]") {
  Scenario sc;
  sc.stop.duration = 8.0;
  sc.pushes = {test::push_after(OnsetRef::left_bsp, 1, 0.2, 70.0)};
  const Model m = make_model(sc.model);
  const Snapshot s = make_snapshot(m, sc);
  REQUIRE(s.converged);
  Scenario from_file = sc;
  from_file.snapshot.file = written_snapshot(sc, s, "snap.json");
  const Snapshot t = make_snapshot(m, from_file);
  CHECK(t.x == s.x);
  CHECK(t.section == s.section);
  CHECK(t.period == s.period);
  for (int leg = 0; leg < 2; ++leg) {
    CHECK(t.disc.contact[leg] == s.disc.contact[leg]);
    CHECK(t.disc.anchor[leg] == s.disc.anchor[leg]);
    CHECK((t.pending_t1[leg] == s.pending_t1[leg] || (std::isnan(t.pending_t1[leg]) && std::isnan(s.pending_t1[leg]))));
  }
  const RunResult a = simulate(m, sc, &s), b = simulate(m, from_file, &t);
  CHECK(a.outcome == b.outcome);
  CHECK(a.rk4_steps == b.rk4_steps);
  CHECK(a.distance == b.distance);
  REQUIRE(a.bsps.size() == b.bsps.size());
  for (size_t i = 0; i < a.bsps.size(); ++i) {
    CHECK(a.bsps[i].t == b.bsps[i].t);
    CHECK(a.bsps[i].t1 == b.bsps[i].t1);
  }
}

TEST_CASE("a snapshot file of another model or dt, or not a snapshot, is refused by name", "[snapshot]") {
  Scenario sc;
  const Snapshot s = make_snapshot(make_model(sc.model), sc);
  REQUIRE(s.converged);
  const std::string file = written_snapshot(sc, s, "snap_check.json");
  Scenario other = sc;
  other.snapshot.file = file;
  other.model.joints.k_r = 1500.0;
  CHECK(refusal(other) == "snapshot.file: '" + file + "' was made with another model: model.joints.k_r differs");
  Scenario finer = sc;
  finer.snapshot.file = file;
  finer.dt = 2.5e-4;
  CHECK(refusal(finer).rfind("snapshot.file: '" + file + "' was made with dt = 0.0005", 0) == 0);
  Scenario junk = sc;
  junk.snapshot.file = test::write_temp("not_snap.json", R"({"result": {}})");
  CHECK(refusal(junk).rfind("snapshot.file: ", 0) == 0);
  Scenario missing = sc;
  missing.snapshot.file = test::temp_dir() + "/no_such_snapshot.json";
  CHECK(refusal(missing) != "(accepted)");
}

TEST_CASE("a snapshot file's content is in the config hash: a replaced file is another config, a pinned one is checked",
          "[snapshot][hash]") {
  Scenario sc;
  sc.stop.duration = 4.0;
  const Model m = make_model(sc.model);
  const Snapshot s = make_snapshot(m, sc);
  REQUIRE(s.converged);
  const std::string path = written_snapshot(sc, s, "pinned.json");
  const Json doc = read_json_file(path);
  const auto sweep_hash = [&] {
    return sweep_from_json(Json{{"base", {{"start", "snapshot"}, {"snapshot", {{"file", path}}}, {"stop", {{"duration", 4}}}}},
                                {"axes", {{{"path", "stop.duration"}, {"values", {3.0, 4.0}}}}},
                                {"horizon", 2}})
        .hash;
  };
  // read, the config names the file's content; the same content in other whitespace is the same
  Json cfg = {{"start", "snapshot"}, {"snapshot", {{"file", path}}}};
  const Scenario read = scenario_from_json(cfg);
  CHECK(read.snapshot.file_checksum == snapshot_file_checksum(doc));
  CHECK(read.snapshot.file_checksum.size() == 16);
  const std::string h0 = sweep_hash();
  test::write_temp("pinned.json", doc.dump());
  CHECK(sweep_hash() == h0);
  // the file replaced by another snapshot (one more stride of the gait): another config hash,
  // so a journal or shard of the first is refused as another run's
  Json other = doc;
  other["snapshot"]["time"] = other["snapshot"]["time"].get<double>() + 1.0;
  test::write_temp("pinned.json", other.dump(2));
  CHECK(sweep_hash() != h0);
  // a config that pins the first file's checksum: the run refuses the replaced file by name
  cfg["snapshot"]["file_checksum"] = read.snapshot.file_checksum;
  const Scenario pinned = scenario_from_json(cfg);  // read without the file: a pin
  CHECK(pinned.snapshot.file_checksum == read.snapshot.file_checksum);
  CHECK_THAT(refusal(pinned), Catch::Matchers::Contains("snapshot.file_checksum") &&
                                  Catch::Matchers::Contains(snapshot_file_checksum(other)));
  test::write_temp("pinned.json", doc.dump(2));
  CHECK(refusal(pinned) == "(accepted)");
  // a missing file is named when the config is read
  cfg = {{"start", "snapshot"}, {"snapshot", {{"file", path + ".missing"}}}};
  CHECK_THROWS_WITH(scenario_from_json(cfg), Catch::Matchers::Contains("snapshot.file"));
}
