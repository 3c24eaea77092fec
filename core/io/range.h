// The allowed interval of a numeric config field: what JsonReader checks a number against
// (core/io/config_io.h) and what each field list states beside its unit (core/model/params.h).
#pragma once

#include <cmath>
#include <limits>

namespace reinit {

constexpr double kInf = std::numeric_limits<double>::infinity();

// allowed interval of a numeric field; open ends exclude the bound itself
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
};
inline constexpr Range kPositive{0.0, kInf, true, false};
inline constexpr Range kNonNegative{0.0, kInf, false, false};
inline constexpr Range kAny{};

}  // namespace reinit
