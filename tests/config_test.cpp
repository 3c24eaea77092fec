// Config loading: every field validated at load with an error that names the path and value.
#include <catch2/catch.hpp>

#include "core/engine/report.h"

using namespace reinit;

namespace {

// the ConfigError message for a scenario document, or "" if it loads
std::string error_of(const char* text) {
  try {
    scenario_from_json(Json::parse(text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("defaults round-trip through JSON", "[config]") {
  const Scenario a;
  const Json j = to_json(a);
  const Scenario b = scenario_from_json(j);
  CHECK(to_json(b) == j);
  CHECK(j["model"]["neural"]["time_scale"].get<double>() == 1.25);
  CHECK(j["model"]["readings"]["inertia"].get<std::string>() == "centre");
}

TEST_CASE("bad configs name the field and the value", "[config]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(error_of(R"({"dt": "fast"})"), Contains("dt") && Contains("expected a number"));
  CHECK_THAT(error_of(R"({"model": {"joints": {"k_rr": 1}}})"),
             Contains("model.joints.k_rr") && Contains("unknown key"));
  CHECK_THAT(error_of(R"({"model": {"body": {"m1": -3}}})"),
             Contains("model.body.m1") && Contains("-3") && Contains("out of range"));
  CHECK_THAT(error_of(R"({"dt": 0.5})"), Contains("dt") && Contains("0.5"));
  CHECK_THAT(error_of(R"({"model": {"readings": {"inertia": "middle"}}})"),
             Contains("model.readings.inertia") && Contains("middle") && Contains("centre"));
  CHECK_THAT(error_of(R"({"pushes": [{"force": 100, "onset": {"after": "leftbsp"}}]})"),
             Contains("pushes[0].onset.after") && Contains("leftbsp"));
  CHECK_THAT(error_of(R"({"pushes": [{"force": 100}], "phi_c_schedule": {"push": 3, "values": [0.1]}})"),
             Contains("phi_c_schedule.push") && Contains("3"));
  CHECK_THAT(error_of(R"({"phi_c_schedule": {"values": [0.1, "x"]}})"),
             Contains("phi_c_schedule.values[1]"));
  CHECK_THAT(error_of(R"({"model": {"neural": {"weights": [{"from": "13", "to": "1", "w": 1}]}}})"),
             Contains("model.neural.weights[0].from") && Contains("13"));
  CHECK_THAT(error_of(R"({"stop": {"horizon": 2.5}})"), Contains("stop.horizon") && Contains("integer"));
  CHECK_THAT(error_of(R"([1, 2])"), Contains("expected an object"));
  CHECK(error_of(R"({"model": {"joints": {"k_r": 1000}}, "dt": 0.0002})").empty());
}

TEST_CASE("readings are switches with the printed reading selectable", "[config][readings]") {
  const Scenario s = scenario_from_json(Json::parse(R"({"model": {"readings": {
      "inertia": "end", "bvp_slow": "time_constant", "weight_direction": "to_from",
      "passive_knee": "printed", "limiter_signs": "printed", "antagonist": "always",
      "posture_damping": "printed", "t_r2_neuron": "u2", "w_7_12": "printed"}}})"));
  const Readings& r = s.model.readings;
  CHECK(r.inertia == Inertia::end);
  CHECK(r.bvp_slow == BvpSlow::time_constant);
  CHECK(r.weight_direction == WeightDirection::to_from);
  CHECK(r.passive_knee == PassiveKnee::printed);
  CHECK(r.limiter_signs == LimiterSigns::printed);
  CHECK(r.antagonist == Antagonist::always);
  CHECK(r.posture_damping == PostureDamping::printed);
  CHECK(r.t_r2_neuron == Tr2Neuron::u2);
  CHECK(r.w_7_12 == W712::printed);
  // each switch changes the compiled model where it should
  const Model a = make_model(ModelParams{}), b = make_model(s.model);
  CHECK(b.P33 > a.P33);                  // inertia about the end
  CHECK(b.rate[0] != a.rate[0]);          // slow variable as a time constant
  CHECK(b.tr2_neuron == 1);                // T_r2 from u2 (u3 is neuron index 2)
  CHECK(a.tr2_neuron == 2);
}

TEST_CASE("a config never chooses where files are written: output.trajectory and output.format are refused",
          "[config]") {
  for (const char* text : {R"({"output": {"trajectory": "/tmp/t.csv"}})", R"({"output": {"format": "json"}})"}) {
    INFO(text);
    try {
      scenario_from_json(Json::parse(text));
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK((e.path() == "output.trajectory" || e.path() == "output.format"));
      CHECK(e.message().find("reinit simulate -t") != std::string::npos);
    }
  }
  // inside a sweep's base the path names the base
  try {
    scenario_from_json(Json::parse(R"({"output": {"trajectory": "../x.csv"}})"), "base");
    FAIL("accepted");
  } catch (const ConfigError& e) {
    CHECK(e.path() == "base.output.trajectory");
  }
  CHECK(scenario_from_json(Json::parse(R"({"output": {"every": 3}})")).output.every == 3);
}
