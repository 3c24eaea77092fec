#include "sweep/config/adaptive.h"


namespace reinit {

AdaptiveSpec adaptive_spec_from_json(const Json& a, const std::vector<size_t>& shape) {
  if (!a.is_object()) throw ConfigError("adaptive", "expected {initial: [points per axis], verify: fraction}, got " + a.dump());
  for (auto it = a.begin(); it != a.end(); ++it)
    if (it.key() != "initial" && it.key() != "verify" && it.key().rfind('_', 0) != 0)
      throw ConfigError("adaptive." + it.key(), "unknown key (adaptive has initial and verify)");
  AdaptiveSpec s;
  if (!a.contains("initial") || !a["initial"].is_array() || a["initial"].size() != shape.size())
    throw ConfigError("adaptive.initial", "expected an array of " + std::to_string(shape.size()) + " point counts, one per axis");
  for (size_t k = 0; k < shape.size(); ++k) {
    const Json& v = a["initial"][k];
    const std::string where = "adaptive.initial[" + std::to_string(k) + "]";
    const size_t c = shape[k];
    if (!v.is_number_unsigned() || v.get<size_t>() < 1 || v.get<size_t>() > c)
      throw ConfigError(where, "expected an integer in [1, " + std::to_string(c) + "] (axis " + std::to_string(k) + " has " +
                                   std::to_string(c) + " values), got " + v.dump());
    const size_t n = v.get<size_t>();
    if (c > 1 && n < 2) throw ConfigError(where, "expected at least 2 points (the ends of axis " + std::to_string(k) + "), got 1");
    if (c > 1 && (c - 1) % (n - 1) != 0)
      throw ConfigError(where, std::to_string(n) + " points are no sub-grid of axis " + std::to_string(k) + "'s " + std::to_string(c) +
                                   " values: count - 1 = " + std::to_string(c - 1) + " must be a multiple of " + std::to_string(n - 1));
    s.initial.push_back(n);
  }
  if (a.contains("verify")) {
    const Json& v = a["verify"];
    if (!v.is_number() || !(v.get<double>() >= 0 && v.get<double>() <= 1))
      throw ConfigError("adaptive.verify", "expected a fraction in [0, 1] of the filled cells to run again, got " + v.dump());
    s.verify = v.get<double>();
  }
  return s;
}

AdaptiveSweep adaptive_sweep_from_json(const Json& j, bool full) {
  AdaptiveSweep out;
  if (!j.is_object() || !j.contains("adaptive")) {
    out.cfg = sweep_from_json(j);
    return out;
  }
  Json plain = j;
  plain.erase("adaptive");
  out.cfg = sweep_from_json(plain);
  if (!out.cfg.plain_grid())
    throw ConfigError(out.cfg.sampled ? "sample" : "adaptive",
                      "an adaptive map refines a grid of values or linspace axes: a sampled sweep or an axis group has no grid neighbours");
  out.spec = adaptive_spec_from_json(j["adaptive"], out.cfg.shape());
  if (full) return out;
  out.adaptive = true;
  out.cfg.echo["adaptive"] = {{"initial", out.spec.initial}, {"verify", out.spec.verify}};
  out.cfg.hash = fnv1a_hex(out.cfg.echo.dump());
  return out;
}

}  // namespace reinit
