// reinit calibrate: bad configs name their field; a tiny calibration moves toward a target it can
// reach; an interrupted run resumed from its journal gives the uninterrupted result; 1 and 2
// threads agree; a lost gait is an infeasible candidate, not a crash.
#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include <omp.h>

#include "optimizer/calibrate.h"
#include "sweep/config/grid.h"
#include "sweep/store/journal.h"
#include "tests/test_util.h"

using namespace reinit;
using test::Ran;
using test::temp_dir;
using test::write_temp;

namespace {

// one parameter (a common scale of the CPG torque gains p1..p6) and one cheap target (a walking
// speed above the default gait's 0.82 m/s, which larger gains give); no stability, a short
// summary run
const char* kTiny = R"({
  "scenario": {"start": "snapshot", "dt": 0.0005, "snapshot": {"continuation": true, "ramp_time": 4}},
  "parameters": [{"name": "cpg_gain_scale", "scale": true, "lower": 1.0, "upper": 1.6, "start": 1.0,
                  "path": "model.joints.p1, model.joints.p2, model.joints.p3, model.joints.p4, model.joints.p5, model.joints.p6"}],
  "targets": {"critical_push": {"weight": 0}, "torques": {"weight": 0}, "phi_c_gain": {"weight": 0},
              "successive": {"weight": 0}, "speed": {"weight": 1, "min": 0.9, "max": 1.2}},
  "search": {"local_maxeval": 8, "starts": 2, "local_step": 0.25},
  "evaluation": {"summary_duration": 3, "stability": false}
})";

CalibrateConfig tiny() { return calibrate_config_from_json(Json::parse(kTiny)); }

// a calibration of c journalled at `journal` (made afresh) and stopped after `evaluations`
void stopped_after(const CalibrateConfig& c, const std::string& journal, size_t evaluations) {
  std::filesystem::remove(journal);
  std::atomic<bool> stop{false};
  CalibrateOptions first;
  first.journal = journal;
  first.interrupt = &stop;
  first.on_evaluation = [&stop, evaluations](size_t done, size_t) {
    if (done >= evaluations) stop = true;
  };
  REQUIRE(run_calibrate(c, first).interrupted);
}

// the document without what depends on the run (wall time, cache hits)
Json stable_part(Json j) {
  j.erase("run");
  return j;
}

Json config_with(const char* pointer, const Json& value) {
  Json j = Json::parse(kTiny);
  j[Json::json_pointer(pointer)] = value;
  return j;
}

}  // namespace

TEST_CASE("calibrate: bad configs are refused naming the field", "[calibrate]") {
  const auto refused = [](const Json& j, const std::string& field) {
    INFO(j.dump());
    try {
      calibrate_config_from_json(j);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK(e.path() == field);
    }
  };
  refused(config_with("/parameters/0/path", "model.joints.nope"), "parameters[0].path");
  refused(config_with("/parameters/0/path", "dt"), "parameters[0].path");
  refused(config_with("/parameters/0/path", "model.joints.k_r,,model.joints.b_r"), "parameters[0].path");
  refused(config_with("/parameters/0/upper", 0.9), "parameters[0].upper");
  refused(config_with("/parameters/0/start", 2.0), "parameters[0].start");
  refused(config_with("/parameters/0/lower", -1.0), "parameters[0].lower");  // a scale must be > 0
  refused(config_with("/parameters/0/bogus", 1.0), "parameters[0].bogus");
  refused(config_with("/parameters", Json::array()), "parameters");
  refused(config_with("/targets/speed/weight", -1.0), "targets.speed.weight");
  refused(config_with("/targets/speed/weight", 0.0), "targets");
  refused(config_with("/targets/speed/max", 0.5), "targets.speed.max");
  refused(config_with("/targets/critical_push/phases", Json::array()), "targets.critical_push.phases");
  refused(config_with("/targets/phi_c_gain/upper", -0.5), "targets.phi_c_gain.upper");
  Json no_pushes = Json::parse(kTiny);
  no_pushes["targets"]["successive"] = {{"weight", 1}, {"pushes", Json::array()}};
  refused(no_pushes, "targets.successive.pushes");
  refused(config_with("/search/local_algorithm", "LD_MMA"), "search.local_algorithm");
  refused(config_with("/scenario/dt", 1.0), "scenario.dt");
  Json twice = Json::parse(kTiny);
  twice["parameters"].push_back(twice["parameters"][0]);
  refused(twice, "parameters[1].path");
  Json negative = Json::parse(kTiny);
  negative["parameters"][0] = {{"path", "model.joints.k_r"}, {"lower", -5.0}, {"upper", 2000}};
  refused(negative, "parameters[0].lower");  // k_r refuses -5
  // through the command: exit 2, the field and the value in the message
  const std::string bad = write_temp("calibrate_bad.json", config_with("/parameters/0/upper", 0.9).dump());
  const Ran r = test::run_reinit("calibrate " + bad + " -o " + temp_dir() + "/never.json");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Matchers::Contains("parameters[0].upper") && Catch::Matchers::Contains("0.9"));
  CHECK(!std::filesystem::exists(temp_dir() + "/never.json"));
}

TEST_CASE("calibrate: a scale parameter sets every field it names", "[calibrate]") {
  Json j = Json::parse(kTiny);
  j["parameters"][0] = {{"path", "model.joints.p1, model.joints.p3"}, {"scale", true}, {"lower", 0.5}, {"upper", 2}};
  const CalibrateConfig c = calibrate_config_from_json(j);
  CHECK(c.parameters[0].start == 1.0);
  const Scenario sc = candidate_scenario(c, {1.5});
  CHECK(sc.model.joints.p1 == 1.5 * ModelParams{}.joints.p1);
  CHECK(sc.model.joints.p3 == 1.5 * ModelParams{}.joints.p3);
  CHECK(sc.model.joints.p2 == ModelParams{}.joints.p2);
}

TEST_CASE("calibrate: a lost gait is an infeasible candidate", "[calibrate]") {
  Json j = Json::parse(kTiny);
  j["parameters"][0] = {{"path", "model.joints.k_r"}, {"lower", 100}, {"upper", 2000}};
  j["evaluation"]["stability"] = true;
  j["scenario"]["snapshot"]["ramp_time"] = 10;
  const CalibrateConfig c = calibrate_config_from_json(j);
  const CandidateEval none = evaluate_candidate(c, {200.0}, false);  // no gait at all
  CHECK(!none.feasible);
  CHECK(none.objective == c.evaluation.infeasible);
  CHECK_THAT(none.lost, Catch::Matchers::StartsWith("no gait"));
  // k_r = 400: the fixed-step walker walks (its snapshot converges), but the located stride map
  // has no stable period-1 gait there (docs/stability.md)
  const CandidateEval unstable = evaluate_candidate(c, {400.0}, false);
  CHECK(unstable.gait["snapshot"]["converged"] == true);
  CHECK(unstable.gait["walking"]["outcome"] == "walking");
  CHECK(!unstable.feasible);
  CHECK(unstable.objective == c.evaluation.infeasible);
  CHECK_THAT(unstable.lost, Catch::Matchers::StartsWith("period-1 gait lost"));
}

TEST_CASE("calibrate: a tiny calibration moves toward its target, and resumes to the same result", "[calibrate]") {
  const CalibrateConfig c = tiny();
  const CandidateEval start = evaluate_candidate(c, {1.0}, false);
  REQUIRE(start.feasible);
  const double v0 = start.terms["speed"]["value"].get<double>();
  REQUIRE(v0 < 0.9);  // the target is not met at the start
  const std::string journal = temp_dir() + "/calibrate_tiny.journal";
  std::filesystem::remove(journal);
  CalibrateOptions o;
  o.journal = journal;
  const CalibrateOutput full = run_calibrate(c, o);
  REQUIRE(!full.interrupted);
  const Json& best = full.json["result"];
  CHECK(best["feasible"] == true);
  CHECK(best["objective"].get<double>() < start.objective);
  CHECK(best["terms"]["speed"]["value"].get<double>() > v0);
  CHECK(full.json["start_point"]["eval"]["objective"].get<double>() == start.objective);
  CHECK(full.preset.model.joints.p1 == full.json["x"][0].get<double>() * ModelParams{}.joints.p1);
  // interrupted after 5 evaluations, then run again from its journal
  const std::string j2 = temp_dir() + "/calibrate_resumed.journal";
  stopped_after(c, j2, 5);
  CalibrateOptions again;
  again.journal = j2;
  const CalibrateOutput resumed = run_calibrate(c, again);
  CHECK(resumed.replayed >= 5);
  CHECK(stable_part(resumed.json) == stable_part(full.json));
  // a journal of another config is refused
  CalibrateConfig other = c;
  other.parameters[0].upper = 1.3;
  CHECK_THROWS_AS(run_calibrate(other, again), ConfigError);
}

TEST_CASE("calibrate: 1 and 2 threads give the same calibration", "[calibrate]") {
  const CalibrateConfig c = tiny();
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const Json one = run_calibrate(c, {}).json;
  omp_set_num_threads(2);
  const Json two = run_calibrate(c, {}).json;
  omp_set_num_threads(before);
  CHECK(stable_part(one) == stable_part(two));
}

TEST_CASE("calibrate: the command writes the calibration and a scenario that loads", "[calibrate][cli]") {
  const std::string cfg = write_temp("calibrate_tiny.json", kTiny);
  const std::string out = temp_dir() + "/calibrated.json", preset = temp_dir() + "/calibrated_scenario.json";
  const Ran r = test::run_reinit("calibrate " + cfg + " -o " + out + " --scenario " + preset + " --threads 2");
  REQUIRE(r.code == 0);
  const Json doc = read_json_file(out);
  CHECK(doc["format"] == "reinit-calibration");
  CHECK(doc["parameters"][0]["name"] == "cpg_gain_scale");
  CHECK(doc["result"]["terms"].contains("speed"));
  CHECK(!std::filesystem::exists(out + ".journal"));
  const Scenario sc = scenario_from_json(read_json_file(preset));
  CHECK(sc.model.joints.p6 == doc["x"][0].get<double>() * ModelParams{}.joints.p6);
  CHECK(to_json(sc) == doc["scenario"]);
  const Ran dry = test::run_reinit("calibrate " + cfg + " --dry-run");
  CHECK(dry.code == 0);
  CHECK_THAT(dry.out, Catch::Matchers::Contains("at most 16 evaluations"));
}

TEST_CASE("the example calibrate configs load", "[calibrate][configs]") {
  const std::vector<std::string> configs = test::example_configs("calibrate_");
  for (const std::string& path : configs) {
    INFO(path);
    CHECK_NOTHROW(calibrate_config_from_json(read_json_file(path)));
  }
  CHECK(configs.size() >= 1);
}

TEST_CASE("calibrate: an edited journal line is refused, re-checksummed or not", "[calibrate][journal]") {
  using Catch::Matchers::Contains;
  const CalibrateConfig c = tiny();
  const std::string journal = temp_dir() + "/calibrate_edit.journal";
  stopped_after(c, journal, 2);
  const std::string text = test::read_text(journal);
  const size_t nl = text.find('\n');
  const std::string head = text.substr(0, nl + 1);
  Json e = Json::parse(text.substr(nl + 1, text.find('\n', nl + 1) - nl - 1));
  e.erase("c");
  const auto resume_with = [&](const std::string& line) {
    std::ofstream(journal, std::ios::trunc) << head << line;
    CalibrateOptions again;
    again.journal = journal;
    return run_calibrate(c, again);
  };
  const double f = e["eval"]["objective"].get<double>();
  Json edited = e;
  edited["eval"]["objective"] = f + 0.01;
  Json with_old = edited;
  with_old["c"] = fnv1a_hex(e.dump());
  CHECK_THROWS_WITH(resume_with(with_old.dump() + "\n"), Contains("checksum mismatch"));
  // values no evaluation gives, re-checksummed: an objective off its terms' sum, a negative one,
  // parameters that are not the point's
  Json neg = e, off = e, moved = e;
  neg["eval"]["objective"] = -100.0;
  off["eval"]["objective"] = f + 0.01;
  moved["x"][0] = moved["x"][0].get<double>() + 0.01;
  for (const Json& bad : {neg, off, moved}) CHECK_THROWS_WITH(resume_with(journal_io::checked_line(bad)), Contains("line 2:"));
  // the line as written resumes
  CHECK(resume_with(journal_io::checked_line(e)).replayed >= 1);
}
