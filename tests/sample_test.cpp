// Sampled sweeps' numbers: the counter-based generator and Sobol points against published
// values, the inverse CDFs against their distributions, Wilson's interval against its formula
// and its coverage, and sampled configs (values by seed and index, bad configs by field).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <vector>

#include "core/model/counter_rng.h"
#include "sweep/config/grid.h"
#include "sweep/run/runner.h"
#include "sweep/sampling/binomial.h"
#include "sweep/sampling/distribution.h"
#include "sweep/sampling/sample.h"
#include "sweep/sampling/sobol.h"
#include "tests/sweep_util.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// SplitMix64 as a sequential generator (Vigna's splitmix64.c: x += gamma, then mix)
struct SequentialSplitMix {
  std::uint64_t x;
  std::uint64_t next() { return splitmix64_mix(x += kSplitMixGamma); }
};

// the largest distance between the empirical CDF of v and cdf (Kolmogorov-Smirnov D)
template <class F>
double ks_distance(std::vector<double> v, const F& cdf) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double d = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const double f = cdf(v[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return d;
}

// D above which a sample of n from the distribution is refused at the 0.1 % level
double ks_limit(size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

std::vector<double> draws(const AxisDistribution& d, SampleMethod m, size_t n, int seed = 7) {
  SampleSpec s;
  s.n = static_cast<int>(n);
  s.seed = seed;
  s.method = m;
  SampledAxis a;
  a.dist = d;
  a.entry = 2;
  return draw_values(s, a);
}

AxisDistribution dist(const char* text) { return distribution_from_json(Json::parse(text), "axes[0]"); }

Json sampled_sweep(const std::string& sample, const std::string& axes) {
  return Json::parse(R"({"base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}],
                        "stop": {"duration": 6}}, "sample": )" + sample + R"(, "axes": )" + axes + R"(, "horizon": 3})");
}

}  // namespace

TEST_CASE("SplitMix64 gives the published outputs, and counter draws equal the sequential stream", "[sample]") {
  // Vigna's splitmix64.c from state 0 and from 1234567 (the values quoted with Java's SplittableRandom)
  SequentialSplitMix a{0}, b{1234567};
  CHECK(a.next() == 0xe220a8397b1dcdafull);
  CHECK(a.next() == 0x6e789e6aa1b965f4ull);
  CHECK(a.next() == 0x06c45d188009454full);
  CHECK(b.next() == 6457827717110365317ull);
  CHECK(b.next() == 3203168211198807973ull);
  CHECK(b.next() == 9817491932198370423ull);
  for (std::uint64_t seed : {0ull, 42ull, 2147483647ull})
    for (std::uint64_t stream : {0ull, 3ull}) {
      SequentialSplitMix keys{seed};
      std::uint64_t key = 0;
      for (std::uint64_t s = 0; s <= stream; ++s) key = keys.next();
      SequentialSplitMix draws_of{key};
      for (std::uint64_t i = 0; i < 50; ++i) CHECK(counter_u64(seed, stream, i) == draws_of.next());
    }
  CHECK(unit_open(0) > 0);
  CHECK(unit_open(~0ull) < 1);
  CHECK(unit_open(~0ull) == 1 - 0x1p-53);
}

TEST_CASE("Sobol points equal the published ones of Joe and Kuo's direction numbers", "[sample]") {
  // the first 8 points in dimensions 1-4 (Joe and Kuo's generator; scipy.stats.qmc.Sobol with
  // scramble=False gives the same)
  const double first[8][4] = {{0, 0, 0, 0},           {0.5, 0.5, 0.5, 0.5},       {0.75, 0.25, 0.25, 0.25},
                              {0.25, 0.75, 0.75, 0.75}, {0.375, 0.375, 0.625, 0.875}, {0.875, 0.875, 0.125, 0.375},
                              {0.625, 0.125, 0.875, 0.625}, {0.125, 0.625, 0.375, 0.125}};
  for (int i = 0; i < 8; ++i)
    for (int d = 0; d < 4; ++d) CHECK(sobol_u32(static_cast<std::uint64_t>(i), d) / 4294967296.0 == first[i][d]);
  // deeper points in the highest dimensions: scipy.stats.qmc.Sobol(d=21, scramble=False), x 2^30
  struct Row { std::uint64_t i; int d; std::uint32_t x30; };
  const Row rows[] = {{5, 19, 671088640},   {5, 20, 671088640},   {1000, 0, 235929600},  {1000, 1, 103809024},
                      {1000, 2, 556793856}, {1000, 3, 726663168}, {1000, 13, 412090368}, {1000, 19, 779091968},
                      {1000, 20, 560988160}, {1023, 0, 1048576},  {1023, 1, 808452096},  {1023, 2, 657457152},
                      {1023, 3, 156237824}, {1023, 13, 714080256}, {1023, 19, 342884352}, {1023, 20, 930086912}};
  for (const Row& r : rows) {
    INFO("point " << r.i << ", dimension " << r.d + 1);
    CHECK(sobol_u32(r.i, r.d) >> 2 == r.x30);
  }
}

TEST_CASE("scrambled Sobol points stay a (0, m, 2)-net in dimensions 1 and 2, and depend on the seed", "[sample]") {
  const int m = 8;
  const size_t n = size_t{1} << m;
  for (std::uint64_t seed : {1ull, 99ull}) {
    for (int a = 0; a <= m; ++a) {  // every 2^-a x 2^-(m-a) box holds exactly one of the 2^m points
      std::vector<int> box(n, 0);
      for (size_t i = 0; i < n; ++i) {
        const auto bx = static_cast<size_t>(sobol_unit(i, 0, seed) * static_cast<double>(size_t{1} << a));
        const auto by = static_cast<size_t>(sobol_unit(i, 1, seed) * static_cast<double>(size_t{1} << (m - a)));
        ++box[(bx << (m - a)) | by];
      }
      INFO("seed " << seed << ", boxes 2^-" << a << " x 2^-" << m - a);
      CHECK(std::all_of(box.begin(), box.end(), [](int c) { return c == 1; }));
    }
  }
  CHECK(sobol_unit(3, 0, 1) != sobol_unit(3, 0, 2));
  CHECK(owen_scramble(0, 0) != owen_scramble(0, 1));
}

TEST_CASE("the inverse normal CDF inverts the CDF to rounding and gives the known quantiles", "[sample]") {
  CHECK(inverse_normal_cdf(0.5) == Approx(0.0).margin(1e-15));
  CHECK(inverse_normal_cdf(0.975) == Approx(1.959963984540054).epsilon(1e-14));
  CHECK(inverse_normal_cdf(0.025) == Approx(-1.959963984540054).epsilon(1e-14));
  CHECK(inverse_normal_cdf(normal_cdf(1.0)) == Approx(1.0).epsilon(1e-14));
  for (double p : {1e-300, 1e-12, 1e-5, 0.02, 0.02425, 0.3, 0.7, 0.97575, 0.999, 1 - 1e-10}) {
    INFO("p = " << p);
    const double z = inverse_normal_cdf(p);
    CHECK(normal_cdf(z) == Approx(p).epsilon(p < 1e-100 ? 1e-6 : 1e-12));
  }
}

TEST_CASE("drawn values follow their distributions (KS at 0.1 %, moments), random and Sobol", "[sample]") {
  const size_t n = 20000;
  for (SampleMethod m : {SampleMethod::random, SampleMethod::sobol}) {
    INFO((m == SampleMethod::sobol ? "sobol" : "random"));
    const std::vector<double> u = draws(dist(R"({"uniform": [-2, 6]})"), m, n);
    CHECK(*std::min_element(u.begin(), u.end()) >= -2);
    CHECK(*std::max_element(u.begin(), u.end()) <= 6);
    CHECK(ks_distance(u, [](double x) { return (x + 2) / 8; }) < ks_limit(n));
    const std::vector<double> g = draws(dist(R"({"normal": {"mean": 100, "sd": 15}})"), m, n);
    double mean = 0, var = 0;
    for (double x : g) mean += x / static_cast<double>(n);
    for (double x : g) var += (x - mean) * (x - mean) / static_cast<double>(n - 1);
    CHECK(std::fabs(mean - 100) < 4 * 15 / std::sqrt(static_cast<double>(n)));
    CHECK(std::sqrt(var) == Approx(15).epsilon(0.03));
    CHECK(ks_distance(g, [](double x) { return normal_cdf((x - 100) / 15); }) < ks_limit(n));
    const std::vector<double> t = draws(dist(R"({"normal": {"mean": 0, "sd": 1, "bounds": [0.5, 3]}})"), m, n);
    const double a = normal_cdf(0.5), b = normal_cdf(3);
    CHECK(*std::min_element(t.begin(), t.end()) >= 0.5);
    CHECK(*std::max_element(t.begin(), t.end()) <= 3);
    CHECK(ks_distance(t, [&](double x) { return (normal_cdf(x) - a) / (b - a); }) < ks_limit(n));
    const std::vector<double> l = draws(dist(R"({"log_uniform": [10, 1000]})"), m, n);
    CHECK(ks_distance(l, [](double x) { return std::log(x / 10) / std::log(100.0); }) < ks_limit(n));
    const std::vector<double> c = draws(dist(R"({"choice": [3, -1, 8]})"), m, n);
    for (double v : {3.0, -1.0, 8.0}) {  // each a third, within 4 binomial standard deviations
      const double f = static_cast<double>(std::count(c.begin(), c.end(), v)) / static_cast<double>(n);
      CHECK(std::fabs(f - 1.0 / 3) < 4 * std::sqrt(2.0 / 9 / static_cast<double>(n)));
    }
  }
  // two entries of one random sample are independent: their correlation is within noise
  const std::vector<double> x = draws(dist(R"({"uniform": [0, 1]})"), SampleMethod::random, n, 3);
  SampleSpec s{static_cast<int>(n), 3, SampleMethod::random};
  SampledAxis other;
  other.dist = dist(R"({"uniform": [0, 1]})");
  other.entry = 5;
  const std::vector<double> y = draws(other.dist, SampleMethod::random, n, 4);
  const std::vector<double> z = draw_values(s, other);
  double cxy = 0, cxz = 0;
  for (size_t i = 0; i < n; ++i) cxy += (x[i] - 0.5) * (y[i] - 0.5) * 12 / static_cast<double>(n), cxz += (x[i] - 0.5) * (z[i] - 0.5) * 12 / static_cast<double>(n);
  CHECK(std::fabs(cxy) < 4 / std::sqrt(static_cast<double>(n)));
  CHECK(std::fabs(cxz) < 4 / std::sqrt(static_cast<double>(n)));
}

TEST_CASE("Wilson's interval: known values from the quadratic it solves", "[sample][wilson]") {
  const double z = 1.959963984540054;
  // the ends are the roots p of (p - k/n)^2 = z^2 p (1 - p) / n
  const auto roots = [&](double k, double n) {
    const double ph = k / n, a = 1 + z * z / n, b = -(2 * ph + z * z / n), c = ph * ph;
    const double d = std::sqrt(b * b - 4 * a * c);
    return std::pair<double, double>{(-b - d) / (2 * a), (-b + d) / (2 * a)};
  };
  for (const auto& [k, n] : {std::pair<size_t, size_t>{0, 10}, {5, 10}, {81, 263}, {10, 10}, {1, 1000}}) {
    INFO(k << " of " << n);
    const auto w = wilson_interval(k, n);
    const auto r = roots(static_cast<double>(k), static_cast<double>(n));
    CHECK(w.first == Approx(r.first).margin(1e-12));
    CHECK(w.second == Approx(r.second).margin(1e-12));
  }
  CHECK(wilson_interval(0, 10).first == 0);
  CHECK(wilson_interval(0, 10).second == Approx(0.2775327998628892).epsilon(1e-12));
  CHECK(wilson_interval(5, 10).first == Approx(0.236593090512564).epsilon(1e-12));
  CHECK(wilson_interval(81, 263).second == Approx(0.3662095769828).epsilon(1e-12));
  CHECK(wilson_interval(10, 10).second == 1);
}

TEST_CASE("Wilson's 95 % interval covers the true fraction in about 95 % of repeated samples", "[sample][wilson]") {
  // 4000 synthetic samples of n cells each, every cell walking with probability p
  for (const auto& [p, n] : {std::pair<double, size_t>{0.5, 40}, {0.3, 150}, {0.1, 263}, {0.9, 1000}}) {
    int covered = 0;
    const int trials = 4000;
    for (int t = 0; t < trials; ++t) {
      size_t k = 0;
      for (size_t i = 0; i < n; ++i) k += unit_open(counter_u64(11, static_cast<std::uint64_t>(t), i)) < p;
      const auto ci = wilson_interval(k, n);
      covered += ci.first <= p && p <= ci.second;
    }
    // the exact coverage: the binomial probability of the k whose interval holds p
    double exact = 0;
    for (size_t k = 0; k <= n; ++k) {
      const auto ci = wilson_interval(k, n);
      const double nn = static_cast<double>(n), kk = static_cast<double>(k);
      if (ci.first <= p && p <= ci.second)
        exact += std::exp(std::lgamma(nn + 1) - std::lgamma(kk + 1) - std::lgamma(nn - kk + 1) + kk * std::log(p) +
                          (nn - kk) * std::log1p(-p));
    }
    const double c = static_cast<double>(covered) / trials;
    INFO("p = " << p << ", n = " << n << ": coverage " << c << ", exact " << exact);
    CHECK(exact > 0.94);  // near the nominal 0.95 (Wilson's oscillates around it)
    CHECK(exact < 0.97);
    CHECK(std::fabs(c - exact) < 4 * std::sqrt(exact * (1 - exact) / trials));
  }
}

TEST_CASE("a sampled cell's values depend only on the seed, its index and its entry", "[sample][sweep]") {
  const std::string axes = R"([{"path": "pushes[0].force", "uniform": [0, 150]},
                               {"path": "pushes[0].onset.delay", "normal": {"mean": 0.25, "sd": 0.1, "bounds": [0.02, 0.5]}},
                               {"path": "phi_c_schedule.values[0]", "choice": [-0.1, 0.0]}])";
  for (const char* method : {"random", "sobol"}) {
    INFO(method);
    const std::string m = std::string(R"(", "method": ")") + method + R"("})";
    const SweepConfig a = sweep_from_json(sampled_sweep(R"({"n": 50, "seed": 5)" + m.substr(1), axes));
    const SweepConfig b = sweep_from_json(sampled_sweep(R"({"n": 120, "seed": 5)" + m.substr(1), axes));
    const SweepConfig c = sweep_from_json(sampled_sweep(R"({"n": 50, "seed": 6)" + m.substr(1), axes));
    REQUIRE(a.cells() == 50);
    REQUIRE(b.cells() == 120);
    CHECK(a.shape() == std::vector<size_t>{50});
    for (size_t k = 0; k < 3; ++k) {
      CHECK(std::equal(a.axes[k].values.begin(), a.axes[k].values.end(), b.axes[k].values.begin()));
      CHECK(a.axes[k].values != c.axes[k].values);
    }
    const Scenario sc = a.cell_scenario(17);  // the cell's scenario holds its drawn values
    CHECK(sc.pushes[0].force == a.axes[0].values[17]);
    CHECK(sc.pushes[0].onset.delay == a.axes[1].values[17]);
    CHECK(sc.phi_c_schedule.values[0] == a.axes[2].values[17]);
    CHECK(a.hash != c.hash);
    CHECK(map_axes_of(a.echo)[1]["values"] == Json(a.axes[1].values));  // redrawn from the echo alone
  }
}

TEST_CASE("axis groups: a grid's points are one dimension, a sample draws a point by index", "[sample][sweep]") {
  const Json grid = Json::parse(R"({"base": {"pushes": [{"force": 60, "onset": {"after": "left_bsp", "index": 1, "delay": 0.25}}]},
    "axes": [{"paths": ["pushes[0].force", "pushes[0].duration"], "names": ["force", "duration"], "points": [[40, 0.1], [80, 0.05], [20, 0.2]]},
             {"path": "phi_c_schedule.values[0]", "values": [-0.1, 0.0]}]})");
  const SweepConfig g = sweep_from_json(grid);
  CHECK(g.shape() == std::vector<size_t>{3, 2});
  CHECK(!g.plain_grid());
  const double want[6][3] = {{40, 0.1, -0.1}, {40, 0.1, 0}, {80, 0.05, -0.1}, {80, 0.05, 0}, {20, 0.2, -0.1}, {20, 0.2, 0}};
  for (size_t i = 0; i < 6; ++i) {
    const Scenario sc = g.cell_scenario(i);
    CHECK(sc.pushes[0].force == want[i][0]);
    CHECK(sc.pushes[0].duration == want[i][1]);
    CHECK(sc.phi_c_schedule.values[0] == want[i][2]);
  }
  CHECK(g.echo["axes"][1]["group"] == 0);
  CHECK(g.echo["axes"][1]["name"] == "duration");
  const SweepConfig s = sweep_from_json(sampled_sweep(R"({"n": 300, "seed": 2})",
      R"([{"paths": ["pushes[0].force", "pushes[0].duration"], "points": [[40, 0.1], [80, 0.05], [20, 0.2]]},
          {"path": "phi_c_schedule.values[0]", "uniform": [-0.2, 0.0]}])"));
  int seen[3] = {0, 0, 0};
  for (size_t i = 0; i < s.cells(); ++i) {
    const double f = s.axes[0].values[i], d = s.axes[1].values[i];
    const int p = f == 40 ? 0 : f == 80 ? 1 : 2;
    CHECK(d == want[2 * p][1]);  // the pair stays a pair
    ++seen[p];
  }
  for (int c : seen) CHECK(c > 70);  // each of 3 points about 100 times in 300
}

TEST_CASE("bad sampled configs name the field", "[sample][config]") {
  using Catch::Matchers::Contains;
  const std::string f = R"([{"path": "pushes[0].force", "uniform": [0, 100]}])";
  const struct { const char* name; std::string sample, axes, field; } cases[] = {
      {"unknown method", R"({"n": 5, "method": "halton"})", f, "sample.method"},
      {"n < 1", R"({"n": 0})", f, "sample.n"},
      {"no n", R"({"seed": 3})", f, "sample.n"},
      {"negative seed", R"({"n": 5, "seed": -1})", f, "sample.seed"},
      {"lo >= hi", R"({"n": 5})", R"([{"path": "pushes[0].force", "uniform": [100, 100]}])", "axes[0].uniform"},
      {"log lo <= 0", R"({"n": 5})", R"([{"path": "pushes[0].force", "log_uniform": [0, 100]}])", "axes[0].log_uniform"},
      {"sd <= 0", R"({"n": 5})", R"([{"path": "pushes[0].force", "normal": {"mean": 1, "sd": 0}}])", "axes[0].normal.sd"},
      {"no mean", R"({"n": 5})", R"([{"path": "pushes[0].force", "normal": {"sd": 1}}])", "axes[0].normal.mean"},
      {"empty bounds", R"({"n": 5})", R"([{"path": "pushes[0].force", "normal": {"mean": 0, "sd": 1, "bounds": [50, 60]}}])", "axes[0].normal.bounds"},
      {"normal key", R"({"n": 5})", R"([{"path": "pushes[0].force", "normal": {"mean": 0, "sd": 1, "sigma": 2}}])", "axes[0].normal.sigma"},
      {"empty choice", R"({"n": 5})", R"([{"path": "pushes[0].force", "choice": []}])", "axes[0].choice"},
      {"two distributions", R"({"n": 5})", R"([{"path": "pushes[0].force", "choice": [1], "uniform": [0, 1]}])", "axes[0]"},
      {"grid-only axis", R"({"n": 5})", R"([{"path": "pushes[0].force", "values": [1, 2]}])", "axes[0].values"},
      {"grid-only linspace", R"({"n": 5})", R"([{"path": "pushes[0].force", "uniform": [0, 100]}, {"path": "dt", "linspace": {"start": 1e-4, "stop": 5e-4, "count": 2}}])", "axes[1].linspace"},
      {"no distribution", R"({"n": 5})", R"([{"path": "pushes[0].force"}])", "axes[0]"},
      {"drawn value invalid", R"({"n": 5})", R"([{"path": "pushes[0].duration", "uniform": [-1, 1]}])", "axes[0].uniform"},
      {"points of unequal length", R"({"n": 5})", R"([{"paths": ["pushes[0].force", "pushes[0].duration"], "points": [[1, 0.1], [2]]}])", "axes[0].points[1]"},
      {"points without paths", R"({"n": 5})", R"([{"points": [[1]]}])", "axes[0].paths"},
      {"group with path", R"({"n": 5})", R"([{"path": "dt", "paths": ["pushes[0].force"], "points": [[1]]}])", "axes[0].path"},
      {"group names", R"({"n": 5})", R"([{"paths": ["pushes[0].force"], "names": ["a", "b"], "points": [[1]]}])", "axes[0].names"},
      {"group point invalid", R"({"n": 5})", R"([{"paths": ["pushes[0].duration"], "points": [[0.1], [-2]]}])", "axes[0].points[1]"},
      {"group path twice", R"({"n": 5})", R"([{"paths": ["pushes[0].force", "pushes[0].force"], "points": [[1, 2]]}])", "axes[0].paths[1]"},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    try {
      sweep_from_json(sampled_sweep(c.sample, c.axes));
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK_THAT(e.what(), Contains(c.field));
    }
  }
  try {  // a distribution without a sample
    sweep_from_json(Json::parse(R"({"axes": [{"path": "pushes[0].force", "uniform": [0, 1]}]})"));
    FAIL("accepted");
  } catch (const ConfigError& e) {
    CHECK_THAT(e.what(), Contains("axes[0].uniform") && Contains("sample"));
  }
  Json many = sampled_sweep(R"({"n": 5, "method": "sobol"})", f);
  for (int k = 1; k < 22; ++k) many["axes"].push_back({{"path", "phi_c_schedule.values[" + std::to_string(k) + "]"}, {"uniform", {-0.2, 0.0}}});
  CHECK_THROWS_WITH(sweep_from_json(many), Contains("sample.method") && Contains("21"));
  many["sample"]["method"] = "random";
  CHECK_NOTHROW(sweep_from_json(many));
}

namespace {

// force and phi_c drawn per cell, the onset delay one of three (cells share a prefix per delay)
Json small_sample(int n) {
  return sampled_sweep(R"({"n": )" + std::to_string(n) + R"(, "seed": 3, "method": "random"})",
                       R"([{"path": "pushes[0].force", "uniform": [20, 120]},
                           {"path": "phi_c_schedule.values[0]", "normal": {"mean": -0.1, "sd": 0.1, "bounds": [-0.3, 0.05]}},
                           {"path": "pushes[0].onset.delay", "choice": [0.1, 0.25, 0.4]}])");
}

}  // namespace

TEST_CASE("a sampled map is the same bit for bit on 1 or 2 threads, with or without shared prefixes", "[sample][determinism]") {
  const SweepConfig cfg = sweep_from_json(small_sample(24));
  const auto r = test::run_three_ways(cfg, run_sweep);
  const SweepOutcome &a = r.one, &b = r.two, &c = r.plain;
  CHECK(test::differing_cells(a.map, b.map) == 0);
  CHECK(test::differing_cells(a.map, c.map) == 0);
  CHECK(a.map.run.rk4_steps < c.map.run.rk4_steps);  // three delays: three prefixes shared
  const Json m = map_to_json(cfg, a.map);
  CHECK(m["results"] == map_to_json(cfg, b.map)["results"]);
  // basin stability counts the map's cells, with Wilson's interval
  const Json& bs = m["basin_stability"];
  CHECK(bs["n"] == 24);
  size_t total = 0;
  for (const OutcomeInfo& o : kOutcomes) {
    const size_t k = static_cast<size_t>(std::count(m["results"]["outcome"].begin(), m["results"]["outcome"].end(), Json(o.name)));
    CHECK(bs[o.name]["count"] == k);
    CHECK(bs[o.name]["fraction"].get<double>() == static_cast<double>(k) / 24);
    CHECK(bs[o.name]["ci95"] == Json::array({wilson_interval(k, 24).first, wilson_interval(k, 24).second}));
    total += k;
  }
  CHECK(total == 24);
}

TEST_CASE("sampled shards merge into the unsplit map, a killed sampled sweep resumes to it", "[sample][shard][resume]") {
  namespace fs = std::filesystem;
  const std::string d = test::temp_dir() + "/sampled";
  fs::create_directories(d);
  const std::string cfg = test::write_temp("sampled.json", small_sample(60).dump());
  const auto sh = [](const std::string& args) { return test::run_reinit(args).code; };
  REQUIRE(sh("sweep " + cfg + " -o " + d + "/full.json --csv " + d + "/full.csv -j 2") == 0);
  const std::vector<std::string> s = test::run_shards("sweep", cfg, d + "/s", 3);
  REQUIRE(sh("merge -o " + d + "/merged.json " + s[1] + " " + s[0] + " " + s[2] + " --csv " + d + "/merged.csv") == 0);
  const Json full = read_json_file(d + "/full.json"), merged = read_json_file(d + "/merged.json");
  CHECK(full["results"] == merged["results"]);
  CHECK(full["axes"] == merged["axes"]);
  CHECK(full["basin_stability"] == merged["basin_stability"]);
  CHECK(full["config_hash"] == merged["config_hash"]);
  CHECK(test::read_text(d + "/full.csv") == test::read_text(d + "/merged.csv"));
  CHECK(test::count_lines(d + "/full.csv") == 61);
  // a shard whose drawn values were edited is refused, naming the field
  Json s1 = read_json_file(d + "/s1.json");
  s1["axes"][0]["values"][4] = 99.0;
  const test::Ran bad = test::run_reinit("merge -o " + d + "/m2.json " + d + "/s0.json " +
                                         test::write_temp("s1_edited.json", s1.dump()) + " " + d + "/s2.json");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Matchers::Contains("axes") && Catch::Matchers::Contains("draw"));
  // SIGKILL after a few cells, then the same command again
  const std::string out = d + "/killed.json";
  test::kill_and_resume("sweep", cfg, out, 8);
  const Json resumed = read_json_file(out);
  CHECK(resumed["results"] == full["results"]);
  CHECK(resumed["basin_stability"] == full["basin_stability"]);
  CHECK(resumed["run"]["cells_resumed"].get<size_t>() >= 7);
}
