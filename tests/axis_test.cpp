// Sweep axes: values in increasing order, each once; linspace ends exactly start and stop;
// an axis counted without being made; a probe of a sweep holds the full sweep's values.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "sweep/config/axis_values.h"
#include "sweep/config/grid.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

namespace {

Json one_axis(const std::string& axis) {
  return Json::parse(R"({"base": {"pushes": [{"force": 10}], "stop": {"duration": 2}}, "axes": [)" + axis + "]}");
}

std::string error_of(const Json& j) {
  try {
    sweep_from_json(j);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("linspace ends are exactly start and stop", "[sweep][axis]") {
  // (stop (n-1)) / (n-1) is one ulp past stop for these counts: the last value was past stop
  for (size_t n : {4, 7, 13, 25, 42, 58}) {
    INFO(n);
    const AxisValues a = AxisValues::linspace(-0.1, 0.4, n);
    CHECK(a.at(0) == -0.1);
    CHECK(a.at(n - 1) == 0.4);
    for (size_t i = 1; i < n; ++i) CHECK(a.at(i) > a.at(i - 1));
    const AxisValues d = AxisValues::linspace(0.4, -0.1, n);  // descending: the same values, sorted
    CHECK(d.all() == a.all());
  }
  CHECK(AxisValues::linspace(-0.4, 0.1, 26).at(15) == -0.1);  // round values come out exact
  CHECK(AxisValues::linspace(3.0, 1.0, 1).at(0) == 3.0);
  // a stop at its field's bound (phi_c up to pi/2) was refused as out of range
  const SweepConfig s = sweep_from_json(one_axis(
      R"({"path": "phi_c_schedule.values[0]", "linspace": {"start": 0, "stop": 1.5707963267948966, "count": 14}})"));
  CHECK(s.axes[0].values.back() == kPi / 2);
}

TEST_CASE("axis values are sorted, and a value twice is an error naming the axis", "[sweep][axis]") {
  const SweepConfig s = sweep_from_json(one_axis(R"({"path": "pushes[0].force", "values": [50, -20, 0, 10]})"));
  CHECK(s.axes[0].values == std::vector<double>{-20, 0, 10, 50});
  CHECK(s.echo["axes"][0]["values"] == Json::parse("[-20.0, 0.0, 10.0, 50.0]"));
  const SweepConfig l = sweep_from_json(one_axis(R"({"path": "pushes[0].force", "linspace": {"start": 100, "stop": 0, "count": 3}})"));
  CHECK(l.axes[0].values == std::vector<double>{0, 50, 100});
  CHECK_THAT(error_of(one_axis(R"({"path": "pushes[0].force", "values": [10, 0, 10]})")),
             Contains("axes[0].values") && Contains("value 10 is given twice"));
  CHECK_THAT(error_of(one_axis(R"({"path": "pushes[0].force", "linspace": {"start": 5, "stop": 5, "count": 3}})")),
             Contains("axes[0].linspace") && Contains("twice"));
  // a bad value is named by its place in the document, not in the sorted list
  CHECK_THAT(error_of(one_axis(R"({"path": "pushes[0].duration", "values": [0.2, 0.1, -1]})")),
             Contains("axes[0].values[2]") && Contains("-1"));
  // the sweep's horizon is an integer in range (2^64 - 1 was cast to -1: no horizon)
  Json big = one_axis(R"({"path": "pushes[0].force", "values": [0]})");
  big["horizon"] = Json::parse("18446744073709551615");
  CHECK_THAT(error_of(big), Contains("horizon") && Contains("out of range"));
  // the map's axes, as the map and the plots read them, increase
  const std::string cfg = test::write_temp("sorted_axes.json", one_axis(R"({"path": "pushes[0].force", "values": [20, 0]})").dump());
  const std::string map = test::temp_dir() + "/sorted_axes_map.json";
  REQUIRE(test::run_reinit("sweep " + cfg + " -o " + map).code == 0);
  CHECK(read_json_file(map)["axes"][0]["values"] == Json::parse("[0.0, 20.0]"));
}

TEST_CASE("an axis is counted without being made, a probe holds the sweep's own values", "[sweep][axis]") {
  const Json big = Json::parse(R"({"base": {"pushes": [{"force": 10}], "stop": {"duration": 2}}, "axes": [
      {"path": "pushes[0].force", "linspace": {"start": 0, "stop": 100, "count": 10000000}},
      {"path": "phi_c_schedule.values[0]", "values": [0.1, -0.3, -0.1]}]})");
  CHECK(sweep_shape(big) == std::vector<size_t>{10000000, 3});
  const std::vector<std::vector<size_t>> keep = {{0, 4999999, 9999999}, {2, 0}};
  const SweepConfig probe = sweep_from_json(big, &keep);
  CHECK(probe.axes[0].values == std::vector<double>{0, AxisValues::linspace(0, 100, 10000000).at(4999999), 100});
  CHECK(probe.axes[1].values == std::vector<double>{0.1, -0.3});
  // the probe's values are the full sweep's at those indices
  Json small = big;
  small["axes"][0]["linspace"]["count"] = 7;
  const SweepConfig full = sweep_from_json(small);
  const std::vector<std::vector<size_t>> k2 = {{6, 3}, {1}};
  const SweepConfig p2 = sweep_from_json(small, &k2);
  CHECK(p2.axes[0].values == std::vector<double>{full.axes[0].values[6], full.axes[0].values[3]});
  CHECK(p2.axes[1].values == std::vector<double>{full.axes[1].values[1]});
}
