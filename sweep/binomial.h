// The exact (Clopper-Pearson) confidence interval of a binomial rate: a verification's k wrong
// cells out of n checked.
#pragma once

#include <cstddef>
#include <utility>

namespace reinit {

// P(X <= k) for X ~ Binomial(n, p)
double binomial_cdf(size_t k, size_t n, double p);

// the two-sided interval [lo, hi] with coverage at least `level` (0.95) for the rate k / n;
// n > 0, k <= n
std::pair<double, double> clopper_pearson(size_t k, size_t n, double level = 0.95);

}  // namespace reinit
