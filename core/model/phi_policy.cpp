#include "core/model/phi_policy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/io/error.h"

namespace reinit {

namespace {

// the cell of a grid axis holding x (clamped to its ends) and the weight of the upper node
void bracket(const std::vector<double>& axis, double x, size_t& i, double& w) {
  if (axis.size() < 2 || x <= axis.front()) {
    i = 0, w = 0.0;
    return;
  }
  if (x >= axis.back()) {
    i = axis.size() - 2, w = 1.0;
    return;
  }
  i = static_cast<size_t>(std::upper_bound(axis.begin(), axis.end(), x) - axis.begin()) - 1;
  w = (x - axis[i]) / (axis[i + 1] - axis[i]);
}

void check_axis(const std::vector<double>& axis, const char* name) {
  for (size_t i = 1; i < axis.size(); ++i)
    if (!(axis[i] > axis[i - 1]))
      throw ConfigError(std::string("phi_c_policy.") + name + "[" + std::to_string(i) + "]",
                        "value " + format_number(axis[i]) + ": the values must increase");
}

}  // namespace

double table_phi_c(const PhiPolicy& p, double impulse, double phase) {
  const size_t nc = std::max<size_t>(1, p.phase.size());
  size_t i = 0, j = 0;
  double wi = 0, wj = 0;
  bracket(p.impulse, impulse, i, wi);
  bracket(p.phase, phase, j, wj);
  const auto at = [&](size_t r, size_t c) { return p.phi_c[std::min(r, p.impulse.size() - 1) * nc + std::min(c, nc - 1)]; };
  const double lo = (1 - wj) * at(i, j) + wj * at(i, j + 1);
  const double hi = (1 - wj) * at(i + 1, j) + wj * at(i + 1, j + 1);
  return (1 - wi) * lo + wi * hi;
}

Observables policy_observables(const State& x, Leg leg) {
  const bool left = leg == kLeft;
  const int th = left ? ix::x3 : ix::x5, sh = left ? ix::x4 : ix::x6;
  const int oth = left ? ix::x5 : ix::x3, osh = left ? ix::x6 : ix::x4;
  return {x[ix::x2],      x[th],          x[sh],       x[oth],      x[osh],       x[ix::xd1],
          x[ix::xd2],     x[th + 6],      x[sh + 6],   x[oth + 6],  x[osh + 6],   knee_angle(x, leg)};
}

double linear_phi_c(const PhiPolicy& p, double phi_c_normal, const State& x, Leg leg) {
  const Observables y = policy_observables(x, leg);
  double phi = phi_c_normal;
  for (int j = 0; j < kPolicyObservables; ++j) phi += p.gains.k[j] * (y[j] - p.steady[leg][j]);
  return std::clamp(phi, -kPi / 2, kPi / 2);
}

void validate_phi_policy(const PhiPolicy& p, bool schedule_set, bool snapshot_start) {
  if (p.type == PolicyType::none) return;
  if (schedule_set)
    throw ConfigError("phi_c_policy.type", "a phi_c policy and phi_c_schedule.values both set phi_c: give one");
  if (p.type == PolicyType::linear) {
    if (!snapshot_start) throw ConfigError("phi_c_policy.type", "a linear policy needs the steady gait: start \"snapshot\"");
    return;
  }
  if (p.impulse.empty()) throw ConfigError("phi_c_policy.impulse", "a table policy needs at least one impulse");
  if (!p.phase.empty() && !snapshot_start)
    throw ConfigError("phi_c_policy.phase", "a phase needs the steady gait's step period: start \"snapshot\"");
  check_axis(p.impulse, "impulse");
  check_axis(p.phase, "phase");
  const size_t want = p.impulse.size() * std::max<size_t>(1, p.phase.size());
  if (p.phi_c.size() != want)
    throw ConfigError("phi_c_policy.phi_c", "expected " + std::to_string(want) + " values (impulse x phase), got " +
                                                std::to_string(p.phi_c.size()));
}

void normalise_phi_policy(Json& sc) {
  if (!sc.is_object() || !sc.contains("phi_c_policy") || !sc["phi_c_policy"].is_object()) return;
  Json& p = sc["phi_c_policy"];
  if (!p.contains("phi_c") || !p["phi_c"].is_array() || p["phi_c"].empty() || !p["phi_c"][0].is_array()) return;
  Json flat = Json::array();
  const size_t cols = p["phi_c"][0].size();
  for (size_t i = 0; i < p["phi_c"].size(); ++i) {
    const Json& row = p["phi_c"][i];
    const std::string at = "phi_c_policy.phi_c[" + std::to_string(i) + "]";
    if (!row.is_array()) throw ConfigError(at, "expected a row (array of numbers), got " + json_type_name(row));
    if (row.size() != cols)
      throw ConfigError(at, "row of " + std::to_string(row.size()) + " values, the first has " + std::to_string(cols));
    for (const Json& x : row) flat.push_back(x);
  }
  p["phi_c"] = flat;
}

}  // namespace reinit
