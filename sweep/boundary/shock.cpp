#include "sweep/boundary/shock.h"

#include <cmath>
#include <set>

#include "core/engine/report.h"
#include "core/io/error.h"
#include "core/model/state_names.h"
#include "sweep/config/grid.h"
#include "sweep/sampling/distribution.h"
#include "sweep/sampling/sobol.h"

namespace reinit {

namespace {

const std::set<std::string> kKeys = {"base", "coordinates", "directions", "radius", "horizon", "early_exit", "refine", "seed"};

double positive(const Json& j, const char* key, double def, const std::string& where) {
  if (!j.contains(key)) return def;
  const Json& v = j[key];
  if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>()))
    throw ConfigError(where + "." + key, "expected a positive number, got " + v.dump());
  return v.get<double>();
}

int integer_in(const Json& j, const char* key, int def, int lo, int hi, const std::string& where) {
  if (!j.contains(key)) return def;
  const Json& v = j[key];
  if (!v.is_number_integer() || v.get<long>() < lo || v.get<long>() > hi)
    throw ConfigError(where + "." + key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                             "], got " + v.dump());
  return v.get<int>();
}

void check_keys(const Json& j, const std::set<std::string>& keys, const std::string& where) {
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!it.key().empty() && it.key()[0] != '_' && !keys.count(it.key()))
      throw ConfigError(where.empty() ? it.key() : where + "." + it.key(), "unknown field");
}

std::vector<std::string> read_coordinates(const Json& j, std::vector<int>& index) {
  if (!j.contains("coordinates") || !j["coordinates"].is_array() || j["coordinates"].empty())
    throw ConfigError("coordinates", "expected the state coordinates the shock spans, e.g. [\"xd1\", \"xd3\"]");
  std::vector<std::string> out;
  for (size_t i = 0; i < j["coordinates"].size(); ++i) {
    const Json& c = j["coordinates"][i];
    const std::string at = "coordinates[" + std::to_string(i) + "]";
    if (!c.is_string()) throw ConfigError(at, "expected a coordinate name, got " + c.dump());
    const int k = state_index(c.get<std::string>());
    if (k < 0) throw ConfigError(at, "unknown coordinate '" + c.get<std::string>() + "' (x1..x6, xd1..xd6, u1..u12, v1..v12, u_p1, v_p1, u_p2, v_p2)");
    for (int seen : index)
      if (seen == k) throw ConfigError(at, "'" + c.get<std::string>() + "' given twice");
    index.push_back(k);
    out.push_back(c.get<std::string>());
  }
  if (out.size() > static_cast<size_t>(kSobolDims))
    throw ConfigError("coordinates", "at most " + std::to_string(kSobolDims) + " coordinates, got " + std::to_string(out.size()));
  return out;
}

// directions given as a list: each of the coordinates' length, not zero; normalised
std::vector<std::vector<double>> listed_directions(const Json& list, size_t n) {
  if (list.empty()) throw ConfigError("directions", "expected a count or a non-empty list of directions");
  std::vector<std::vector<double>> out;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string at = "directions[" + std::to_string(k) + "]";
    const Json& d = list[k];
    if (!d.is_array() || d.size() != n)
      throw ConfigError(at, "expected " + std::to_string(n) + " numbers (one per coordinate), got " + d.dump().substr(0, 60));
    std::vector<double> u;
    double norm = 0;
    for (const Json& x : d) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) throw ConfigError(at, "expected numbers, got " + x.dump());
      u.push_back(x.get<double>());
      norm += u.back() * u.back();
    }
    if (!(norm > 0) || !std::isfinite(norm)) throw ConfigError(at, "a direction of length 0 (or too long)");
    for (double& x : u) x /= std::sqrt(norm);
    out.push_back(u);
  }
  return out;
}

}  // namespace

std::vector<std::vector<double>> shock_directions(size_t n, size_t count, int seed) {
  std::vector<std::vector<double>> out;
  if (n == 1) return {{1.0}, {-1.0}};
  for (size_t k = 0; k < count; ++k) {
    std::vector<double> d(n);
    if (n == 2) {
      const double a = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(count);
      d = {std::cos(a), std::sin(a)};
    } else {
      double norm = 0;
      for (size_t i = 0; i < n; ++i) {
        d[i] = inverse_normal_cdf(sobol_unit(k, static_cast<int>(i), static_cast<std::uint64_t>(seed)));
        norm += d[i] * d[i];
      }
      for (double& x : d) x /= std::sqrt(norm);
    }
    out.push_back(d);
  }
  return out;
}

ShockConfig shock_from_json(const Json& j) {
  if (!j.is_object()) throw ConfigError("", "expected a shock config object");
  check_keys(j, kKeys, "");
  ShockConfig c;
  ShockSpec& s = c.spec;
  if (!j.contains("base") || !j["base"].is_object()) throw ConfigError("base", "expected the base scenario (an object)");
  const Json& base = j["base"];
  if (!base.contains("perturb") || !base["perturb"].is_array() || base["perturb"].empty())
    throw ConfigError("base.perturb", "expected the shock's perturbation (its onset and scale) as perturb[0]");
  s.coordinates = read_coordinates(j, s.index);
  const bool listed = j.contains("directions") && j["directions"].is_array();
  if (!listed) s.directions = static_cast<size_t>(integer_in(j, "directions", 32, 1, 100000, ""));
  s.seed = integer_in(j, "seed", 0, 0, 1 << 30, "");
  const Json radius = j.value("radius", Json::object());
  if (!radius.is_object()) throw ConfigError("radius", "expected {stop, tolerance, probes}");
  check_keys(radius, {"stop", "tolerance", "probes"}, "radius");
  s.radius_max = positive(radius, "stop", 1.0, "radius");
  s.tolerance = positive(radius, "tolerance", s.radius_max / 100, "radius");
  if (s.tolerance >= s.radius_max)
    throw ConfigError("radius.tolerance", "value " + format_number(s.tolerance) + " is not below radius.stop (" +
                                              format_number(s.radius_max) + ")");
  s.probes = integer_in(radius, "probes", 3, 0, 1000, "radius");
  const Json refine = j.value("refine", Json::object());
  if (!refine.is_object()) throw ConfigError("refine", "expected {best, maxeval}");
  check_keys(refine, {"best", "maxeval"}, "refine");
  s.refine_best = integer_in(refine, "best", 2, 0, 1000, "refine");
  s.refine_maxeval = integer_in(refine, "maxeval", 30, 1, 100000, "refine");
  c.directions = listed ? listed_directions(j["directions"], s.coordinates.size())
                        : shock_directions(s.coordinates.size(), s.directions, s.seed);
  s.directions = c.directions.size();

  Json group = {{"names", s.coordinates}, {"paths", Json::array()}, {"points", c.directions}};
  for (const std::string& name : s.coordinates) group["paths"].push_back("perturb[0].direction." + name);
  Json size = {{"name", "radius"},   {"path", "perturb[0].size"}, {"critical", true},
               {"linspace", {{"start", 0.0}, {"stop", s.radius_max}}}, {"tolerance", s.tolerance}, {"probes", s.probes}};
  // the base's direction: the first surveyed (a size needs one to be valid), where none is given
  Json b = base;
  Json& dir = b["perturb"][0]["direction"];
  if (!dir.is_object()) dir = Json::object();
  bool given = false;
  for (const std::string& name : s.coordinates) given = given || (dir.contains(name) && dir[name] != 0);
  for (size_t i = 0; i < s.coordinates.size() && !given; ++i) dir[s.coordinates[i]] = c.directions[0][i];
  c.critical = {{"base", b}, {"axes", {size, group}}};
  for (const char* k : {"horizon", "early_exit"})
    if (j.contains(k)) c.critical[k] = j[k];
  c.echo = j;
  if (!listed) c.echo["directions"] = s.directions;
  c.echo["radius"] = {{"stop", s.radius_max}, {"tolerance", s.tolerance}, {"probes", s.probes}};
  c.echo["refine"] = {{"best", s.refine_best}, {"maxeval", s.refine_maxeval}};
  c.echo["seed"] = s.seed;
  c.hash = fnv1a_hex(c.echo.dump());
  return c;
}

double ShockRadius::radius() const { return std::isfinite(fell) ? 0.5 * (survived + fell) : survived; }

std::vector<ShockRadius> shock_radii(const ShockConfig& cfg, const Json& curve) {
  std::vector<ShockRadius> out;
  const Json& res = curve.at("results");
  if (res.size() != cfg.directions.size())
    throw std::runtime_error("the survey curve has " + std::to_string(res.size()) + " points, the config " +
                             std::to_string(cfg.directions.size()) + " directions");
  for (size_t k = 0; k < res.size(); ++k) {
    const Json& p = res[k];
    if (p.is_null()) throw std::runtime_error("the survey curve lacks direction " + std::to_string(k) + " (a shard's curve? merge them first)");
    ShockRadius r;
    r.direction = cfg.directions[k];
    r.status = p.at("status").get<std::string>();
    r.survived = p.at("survived").is_number() ? p["survived"].get<double>() : 0.0;
    r.fell = p.at("fell").is_number() ? p["fell"].get<double>() : NAN;
    r.outcome = p.at("outcome").is_string() ? p["outcome"].get<std::string>() : "walking";
    if (r.status == "fails_at_start") r.survived = 0, r.fell = 0;
    out.push_back(r);
  }
  return out;
}

Json shock_report(const ShockConfig& cfg, const Json& curve, const Json& refined) {
  const std::vector<ShockRadius> radii = shock_radii(cfg, curve);
  const Scenario base = scenario_from_json(cfg.critical.at("base"), "base");
  const Perturbation& p = base.perturb.at(0);
  Json dirs = Json::array();
  size_t best = 0;
  for (size_t k = 0; k < radii.size(); ++k) {
    const ShockRadius& r = radii[k];
    dirs.push_back({{"direction", r.direction}, {"radius", r.radius()}, {"survived", r.survived},
                    {"fell", std::isfinite(r.fell) ? Json(r.fell) : Json(nullptr)}, {"status", r.status}, {"outcome", r.outcome}});
    if (r.radius() < radii[best].radius()) best = k;
  }
  const ShockRadius& m = radii.at(best);
  Json jump = Json::object(), unit = Json::object();
  for (size_t i = 0; i < cfg.spec.coordinates.size(); ++i) {
    const double s = p.scale.v[cfg.spec.index[i]];
    unit[cfg.spec.coordinates[i]] = m.direction[i];
    jump[cfg.spec.coordinates[i]] = m.radius() * s * m.direction[i];
  }
  const bool fell = std::isfinite(m.fell);
  Json minimal = {{"radius", m.radius()}, {"survived", m.survived}, {"fell", fell ? Json(m.fell) : Json(nullptr)},
                  {"direction", unit}, {"jump", jump}, {"outcome", m.outcome}, {"index", best}, {"found", fell}};
  Json scale = Json::object();
  for (size_t i = 0; i < cfg.spec.coordinates.size(); ++i) scale[cfg.spec.coordinates[i]] = p.scale.v[cfg.spec.index[i]];
  return {{"format", "reinit-shock"},
          {"format_version", 1},
          {"config_hash", cfg.hash},
          {"coordinates", cfg.spec.coordinates},
          {"scale", scale},
          {"radius_max", cfg.spec.radius_max},
          {"tolerance", cfg.spec.tolerance},
          {"minimal", minimal},
          {"refined", refined},
          {"directions", dirs},
          {"config", cfg.echo}};
}

}  // namespace reinit
