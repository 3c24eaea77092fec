// reinit merge of critical and mfpt shards checks what it takes, as it does for sweep shards:
// each point's and record's checksum, the config against its hash, and values a search or a
// run can give (an edit that is re-checksummed is still refused), every realisation once.
#include <catch2/catch.hpp>

#include <string>

#include "sweep/config/grid.h"
#include "sweep/random/mfpt.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

namespace {

Json read(const std::string& p) { return Json::parse(test::read_text(p)); }
std::string put(const std::string& name, const Json& j) { return test::write_temp(name, j.dump()); }

// the two shards of a small critical search (3 phases, force to 2 N)
void critical_shards(std::string& s0, std::string& s1) {
  const std::string d = test::temp_dir(), cfg = test::source_path("configs/critical_phase.json");
  s0 = d + "/mc_s0.json", s1 = d + "/mc_s1.json";
  for (int i = 0; i < 2; ++i)
    REQUIRE(test::run_reinit("critical " + cfg + " --set axes[0].linspace.count=3 --set axes[1].tolerance=2 --shard " +
                             std::to_string(i) + "/2 -o " + (i ? s1 : s0) + " -j 1")
                .code == 0);
}

// point p of a curve set to r with its checksum made again: only the value checks can refuse it
Json with_point(Json curve, size_t p, const Json& r) {
  curve["results"][p] = r;
  curve["point_checksums"][p] = fnv1a_hex(Json::array({p, r}).dump());
  return curve;
}

}  // namespace

TEST_CASE("merge: a critical shard's points are checked against their checksums and what a search gives",
          "[merge][critical]") {
  std::string s0, s1;
  critical_shards(s0, s1);
  const std::string out = test::temp_dir() + "/mc_merged.json";
  REQUIRE(test::run_reinit("merge " + s0 + " " + s1 + " -o " + out).code == 0);
  const Json c0 = read(s0);
  const Json r = c0["results"][0];
  REQUIRE(r["status"] == "boundary");
  const double step = c0["critical_axis"]["step"].get<double>();
  struct Case {
    const char* name;
    Json point;
    const char* says;
  };
  Json weird = r, fell = r, runs = r, outcome = r, off = r, above = r;
  weird["status"] = "weird";
  fell["fell"] = -5.0;
  runs["runs"] = -7;
  outcome["outcome"] = "flying";
  off["survived"] = r["survived"].get<double>() + step / 2;  // between lattice values
  above["survived"] = r["fell"].get<double>() + step;        // walking above the fall
  const Case cases[] = {{"status", weird, "status"},       {"fell", fell, "fell"},         {"runs", runs, "runs"},
                        {"outcome", outcome, "outcome"}, {"off lattice", off, "lattice"}, {"order", above, "fell"}};
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string bad = put("mc_bad.json", with_point(c0, 0, c.point));
    const test::Ran m = test::run_reinit("merge " + bad + " " + s1 + " -o " + out + ".x");
    CHECK(m.code == 2);
    CHECK_THAT(m.err, Contains("point 0") && Contains(c.says));
  }
  // an in-range edit without a new checksum
  Json edited = c0;
  edited["results"][0]["survived"] = r["survived"].get<double>() - step;
  const test::Ran m = test::run_reinit("merge " + put("mc_edit.json", edited) + " " + s1 + " -o " + out + ".x");
  CHECK(m.code == 2);
  CHECK_THAT(m.err, Contains("point 0: does not match its checksum"));
  // a config edited under its old hash
  Json cfg = c0;
  cfg["config"]["horizon"] = 3;
  const test::Ran h = test::run_reinit("merge " + put("mc_cfg.json", cfg) + " " + s1 + " -o " + out + ".x");
  CHECK(h.code == 2);
  CHECK_THAT(h.err, Contains("config_hash"));
}

TEST_CASE("merge: an mfpt shard's records are checked, each realisation once, against the config", "[merge][mfpt]") {
  const std::string d = test::temp_dir(), cfg = test::source_path("configs/mfpt_mild.json");
  std::string s[2];
  for (int i = 0; i < 2; ++i) {
    s[i] = d + "/mm_s" + std::to_string(i) + ".json";
    REQUIRE(test::run_reinit("mfpt " + cfg + " --set realisations=24 --shard " + std::to_string(i) + "/2 -o " + s[i] + " -j 1")
                .code == 0);
  }
  const std::string whole = d + "/mm_whole.json", merged = d + "/mm_merged.json";
  REQUIRE(test::run_reinit("mfpt " + cfg + " --set realisations=24 -o " + whole + " -j 1").code == 0);
  REQUIRE(test::run_reinit("merge " + s[0] + " " + s[1] + " -o " + merged).code == 0);
  CHECK(read(merged)["records"] == read(whole)["records"]);
  CHECK(read(merged)["mfpt_steps"] == read(whole)["mfpt_steps"]);

  const Json m0 = read(s[0]);
  const auto refused = [&](const Json& doc, const std::string& says) {
    const test::Ran r = test::run_reinit("merge " + put("mm_bad.json", doc) + " " + s[1] + " -o " + merged + ".x");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(says));
  };
  // values no run gives, re-checksummed
  const auto rechecked = [](Json doc, size_t k, const char* field, const Json& v) {
    doc["records"][k][field] = v;
    doc["record_checksums"][k] = record_checksum(doc["records"][k]);
    return doc;
  };
  refused(rechecked(m0, 0, "steps", 1000), "past max_steps");
  refused(rechecked(m0, 0, "seconds", -1.0), "seconds");
  Json phi = m0;
  phi["records"][0]["phi_c"] = Json::array({100.0});
  phi["record_checksums"][0] = record_checksum(phi["records"][0]);
  refused(phi, "phi_c");
  // an edit without a new checksum
  Json edited = m0;
  edited["records"][0]["steps"] = edited["records"][0]["steps"].get<int>() + 1;
  refused(edited, "does not match its checksum");
  // a record missing
  Json missing = m0;
  missing["records"].erase(missing["records"].size() - 1);
  missing["record_checksums"].erase(missing["record_checksums"].size() - 1);
  refused(missing, "is missing");
  // the config edited under its old hash
  Json conf = m0;
  conf["config"]["scenario"]["push_process"]["max_steps"] = 1;
  refused(conf, "config_hash");
}
