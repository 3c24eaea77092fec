#include "sweep/config/axis_values.h"

#include <algorithm>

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
  // weighted form: round values (-0.1 on -0.4..0.1) come out exact; kept inside the ends
  const double n1 = static_cast<double>(count_ - 1), k = static_cast<double>(i);
  return std::clamp((lo_ * (n1 - k) + hi_ * k) / n1, lo_, hi_);
}

std::vector<double> AxisValues::all() const {
  if (!lin_) return list_;
  std::vector<double> v(count_);
  for (size_t i = 0; i < count_; ++i) v[i] = at(i);
  return v;
}

size_t AxisValues::first_repeat() const {
  const size_t n = size();
  double prev = n ? at(0) : 0.0;
  for (size_t i = 1; i < n; ++i) {
    const double v = at(i);
    if (!(v > prev)) return i;
    prev = v;
  }
  return n;
}

}  // namespace reinit
