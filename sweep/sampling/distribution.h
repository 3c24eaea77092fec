// How one sampled axis (or axis group) of a sweep maps a uniform draw u in (0, 1) to its value:
// by the inverse CDF of its distribution (uniform, normal (optionally truncated), log-uniform),
// or to an index (choice among listed values, a point of a group).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/io/config_io.h"

namespace reinit {

// the kinds of a push process's distributions too (core/model/push_process.h, ProcessDistribution),
// which draws them by other maps (Box-Muller for the normal) and so stays a type of its own
struct AxisDistribution {
  enum Kind { uniform, normal, log_uniform, choice, points } kind = uniform;
  double lo = 0, hi = 0;            // uniform, log_uniform: the interval; normal: the bounds (+-inf: none)
  double mean = 0, sd = 1;          // normal
  std::vector<double> values;       // choice: the values as listed
  size_t count = 0;                 // points: how many
  bool bounded = false;             // normal: bounds given

  // the value for a draw u in (0, 1) (choice: the listed value; points: not a value)
  double value(double u) const;
  // choice, points: the index for a draw u in (0, 1): floor(u count), at most count - 1
  size_t index(double u) const;
  Json to_json() const;  // as the config gives it ({"uniform": [lo, hi]}, ...); points: not one
};

// the standard normal CDF and its inverse (Acklam's rational approximation, relative error
// 1.15e-9, refined by one Halley step on erfc to about 1e-15); p in (0, 1)
double normal_cdf(double z);
double inverse_normal_cdf(double p);

// the distribution an axis entry of a sweep document names (the one of uniform, normal,
// log_uniform, choice it holds); ConfigError naming `where` and the field. has: whether it
// holds one at all (false: the entry gives values or linspace)
bool has_distribution(const Json& entry);
AxisDistribution distribution_from_json(const Json& entry, const std::string& where);

}  // namespace reinit
