#include "sweep/grid.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "core/report.h"

namespace reinit {

namespace {

struct Token {
  std::string key;  // object key, or empty for an index
  size_t index = 0;
};

std::vector<Token> parse_path(const std::string& path, const std::string& where) {
  std::vector<Token> out;
  size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1)
        throw ConfigError(where, "malformed path '" + path + "'");
      const std::string num = path.substr(i + 1, close - i - 1);
      for (char c : num)
        if (c < '0' || c > '9') throw ConfigError(where, "malformed index in path '" + path + "'");
      // a schedule or push list longer than this is no scenario anyone runs
      if (num.size() > 5 || std::stoul(num) > 10000)
        throw ConfigError(where, "index " + num + " in path '" + path + "' is above 10000");
      out.push_back(Token{"", std::stoul(num)});
      i = close + 1;
      continue;
    }
    size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    out.push_back(Token{path.substr(i, j - i), 0});
    i = j;
  }
  if (out.empty()) throw ConfigError(where, "empty path");
  return out;
}

// walk to the parent of the last token; nullptr if the path does not exist
Json* resolve(Json& doc, const std::vector<Token>& t, bool grow_schedule, double fill) {
  Json* cur = &doc;
  for (size_t k = 0; k < t.size(); ++k) {
    const Token& tok = t[k];
    if (!tok.key.empty()) {
      if (!cur->is_object() || !cur->contains(tok.key)) return nullptr;
      cur = &(*cur)[tok.key];
    } else {
      if (!cur->is_array()) return nullptr;
      if (tok.index >= cur->size()) {
        if (!grow_schedule) return nullptr;
        while (cur->size() <= tok.index) cur->push_back(fill);
      }
      cur = &(*cur)[tok.index];
    }
  }
  return cur;
}

bool is_schedule_path(const std::vector<Token>& t) {
  return t.size() == 3 && t[0].key == "phi_c_schedule" && t[1].key == "values" && t[2].key.empty();
}

std::string canonical(const std::vector<Token>& t) {
  std::string s;
  for (const Token& k : t) {
    if (!k.key.empty()) s += (s.empty() ? "" : ".") + k.key;
    else s += "[" + std::to_string(k.index) + "]";
  }
  return s;
}

}  // namespace

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void set_path(Json& doc, const std::string& path, double value, const std::string& where) {
  const std::vector<Token> t = parse_path(path, where);
  const double fill = doc["model"]["posture"]["phi_c_normal"].get<double>();
  Json* leaf = resolve(doc, t, is_schedule_path(t), fill);
  if (!leaf) throw ConfigError(where, "no field '" + path + "' in the scenario ('reinit defaults' lists them)");
  if (!leaf->is_number())
    throw ConfigError(where, "field '" + path + "' is " + json_type_name(*leaf) + ", not a number");
  if (leaf->is_number_integer()) {
    // an integer field (a BSP index, a count) takes whole values only
    if (!(std::fabs(value) < 9e15) || std::nearbyint(value) != value)
      throw ConfigError(where, "field '" + path + "' is an integer; value " + format_number(value) + " is not");
    *leaf = static_cast<long long>(value);
  } else {
    *leaf = value;
  }
}

bool path_is_number(const Json& doc, const std::string& path) {
  Json copy = doc;
  try {
    set_path(copy, path, 0.0, "");
    return true;
  } catch (const ConfigError&) {
    return false;
  }
}

size_t SweepConfig::cells() const {
  size_t n = 1;
  for (const Axis& a : axes) n *= a.values.size();
  return n;
}

std::vector<size_t> SweepConfig::shape() const {
  std::vector<size_t> s;
  for (const Axis& a : axes) s.push_back(a.values.size());
  return s;
}

std::vector<size_t> SweepConfig::coords(size_t cell) const {
  std::vector<size_t> c(axes.size());
  for (size_t k = axes.size(); k-- > 0;) {
    c[k] = cell % axes[k].values.size();
    cell /= axes[k].values.size();
  }
  return c;
}

Json SweepConfig::cell_json(size_t cell) const {
  Json doc = base;
  const std::vector<size_t> c = coords(cell);
  // schedule entries last: the list grows with the cell's phi_c_normal, whatever the axis order
  for (int pass = 0; pass < 2; ++pass)
    for (size_t k = 0; k < axes.size(); ++k) {
      const bool schedule = axes[k].path.rfind("phi_c_schedule.values[", 0) == 0;
      if (schedule != (pass == 1)) continue;
      set_path(doc, axes[k].path, axes[k].values[c[k]], "axes[" + std::to_string(k) + "]");
    }
  doc["stop"]["horizon"] = horizon;
  doc["stop"]["stop_on_recovery"] = early_exit;
  return doc;
}

Scenario SweepConfig::cell_scenario(size_t cell) const {
  // errors name the cell and its axis values, then the field
  std::string where = "cell " + std::to_string(cell) + " [";
  const std::vector<size_t> c = coords(cell);
  for (size_t k = 0; k < axes.size(); ++k)
    where += (k ? ", " : "") + axes[k].path + " = " + format_number(axes[k].values[c[k]]);
  return scenario_from_json(cell_json(cell), where + "]");
}

std::vector<int> SweepConfig::snapshot_axes() const {
  std::vector<int> out;
  for (size_t k = 0; k < axes.size(); ++k) {
    const std::string& p = axes[k].path;
    if (p.rfind("model", 0) == 0 || p == "dt" || p.rfind("initial", 0) == 0 || p.rfind("snapshot", 0) == 0)
      out.push_back(static_cast<int>(k));
  }
  return out;
}

SweepConfig sweep_from_json(const Json& j) {
  if (!j.is_object()) throw ConfigError("(top level)", "expected an object, got " + json_type_name(j));
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "base" && k != "axes" && k != "horizon" && k != "early_exit" && k.rfind('_', 0) != 0)
      throw ConfigError(k, "unknown key (a sweep has base, axes, horizon, early_exit)");
  }
  SweepConfig s;
  const Json base_in = j.contains("base") ? j["base"] : Json::object();
  const Scenario base = scenario_from_json(base_in, "base");
  std::map<std::string, std::string> units;
  s.base = to_json(base, &units);
  if (j.contains("horizon")) {
    const Json& h = j["horizon"];
    if (!h.is_number_integer() || h.get<long long>() < -1 || h.get<long long>() > 100000)
      throw ConfigError("horizon", "expected an integer in [-1, 100000] (-1: none), got " + h.dump());
    s.horizon = h.get<int>();
  }
  if (j.contains("early_exit")) {
    if (!j["early_exit"].is_boolean()) throw ConfigError("early_exit", "expected true or false, got " + j["early_exit"].dump());
    s.early_exit = j["early_exit"].get<bool>();
  }
  // the sweep sets these in every cell: a different value in the base would be silently lost
  if (base_in.is_object() && base_in.contains("stop") && base_in["stop"].is_object()) {
    const Json& st = base_in["stop"];
    if (st.contains("horizon") && st["horizon"] != Json(s.horizon))
      throw ConfigError("base.stop.horizon", "value " + st["horizon"].dump() + " differs from the sweep's horizon (" +
                                                 std::to_string(s.horizon) + "), which every cell uses: set the top-level horizon instead");
    if (st.contains("stop_on_recovery") && st["stop_on_recovery"] != Json(s.early_exit))
      throw ConfigError("base.stop.stop_on_recovery", "value " + st["stop_on_recovery"].dump() +
                                                          " differs from the sweep's early_exit (" + (s.early_exit ? "true" : "false") +
                                                          "), which every cell uses: set early_exit instead");
  }
  if (!j.contains("axes") || !j["axes"].is_array() || j["axes"].empty())
    throw ConfigError("axes", "expected a non-empty array of axes");
  // the grid must fit a map in memory (about 0.5 kB per cell) and the cell counters: checked
  // from the axes' sizes before any value is made or validated
  constexpr size_t kMaxCells = 100000000;
  size_t cells = 1;
  for (const Json& a : j["axes"]) {
    size_t len = 1;
    if (a.is_object() && a.contains("values") && a["values"].is_array()) len = a["values"].size();
    else if (a.is_object() && a.contains("linspace") && a["linspace"].is_object() && a["linspace"].contains("count") &&
             a["linspace"]["count"].is_number_unsigned())
      len = a["linspace"]["count"].get<size_t>();
    if (len > 0 && cells > kMaxCells / len)
      throw ConfigError("axes", "the grid has more than " + std::to_string(kMaxCells) +
                                    " cells (the product of the axes' sizes); split it into several sweeps");
    if (len > 0) cells *= len;
  }
  std::set<std::string> seen;
  for (size_t k = 0; k < j["axes"].size(); ++k) {
    const Json& a = j["axes"][k];
    const std::string where = "axes[" + std::to_string(k) + "]";
    if (!a.is_object()) throw ConfigError(where, "expected an object, got " + json_type_name(a));
    for (auto it = a.begin(); it != a.end(); ++it)
      if (it.key() != "name" && it.key() != "path" && it.key() != "values" && it.key() != "linspace" &&
          it.key().rfind('_', 0) != 0)
        throw ConfigError(where + "." + it.key(), "unknown key (an axis has name, path, values or linspace)");
    Axis ax;
    if (!a.contains("path") || !a["path"].is_string()) throw ConfigError(where + ".path", "expected a field path string");
    const std::vector<Token> toks = parse_path(a["path"].get<std::string>(), where + ".path");
    ax.path = canonical(toks);
    ax.name = a.contains("name") && a["name"].is_string() ? a["name"].get<std::string>() : ax.path;
    if (ax.path == "stop.horizon")
      throw ConfigError(where + ".path", "'stop.horizon' is the sweep's top-level horizon, not an axis");
    if (!seen.insert(ax.path).second)
      throw ConfigError(where + ".path", "conflicting axes: '" + ax.path + "' is swept by an earlier axis too");
    if (!path_is_number(s.base, ax.path))
      throw ConfigError(where + ".path", "no numeric field '" + ax.path + "' in the scenario ('reinit defaults' lists them)");
    const bool has_v = a.contains("values"), has_l = a.contains("linspace");
    if (has_v == has_l) throw ConfigError(where, "give exactly one of values or linspace");
    if (has_v) {
      if (!a["values"].is_array() || a["values"].empty()) throw ConfigError(where + ".values", "expected a non-empty array of numbers");
      for (size_t i = 0; i < a["values"].size(); ++i) {
        if (!a["values"][i].is_number())
          throw ConfigError(where + ".values[" + std::to_string(i) + "]", "expected a number, got " + a["values"][i].dump());
        ax.values.push_back(a["values"][i].get<double>());
      }
    } else {
      const Json& l = a["linspace"];
      if (!l.is_object()) throw ConfigError(where + ".linspace", "expected {start, stop, count}");
      for (const char* f : {"start", "stop"})
        if (!l.contains(f) || !l[f].is_number()) throw ConfigError(where + ".linspace." + f, "expected a number");
      if (!l.contains("count") || !l["count"].is_number_integer() || l["count"].get<long long>() < 1 ||
          l["count"].get<long long>() > 10000000)
        throw ConfigError(where + ".linspace.count", "expected an integer >= 1, got " + (l.contains("count") ? l["count"].dump() : "nothing"));
      for (auto it = l.begin(); it != l.end(); ++it)
        if (it.key() != "start" && it.key() != "stop" && it.key() != "count")
          throw ConfigError(where + ".linspace." + it.key(), "unknown key");
      const double a0 = l["start"].get<double>(), a1 = l["stop"].get<double>();
      const long long n = l["count"].get<long long>();
      // weighted form: both ends exact, and round values (-0.1 on -0.4..0.1) come out exact
      for (long long i = 0; i < n; ++i)
        ax.values.push_back(n == 1 ? a0
                                   : (a0 * static_cast<double>(n - 1 - i) + a1 * static_cast<double>(i)) /
                                         static_cast<double>(n - 1));
    }
    // each value must be valid where it goes: parse the base with it set
    for (size_t i = 0; i < ax.values.size(); ++i) {
      Json doc = s.base;
      set_path(doc, ax.path, ax.values[i], where);
      try {
        scenario_from_json(doc);
      } catch (const ConfigError& e) {
        throw ConfigError(where + (has_v ? ".values[" + std::to_string(i) + "]" : ".linspace"),
                          "value " + format_number(ax.values[i]) + " is invalid for " + e.what());
      }
    }
    auto u = units.find(ax.path);
    ax.unit = u != units.end() ? u->second : (is_schedule_path(toks) ? "rad" : "1");
    s.axes.push_back(std::move(ax));
  }
  // the echo is the canonical form; its hash names this sweep in journals and maps
  Json axes = Json::array();
  for (const Axis& a : s.axes)
    axes.push_back({{"name", a.name}, {"path", a.path}, {"unit", a.unit}, {"values", a.values}});
  s.echo = {{"base", s.base}, {"axes", axes}, {"horizon", s.horizon}, {"early_exit", s.early_exit}};
  s.hash = fnv1a_hex(s.echo.dump());
  return s;
}

}  // namespace reinit
