#include "sweep/sampling/distribution.h"

#include <algorithm>
#include <cmath>

#include "core/model/params.h"

namespace reinit {

namespace {

const char* const kKinds[] = {"uniform", "normal", "log_uniform", "choice"};

// Acklam's coefficients
constexpr double kA[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                         1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
constexpr double kB[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                         6.680131188771972e+01,  -1.328068155288572e+01};
constexpr double kC[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                         -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
constexpr double kD[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                         3.754408661907416e+00};

double acklam(double p) {
  constexpr double lo = 0.02425, hi = 1 - lo;
  if (p < lo || p > hi) {
    const double q = std::sqrt(-2 * std::log(p < lo ? p : 1 - p));
    const double x = (((((kC[0] * q + kC[1]) * q + kC[2]) * q + kC[3]) * q + kC[4]) * q + kC[5]) /
                     ((((kD[0] * q + kD[1]) * q + kD[2]) * q + kD[3]) * q + 1);
    return p < lo ? x : -x;
  }
  const double q = p - 0.5, r = q * q;
  return (((((kA[0] * r + kA[1]) * r + kA[2]) * r + kA[3]) * r + kA[4]) * r + kA[5]) * q /
         (((((kB[0] * r + kB[1]) * r + kB[2]) * r + kB[3]) * r + kB[4]) * r + 1);
}

// [lo, hi] from a two-number array, lo < hi, both finite; ConfigError naming where
std::pair<double, double> interval(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw ConfigError(where, "expected [lo, hi], two numbers, got " + v.dump());
  const double lo = v[0].get<double>(), hi = v[1].get<double>();
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw ConfigError(where, "expected lo < hi, got [" + format_number(lo) + ", " + format_number(hi) + "]");
  return {lo, hi};
}

double number(const Json& obj, const char* key, const std::string& where) {
  if (!obj.contains(key)) throw ConfigError(where + "." + key, "expected a number, got nothing");
  const Json& v = obj[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw ConfigError(where + "." + key, "expected a number, got " + v.dump());
  return v.get<double>();
}

AxisDistribution read_normal(const Json& v, const std::string& where) {
  if (!v.is_object()) throw ConfigError(where, "expected {\"mean\": m, \"sd\": s} (optionally \"bounds\": [lo, hi]), got " + v.dump());
  for (auto it = v.begin(); it != v.end(); ++it)
    if (it.key() != "mean" && it.key() != "sd" && it.key() != "bounds" && it.key().rfind('_', 0) != 0)
      throw ConfigError(where + "." + it.key(), "unknown key (normal has mean, sd and bounds)");
  AxisDistribution d;
  d.kind = AxisDistribution::normal;
  d.mean = number(v, "mean", where);
  d.sd = number(v, "sd", where);
  if (!(d.sd > 0)) throw ConfigError(where + ".sd", "expected a number > 0, got " + format_number(d.sd));
  d.lo = -kInf, d.hi = kInf;
  if (v.contains("bounds")) {
    std::tie(d.lo, d.hi) = interval(v["bounds"], where + ".bounds");
    d.bounded = true;
    if (!(normal_cdf((d.hi - d.mean) / d.sd) - normal_cdf((d.lo - d.mean) / d.sd) > 1e-12))
      throw ConfigError(where + ".bounds", "holds no probability of N(" + format_number(d.mean) + ", " +
                                               format_number(d.sd) + "^2) (below 1e-12): move the bounds or the mean");
  }
  return d;
}

AxisDistribution read_choice(const Json& v, const std::string& where) {
  if (!v.is_array() || v.empty()) throw ConfigError(where, "expected a non-empty array of numbers, got " + v.dump());
  AxisDistribution d;
  d.kind = AxisDistribution::choice;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throw ConfigError(where + "[" + std::to_string(i) + "]", "expected a number, got " + v[i].dump());
    d.values.push_back(v[i].get<double>());
  }
  d.count = d.values.size();
  return d;
}

}  // namespace

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double inverse_normal_cdf(double p) {
  const double x = acklam(p);
  // one Halley step: e = Phi(x) - p, u = e sqrt(2 pi) exp(x^2 / 2)
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2 * kPi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double AxisDistribution::value(double u) const {
  switch (kind) {
    case uniform: return std::clamp(lo + (hi - lo) * u, lo, hi);
    case log_uniform: return std::clamp(std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * u), lo, hi);
    case normal: {
      if (!bounded) return mean + sd * inverse_normal_cdf(u);
      const double a = normal_cdf((lo - mean) / sd), b = normal_cdf((hi - mean) / sd);
      const double p = std::clamp(a + (b - a) * u, std::nextafter(0.0, 1.0), std::nextafter(1.0, 0.0));
      return std::clamp(mean + sd * inverse_normal_cdf(p), lo, hi);
    }
    case choice: return values[index(u)];
    case points: return NAN;
  }
  return NAN;
}

size_t AxisDistribution::index(double u) const {
  return std::min(count - 1, static_cast<size_t>(u * static_cast<double>(count)));
}

Json AxisDistribution::to_json() const {
  switch (kind) {
    case uniform: return {{"uniform", {lo, hi}}};
    case log_uniform: return {{"log_uniform", {lo, hi}}};
    case normal: {
      Json n = {{"mean", mean}, {"sd", sd}};
      if (bounded) n["bounds"] = {lo, hi};
      return {{"normal", n}};
    }
    case choice: return {{"choice", values}};
    case points: return Json::object();
  }
  return Json::object();
}

bool has_distribution(const Json& entry) {
  return std::any_of(std::begin(kKinds), std::end(kKinds), [&](const char* k) { return entry.contains(k); });
}

AxisDistribution distribution_from_json(const Json& entry, const std::string& where) {
  const char* kind = nullptr;
  for (const char* k : kKinds)
    if (entry.contains(k)) {
      if (kind) throw ConfigError(where + "." + k, std::string("give one distribution per axis (also ") + kind + ")");
      kind = k;
    }
  if (!kind) throw ConfigError(where, "expected one of uniform, normal, log_uniform, choice");
  const std::string w = where + "." + kind;
  const Json& v = entry[kind];
  AxisDistribution d;
  if (std::string(kind) == "normal") return read_normal(v, w);
  if (std::string(kind) == "choice") return read_choice(v, w);
  std::tie(d.lo, d.hi) = interval(v, w);
  d.kind = std::string(kind) == "uniform" ? AxisDistribution::uniform : AxisDistribution::log_uniform;
  if (d.kind == AxisDistribution::log_uniform && !(d.lo > 0))
    throw ConfigError(w, "expected 0 < lo < hi (a log-uniform range), got lo = " + format_number(d.lo));
  return d;
}

}  // namespace reinit
