// The values of one sweep axis in increasing order: a list (sorted), or a linspace from start
// to stop whose ends are exactly start and stop. Counted and indexed without being made, so a
// 10^7-value axis costs nothing until its values are asked for.
#pragma once

#include <cstddef>
#include <vector>

namespace reinit {

class AxisValues {
 public:
  static AxisValues listed(std::vector<double> values);  // sorted here
  static AxisValues linspace(double start, double stop, size_t count);

  size_t size() const { return lin_ ? count_ : list_.size(); }
  double at(size_t i) const;  // the i-th smallest value
  std::vector<double> all() const;
  // the first i > 0 whose value is not above the one before (a value given twice, or a
  // linspace finer than the doubles between its ends); size() when every value increases
  size_t first_repeat() const;

 private:
  bool lin_ = false;
  std::vector<double> list_;
  double start_ = 0, lo_ = 0, hi_ = 0;
  size_t count_ = 0;
};

}  // namespace reinit
