// Kaplan-Meier and the restricted mean on synthetic first-passage times with known answers: a
// constant fall probability q per step gives T geometric on {1, 2, ...} with S(k) = (1 - q)^k,
// mean 1/q and restricted mean E[min(T, K)] = sum_{k<K} (1 - q)^k; the intervals' coverage over
// repeated draws.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "sweep/random/survival_km.h"

using namespace reinit;

namespace {

// n first-passage times of a constant per-step fall probability q, censored at K steps
std::vector<Observation> geometric(std::mt19937_64& rng, int n, double q, int K) {
  std::geometric_distribution<int> fails(q);  // failures before the first success
  std::vector<Observation> obs;
  for (int i = 0; i < n; ++i) {
    const int t = fails(rng) + 1;  // the step in which the walker falls
    obs.push_back(t >= K + 1 ? Observation{static_cast<double>(K), false} : Observation{static_cast<double>(t), true});
  }
  return obs;
}

double rmst_geometric(double q, int K) {
  double s = 0;
  for (int k = 0; k < K; ++k) s += std::pow(1 - q, k);
  return s;
}

}  // namespace

TEST_CASE("Kaplan-Meier of hand-counted data", "[km]") {
  // times 1, 2+, 3, 3, 4+ (+ censored): S(1) = 4/5, S(3) = 4/5 * (1 - 2/3) = 4/15
  const std::vector<KmPoint> c = kaplan_meier({{3, true}, {1, true}, {2, false}, {4, false}, {3, true}});
  REQUIRE(c.size() == 4);
  CHECK(c[0].s == Approx(0.8));
  CHECK(c[1].s == Approx(0.8));
  CHECK(c[2].at_risk == 3);
  CHECK(c[2].s == Approx(4.0 / 15.0));
  // Greenwood at 3: 1/(5*4) + 2/(3*1)
  CHECK(c[2].greenwood == Approx(1.0 / 20 + 2.0 / 3));
  CHECK(survival_at(c, 2.5).s == Approx(0.8));
  CHECK(survival_at(c, 0.5).s == 1.0);
  CHECK(c[2].lo < c[2].s);
  CHECK(c[2].hi > c[2].s);
  // restricted mean to 4: 1*1 + 0.8*2 + 4/15*1
  CHECK(restricted_mean(c, 4.0).estimate == Approx(1 + 1.6 + 4.0 / 15));
}

TEST_CASE("uncensored: the restricted mean to the last time is the sample mean, near 1/q", "[km]") {
  std::mt19937_64 rng(7);
  const double q = 0.2;
  const std::vector<Observation> obs = geometric(rng, 4000, q, 1000000);
  double sum = 0, last = 0;
  for (const Observation& o : obs) {
    REQUIRE(o.event);
    sum += o.time;
    last = std::max(last, o.time);
  }
  const Interval r = restricted_mean(kaplan_meier(obs), last);
  CHECK(r.estimate == Approx(sum / static_cast<double>(obs.size())).epsilon(1e-12));
  CHECK(r.lo < 1 / q);
  CHECK(r.hi > 1 / q);
  // the Greenwood variance reduces to the sample variance / n without censoring (up to (n-1)/n)
  double ss = 0;
  for (const Observation& o : obs) ss += (o.time - r.estimate) * (o.time - r.estimate);
  CHECK(r.se == Approx(std::sqrt(ss / static_cast<double>(obs.size())) / std::sqrt(obs.size())).epsilon(1e-3));
}

TEST_CASE("censored at K: the restricted mean estimates sum_{k<K} (1-q)^k", "[km]") {
  std::mt19937_64 rng(11);
  const double q = 0.1;
  const int K = 8;
  const std::vector<KmPoint> c = kaplan_meier(geometric(rng, 20000, q, K));
  const Interval r = restricted_mean(c, K);
  CHECK(r.estimate == Approx(rmst_geometric(q, K)).epsilon(0.01));
  for (int k = 1; k <= K; ++k) CHECK(survival_at(c, k).s == Approx(std::pow(1 - q, k)).epsilon(0.02));
}

TEST_CASE("95 % intervals cover the truth in about 95 % of repeated draws", "[km]") {
  std::mt19937_64 rng(2024);
  const double q = 0.15;
  const int K = 10, reps = 600, n = 150;
  const double truth = rmst_geometric(q, K), s5 = std::pow(1 - q, 5);
  int rmst_in = 0, band_in = 0;
  for (int r = 0; r < reps; ++r) {
    const std::vector<KmPoint> c = kaplan_meier(geometric(rng, n, q, K));
    const Interval m = restricted_mean(c, K);
    rmst_in += m.lo <= truth && truth <= m.hi;
    const KmPoint p = survival_at(c, 5);
    band_in += p.lo <= s5 && s5 <= p.hi;
  }
  const double cov = static_cast<double>(rmst_in) / reps, bcov = static_cast<double>(band_in) / reps;
  INFO("restricted-mean coverage " << cov << ", band coverage at k = 5 " << bcov);
  // binomial sd of a 95 % coverage over 600 draws: 0.009
  CHECK(cov > 0.92);
  CHECK(cov < 0.98);
  CHECK(bcov > 0.92);
  CHECK(bcov < 0.98);
}
