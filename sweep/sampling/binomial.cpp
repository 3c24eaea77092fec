#include "sweep/sampling/binomial.h"

#include <algorithm>
#include <cmath>

namespace reinit {

double binomial_cdf(size_t k, size_t n, double p) {
  if (k >= n || p <= 0) return 1.0;
  if (p >= 1) return 0.0;
  const double nn = static_cast<double>(n), lp = std::log(p), lq = std::log1p(-p);
  double sum = 0;
  for (size_t i = 0; i <= k; ++i) {
    const double ii = static_cast<double>(i);
    sum += std::exp(std::lgamma(nn + 1) - std::lgamma(ii + 1) - std::lgamma(nn - ii + 1) + ii * lp + (nn - ii) * lq);
  }
  return sum < 1.0 ? sum : 1.0;
}

namespace {
// the p in [0, 1] where f(p) (decreasing in p) crosses `target`, by bisection
template <class F>
double solve_decreasing(const F& f, double target) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

std::pair<double, double> clopper_pearson(size_t k, size_t n, double level) {
  const double tail = (1 - level) / 2;
  // lo: P(X >= k | lo) = tail, i.e. P(X <= k - 1 | lo) = 1 - tail; hi: P(X <= k | hi) = tail
  const double lo = k == 0 ? 0.0 : solve_decreasing([&](double p) { return binomial_cdf(k - 1, n, p); }, 1 - tail);
  const double hi = k == n ? 1.0 : solve_decreasing([&](double p) { return binomial_cdf(k, n, p); }, tail);
  return {lo, hi};
}

std::pair<double, double> wilson_interval(size_t k, size_t n, double z) {
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = p + z2 / (2 * nn), half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  const double d = 1 + z2 / nn;
  // the ends exactly 0 and 1 when k is 0 or n (rounding would leave them a few ulps off)
  return {k == 0 ? 0.0 : std::max(0.0, (centre - half) / d), k == n ? 1.0 : std::min(1.0, (centre + half) / d)};
}

}  // namespace reinit
