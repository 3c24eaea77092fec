// Confidence intervals of a binomial rate: the exact (Clopper-Pearson) one, for a
// verification's k wrong cells out of n checked, and Wilson's score interval, for a sampled
// map's fraction of cells in each outcome class (basin stability).
#pragma once

#include <cstddef>
#include <utility>

namespace reinit {

// P(X <= k) for X ~ Binomial(n, p)
double binomial_cdf(size_t k, size_t n, double p);

// the two-sided interval [lo, hi] with coverage at least `level` (0.95) for the rate k / n;
// n > 0, k <= n
std::pair<double, double> clopper_pearson(size_t k, size_t n, double level = 0.95);

// Wilson's score interval for k / n at z standard deviations (1.959963984540054: 95 %):
// (p + z^2/2n -+ z sqrt(p (1 - p) / n + z^2 / 4n^2)) / (1 + z^2 / n), p = k / n; n > 0, k <= n
std::pair<double, double> wilson_interval(size_t k, size_t n, double z = 1.959963984540054);

}  // namespace reinit
