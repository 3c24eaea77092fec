#include "sweep/config/axis_values.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace reinit {

AxisValues AxisValues::listed(std::vector<double> values) {
  AxisValues a;
  std::sort(values.begin(), values.end());
  a.list_ = std::move(values);
  return a;
}

AxisValues AxisValues::linspace(double start, double stop, size_t count) {
  AxisValues a;
  a.lin_ = true;
  a.start_ = start;
  a.lo_ = std::min(start, stop);
  a.hi_ = std::max(start, stop);
  a.count_ = count;
  return a;
}

double AxisValues::at(size_t i) const {
  if (!lin_) return list_[i];
  if (count_ == 1) return start_;
  if (i == 0) return lo_;
  if (i + 1 == count_) return hi_;  // exact: hi (n-1) / (n-1) can round one ulp past it
  // the grid value as the shortest decimal within a double's rounding of the exact value
  // lo + (hi - lo) i / (n - 1): -0.38 on -0.4..0.1 in 26 values, not -0.38000000000000006. The
  // cells run with this double and the map writes it, so the two stay the same bits
  const long double n1 = static_cast<long double>(count_ - 1), k = static_cast<long double>(i);
  const long double exact = (static_cast<long double>(lo_) * (n1 - k) + static_cast<long double>(hi_) * k) / n1;
  const long double tol = static_cast<long double>(DBL_EPSILON) * std::max(std::fabs(lo_), std::fabs(hi_));
  for (int p = 1; p <= 17; ++p) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*Lg", p, exact);
    const double d = std::strtod(buf, nullptr);
    if (std::fabs(static_cast<long double>(d) - exact) <= tol && d >= lo_ && d <= hi_) return d;
  }
  return std::clamp(static_cast<double>(exact), lo_, hi_);
}

std::vector<double> AxisValues::all() const {
  if (!lin_) return list_;
  std::vector<double> v(count_);
  for (size_t i = 0; i < count_; ++i) v[i] = at(i);
  return v;
}

size_t AxisValues::first_repeat() const {
  const size_t n = size();
  // a linspace whose step exceeds twice the snapping tolerance of at() increases throughout
  // (each value lies within the tolerance of the exact one): no need to make 10^7 values
  if (lin_ && count_ > 1) {
    const double step = (hi_ - lo_) / static_cast<double>(count_ - 1);
    if (step > 4 * DBL_EPSILON * std::max(std::fabs(lo_), std::fabs(hi_))) return n;
  }
  double prev = n ? at(0) : 0.0;
  for (size_t i = 1; i < n; ++i) {
    const double v = at(i);
    if (!(v > prev)) return i;
    prev = v;
  }
  return n;
}

}  // namespace reinit
