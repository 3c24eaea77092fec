// reinit shock (sweep/boundary/shock.h, optimizer/shock_refine.h, docs/perturbations.md): the
// directions, the config's errors by field, the survey against one direction's own search and
// its shards merged, and the physics: along the impulse's direction in velocity space
// (P(x)^-1 e1), the critical jump is the critical short push's impulse through the mass matrix.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <cmath>
#include <filesystem>

#include "core/engine/report.h"
#include "core/engine/simulate.h"
#include "core/engine/trajectory.h"
#include "core/physics/dynamics.h"
#include "optimizer/shock_refine.h"
#include "sweep/boundary/critical_curve.h"
#include "sweep/boundary/critical_run.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

namespace {

const char* kBase = R"({"perturb": [{"onset": {"after": "time", "time": 0.3}}], "stop": {"duration": 12}})";

Json shock_json(const std::string& extra) {
  Json j = Json::parse(R"({"coordinates": ["xd1", "xd2"], "directions": 8,
                           "radius": {"stop": 1.0, "tolerance": 0.01, "probes": 2}, "horizon": 6,
                           "refine": {"best": 0}})");
  j["base"] = Json::parse(kBase);
  j.update(Json::parse(extra.empty() ? "{}" : extra));
  return j;
}

std::string error_of(const Json& j) {
  try {
    shock_from_json(j);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

SweepOptions two_threads() {
  SweepOptions o;
  o.threads = 2;
  return o;
}

// the survey's curve (a shard's with opt sharded), as reinit shock runs it
Json survey(const ShockConfig& cfg, const SweepOptions& opt) {
  const CriticalConfig c = critical_from_json(cfg.critical);
  return curve_to_json(c, run_critical(c, opt));
}

// the report of a whole survey, refined as the config asks
Json report_of(const ShockConfig& cfg, const Json& curve) {
  const Json refined = cfg.spec.refine_best > 0 ? refine_shock(cfg, shock_radii(cfg, curve), two_threads()) : Json(nullptr);
  return shock_report(cfg, curve, refined);
}

// the smallest value of the critical axis that falls, from a critical document's point
double fell_at(const Json& curve) { return curve["results"][0]["fell"].get<double>(); }

}  // namespace

TEST_CASE("shock directions: evenly spaced in 2-D, unit Sobol points on the sphere in more, +-1 on a line",
          "[shock]") {
  const auto two = shock_directions(2, 8, 0);
  REQUIRE(two.size() == 8);
  for (size_t k = 0; k < 8; ++k) {
    CHECK(std::atan2(two[k][1], two[k][0]) == Approx(std::remainder(2 * kPi * static_cast<double>(k) / 8.0, 2 * kPi)).margin(1e-12));
  }
  const auto five = shock_directions(5, 64, 3);
  double mean[5] = {};
  for (const auto& d : five) {
    double n2 = 0;
    for (size_t i = 0; i < 5; ++i) n2 += d[i] * d[i], mean[i] += d[i] / 64.0;
    CHECK(n2 == Approx(1.0));
  }
  for (double m : mean) CHECK(std::fabs(m) < 0.15);  // no side of the sphere favoured
  CHECK(shock_directions(5, 64, 3) == five);        // the same points for the same seed
  CHECK(shock_directions(5, 64, 4) != five);
  CHECK(shock_directions(1, 10, 0) == std::vector<std::vector<double>>{{1.0}, {-1.0}});
}

TEST_CASE("shock configs are refused by field", "[shock][config]") {
  Json no_perturb = shock_json("");
  no_perturb["base"].erase("perturb");
  CHECK_THAT(error_of(no_perturb), Contains("base.perturb"));
  CHECK_THAT(error_of(shock_json(R"({"coordinates": ["xd1", "xd9"]})")), Contains("coordinates[1]") && Contains("xd9"));
  CHECK_THAT(error_of(shock_json(R"({"coordinates": ["xd1", "xd1"]})")), Contains("coordinates[1]") && Contains("twice"));
  CHECK_THAT(error_of(shock_json(R"({"radius": {"stop": 0.1, "tolerance": 0.2}})")), Contains("radius.tolerance"));
  CHECK_THAT(error_of(shock_json(R"({"radius": {"stop": -1}})")), Contains("radius.stop"));
  CHECK_THAT(error_of(shock_json(R"({"directions": [[1, 0], [0, 0]]})")), Contains("directions[1]") && Contains("length 0"));
  CHECK_THAT(error_of(shock_json(R"({"directions": [[1, 0, 0]]})")), Contains("directions[0]"));
  CHECK_THAT(error_of(shock_json(R"({"refine": {"best": -1}})")), Contains("refine.best"));
  CHECK_THAT(error_of(shock_json(R"({"radius_max": 2})")), Contains("radius_max") && Contains("unknown"));
  CHECK(error_of(shock_json(R"({"directions": [[3, 4]]})")).empty());
}

TEST_CASE("a shock survey's radius along each direction is that direction's own search, and shards merge to it",
          "[shock]") {
  const ShockConfig cfg = shock_from_json(shock_json(""));
  const Json whole = report_of(cfg, survey(cfg, two_threads()));
  const Json& dirs = whole["directions"];
  REQUIRE(dirs.size() == 8);
  size_t fell = 0;
  for (size_t k : {0u, 3u, 6u}) {
    INFO("direction " << k);
    const ShockRadius own = radius_along(cfg, cfg.directions[k], two_threads());
    CHECK(own.radius() == dirs[k]["radius"].get<double>());
  }
  for (const Json& d : dirs) fell += !d["fell"].is_null();
  CHECK(fell > 0);
  // the minimum is the smallest radius, its jump the size along its direction
  const Json& m = whole["minimal"];
  for (const Json& d : dirs) CHECK(m["radius"].get<double>() <= d["radius"].get<double>());
  const size_t best = m["index"].get<size_t>();
  CHECK(m["jump"]["xd1"].get<double>() == Approx(m["radius"].get<double>() * cfg.directions[best][0]));
  // two shards of the survey, merged, report the same
  std::vector<Json> shards;
  for (int i = 0; i < 2; ++i) {
    SweepOptions o = two_threads();
    o.shard = Shard{i, 2};
    o.sharded = true;
    shards.push_back(survey(cfg, o));
  }
  const Json merged = merge_curves(shards, {"a.json", "b.json"}, false);
  const Json report = report_of(cfg, merged);
  CHECK(report["directions"] == dirs);
  CHECK(report["minimal"] == m);
}

TEST_CASE("reinit shock: shards, merge and --survey give the unsharded report, and another config's survey is refused",
          "[shock][cli]") {
  const std::string dir = test::temp_dir();
  const std::string cfg = test::write_temp("shock_cli.json", shock_json("").dump());
  const test::Ran whole = test::run_reinit("shock " + cfg + " -o " + dir + "/shock_whole.json -j 2");
  REQUIRE(whole.code == 0);
  CHECK_THAT(whole.err, Contains("minimal fatal shock over 8 directions"));
  for (int i = 0; i < 2; ++i)
    REQUIRE(test::run_reinit("shock " + cfg + " --shard " + std::to_string(i) + "/2 -o " + dir + "/shock_s" +
                             std::to_string(i) + ".json").code == 0);
  REQUIRE(test::run_reinit("merge " + dir + "/shock_s0.json " + dir + "/shock_s1.json -o " + dir + "/shock_merged.json").code == 0);
  const test::Ran rep = test::run_reinit("shock " + cfg + " --survey " + dir + "/shock_merged.json -o " + dir + "/shock_rep.json");
  REQUIRE(rep.code == 0);
  const Json a = read_json_file(dir + "/shock_whole.json"), b = read_json_file(dir + "/shock_rep.json");
  CHECK(a["directions"] == b["directions"]);
  CHECK(a["minimal"] == b["minimal"]);
  const std::string other = test::write_temp("shock_cli_other.json", shock_json(R"({"directions": 9})").dump());
  const test::Ran bad = test::run_reinit("shock " + other + " --survey " + dir + "/shock_merged.json -o " + dir + "/x.json");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.err, Contains("not this config's"));
}

TEST_CASE("shock refinement never reports a radius above the survey's and counts its evaluations", "[shock]") {
  const ShockConfig cfg = shock_from_json(shock_json(R"({"refine": {"best": 1, "maxeval": 6}})"));
  const Json doc = report_of(cfg, survey(cfg, two_threads()));
  REQUIRE(doc["refined"].is_object());
  const Json& start = doc["refined"]["starts"][0];
  CHECK(start["from"]["radius"] == doc["minimal"]["radius"]);
  CHECK(start["refined"]["radius"].get<double>() <= start["from"]["radius"].get<double>());
  CHECK(start["evaluations"].get<int>() == 6);
}

TEST_CASE("along the impulse's direction the critical jump is the critical short push's impulse", "[shock][physics]") {
  const test::SteadyGait& g = test::steady_gait(12.0);
  // the direction of a backward hip impulse in velocity space at the onset: P(x)^-1 (-e1)
  Scenario plain = g.sc;
  plain.stop.duration = 0.3;
  plain.output.every = 1;
  Trajectory traj;
  simulate(g.m, plain, &g.snap, &traj);
  State x = State::Zero();
  for (int i = 0; i < 12; ++i) x[i] = traj.rows.back()[static_cast<size_t>(1 + i)];
  Vec6 e1 = Vec6::Zero();
  e1[0] = -1.0;
  const Vec6 per_ns = mass_matrix(g.m, x).ldlt().solve(e1);  // the jump of one N s
  // configs/shock_impulse_direction.json ships this direction (docs/perturbations.md checks its figures)
  const Json shipped = read_json_file(test::source_path("configs/shock_impulse_direction.json"))["directions"][0];
  for (int i = 0; i < 6; ++i) CHECK(shipped[static_cast<size_t>(i)].get<double>() == Approx(per_ns[i]).epsilon(1e-7));
  Json cfg = shock_json("");
  cfg["coordinates"] = {"xd1", "xd2", "xd3", "xd4", "xd5", "xd6"};
  cfg["directions"] = Json::array({std::vector<double>(per_ns.data(), per_ns.data() + 6)});
  cfg["radius"] = {{"stop", 2.0}, {"tolerance", 0.002}, {"probes", 39}};  // a scan every 0.05: the edge is ragged
  const ShockConfig shock = shock_from_json(cfg);
  const Json doc = report_of(shock, survey(shock, two_threads()));
  REQUIRE(doc["minimal"]["found"].get<bool>());
  const double kick_ns = doc["minimal"]["radius"].get<double>() / per_ns.norm();  // the jump's impulse [N s]
  // the critical push of 1 ms (2 steps), and of the demo's 0.1 s, as impulses
  const auto critical_impulse = [&](double duration, double stop_n) {
    Json c = Json::parse(R"({"axes": [{"path": "pushes[0].force", "critical": true, "probes": 39}], "horizon": 6})");
    c["base"] = Json::parse(R"({"pushes": [{"onset": {"after": "time", "time": 0.3}}], "stop": {"duration": 12}})");
    c["base"]["pushes"][0]["duration"] = duration;
    c["axes"][0]["linspace"] = {{"start", 0.0}, {"stop", stop_n}};
    c["axes"][0]["tolerance"] = stop_n / 500;
    const CriticalConfig cc = critical_from_json(c);
    const Json curve = curve_to_json(cc, run_critical(cc, two_threads()));
    return fell_at(curve) * duration;
  };
  const double short_ns = critical_impulse(1e-3, 20000.0), long_ns = critical_impulse(0.1, 200.0);
  INFO("critical impulse: jump " << kick_ns << " N s, 1 ms push " << short_ns << " N s, 0.1 s push " << long_ns << " N s");
  // measured: 9.794 N s (jump), 9.80 (1 ms push), 9.68 (0.1 s push). The lattices resolve 0.024,
  // 0.04 and 0.4 N s; the 0.1 s push is 1.2 % below: the state moves under it
  CHECK(kick_ns == Approx(short_ns).epsilon(0.01));
  CHECK(long_ns == Approx(kick_ns).epsilon(0.03));
  // the hip's own share: a jump of -0.0184 m/s per N s, an effective mass of 54 kg (m1 = 48 kg)
  CHECK(-1.0 / per_ns[0] == Approx(54.4).epsilon(0.01));
}

TEST_CASE("the shipped shock, basin and policy configs are read by their commands (--dry-run)", "[shock][cli][configs]") {
  size_t n = 0;
  for (const std::string& c : test::example_configs("shock_")) {
    INFO(c);
    CHECK(test::run_reinit("shock " + c + " --dry-run -j 1").code == 0);
    ++n;
  }
  for (const std::string& c : test::example_configs("basin_")) {  // slices and boxes of state jumps
    INFO(c);
    CHECK(test::run_reinit("sweep " + c + " --dry-run -j 1").code == 0);
    ++n;
  }
  const struct {
    const char* prefix;
    const char* command;
  } kinds[] = {{"three_pushes_", "sweep"}, {"critical_", "critical"}, {"eval_", "mfpt"}, {"tune_", "optimize"}};
  for (const auto& k : kinds)
    for (const auto& e : std::filesystem::directory_iterator(test::source_path("configs/policies"))) {
      const std::string name = e.path().filename().string();
      if (name.rfind(k.prefix, 0) != 0) continue;
      INFO(name);
      CHECK(test::run_reinit(std::string(k.command) + " " + e.path().string() + " --dry-run -j 1").code == 0);
      ++n;
    }
  // the policy itself is a scenario's phi_c_policy
  Json policy = read_json_file(test::source_path("configs/policies/linear_strong.json"));
  policy.erase("_comment");
  const Scenario sc = scenario_from_json(Json{{"phi_c_policy", policy}});
  CHECK(sc.phi_c_policy.type == PolicyType::linear);
  CHECK(n >= 10);
}

TEST_CASE("reinit shock killed with SIGKILL resumes from its journal to the uninterrupted report",
          "[shock][cli][journal]") {
  const std::string dir = test::temp_dir();
  const std::string cfg = test::write_temp("shock_resume.json", shock_json(R"({"directions": 12})").dump());
  REQUIRE(test::run_reinit("shock " + cfg + " -o " + dir + "/shock_plain.json -j 1").code == 0);
  test::kill_and_resume("shock", cfg, dir + "/shock_killed.json", 20);
  const Json a = read_json_file(dir + "/shock_plain.json"), b = read_json_file(dir + "/shock_killed.json");
  CHECK(b["survey"]["run"]["cells_resumed"].get<long>() > 0);
  CHECK(a["directions"] == b["directions"]);
  CHECK(a["minimal"] == b["minimal"]);
}
