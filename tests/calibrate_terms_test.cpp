// Every term of the calibration objective (optimizer/calibrate_eval.cpp, docs/calibration.md)
// recomputed here by hand from the values the evaluation reports: the critical push and the
// phi_c gain (a relative shortfall, squared), the torques (the relative excess of each joint,
// squared, summed), the speed (the distance outside its band relative to the band's middle,
// squared), the successive pushes (the schedule search's objective f mapped to (f - 1) / 3 in
// [0, 1]); each weighted, and the objective their sum. Targets are set so that every term,
// and each of the three joints, is off target: a term dropped or mis-weighted changes a penalty.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "optimizer/calibrate.h"

using namespace reinit;

namespace {

const char* kAllTerms = R"({
  "scenario": {"start": "snapshot", "dt": 0.0005},
  "parameters": [{"name": "cpg_gain_scale", "scale": true, "lower": 0.9, "upper": 1.1, "start": 1.0,
                  "path": "model.joints.p1, model.joints.p2"}],
  "targets": {
    "critical_push": {"weight": 2, "target": 5000, "phases": [0.5], "max": 200, "tolerance": 50, "duration": 0.1},
    "torques": {"weight": 3, "hip": 0.01, "knee": 0.02, "ankle": 0.03, "over": "stride"},
    "speed": {"weight": 1.5, "min": 1.5, "max": 2.5},
    "phi_c_gain": {"weight": 0.5, "target": 10, "phase": 0.5, "lower": -0.3, "upper": 0.1, "count": 2, "max": 200,
                   "tolerance": 50, "duration": 0.1, "probes": 2},
    "successive": {"weight": 0.7, "candidates": 1, "stop": {"duration": 5, "horizon": 3},
                   "optimize": {"mode": "constant", "maxeval": 3, "local_maxeval": 3, "starts": 1, "maxtime": 60}}
  },
  "evaluation": {"summary_duration": 3, "stability": false}
})";

double sq(double v) { return v * v; }

}  // namespace

TEST_CASE("each calibration term is the penalty its formula gives for the values reported", "[calibrate][terms]") {
  const CalibrateConfig c = calibrate_config_from_json(Json::parse(kAllTerms));
  const CandidateEval e = evaluate_candidate(c, {1.0}, true);
  REQUIRE(e.feasible);
  const Json& t = e.terms;
  REQUIRE(t.size() == 5);

  // critical push: weight (1 - survived / target)^2 below the target
  const double crit = t["critical_push"]["value"].get<double>();
  CHECK(crit < 5000);
  CHECK(t["critical_push"]["penalty"].get<double>() == Approx(2 * sq((5000 - crit) / 5000)).epsilon(1e-12));

  // torques: weight times the sum over hip, knee, ankle of ((peak - target) / target)^2 above it
  const Json& tv = t["torques"]["value"];
  double torque = 0;
  for (const auto& [joint, target] : {std::pair{"hip", 0.01}, {"knee", 0.02}, {"ankle", 0.03}}) {
    INFO(joint);
    REQUIRE(tv[joint].get<double>() > target);  // every joint off target
    torque += sq((tv[joint].get<double>() - target) / target);
  }
  CHECK(t["torques"]["penalty"].get<double>() == Approx(3 * torque).epsilon(1e-12));
  // the walking summary's stride peaks are what the term read
  const Json& peaks = e.gait["walking"]["peak_torque_per_weight"];
  for (const char* joint : {"hip", "knee", "ankle"}) CHECK(peaks[joint] == tv[joint]);

  // speed: below the band [1.5, 2.5], relative to its middle 2.0
  const double v = t["speed"]["value"].get<double>();
  REQUIRE(v < 1.5);
  CHECK(v == e.gait["walking"]["speed"].get<double>());
  CHECK(t["speed"]["penalty"].get<double>() == Approx(1.5 * sq((1.5 - v) / 2.0)).epsilon(1e-12));

  // phi_c gain: the best largest push over the grid (or phi_c_normal's) over phi_c_normal's
  // survived push (at least one tolerance step), below the target 10
  const Json& g = t["phi_c_gain"];
  const double normal = g["phi_c_normal"]["survived_N"].is_number() ? g["phi_c_normal"]["survived_N"].get<double>() : 0.0;
  double best = normal;
  for (const Json& p : g["grid"])
    if (p["largest_N"].is_number()) best = std::max(best, p["largest_N"].get<double>());
  CHECK(g["best_N"].get<double>() == best);
  const double gain = best / std::max(normal, 50.0);
  CHECK(g["value"].get<double>() == Approx(gain).epsilon(1e-12));
  REQUIRE(gain < 10);
  CHECK(g["penalty"].get<double>() == Approx(0.5 * sq((10 - gain) / 10)).epsilon(1e-12));

  // successive pushes: the search's objective f, penalty (f - 1) / 3 clamped to [0, 1]
  const double f = t["successive"]["value"].get<double>();
  CHECK(f == t["successive"]["search"]["objective"].get<double>());
  CHECK(t["successive"]["penalty"].get<double>() == Approx(0.7 * std::clamp((f - 1) / 3, 0.0, 1.0)).epsilon(1e-12));

  // the objective: their sum
  double sum = 0;
  for (const char* k : {"critical_push", "torques", "speed", "phi_c_gain", "successive"}) sum += t[k]["penalty"].get<double>();
  CHECK(e.objective == Approx(sum).epsilon(1e-12));
  CHECK(e.objective > 0);
}
