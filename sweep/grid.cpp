#include "sweep/grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>

#include "sweep/axis_values.h"

namespace reinit {

namespace {

// ---- a sweep document as written, read through visit_fields like a scenario

struct LinspaceSpec {
  double start = NAN, stop = NAN;  // NaN: not given
  int count = 0;                   // 0: not given
  bool given() const { return count != 0 || !std::isnan(start) || !std::isnan(stop); }
};

struct AxisSpec {
  std::string name;
  std::string path;
  std::vector<double> values;  // empty: not given
  LinspaceSpec linspace;
};

struct SweepSpec {
  Scenario base;
  std::vector<AxisSpec> axes;
  int horizon = 10;
  bool early_exit = true;
};

template <class V> void visit_fields(LinspaceSpec& l, V& v) {
  v.num("start", l.start, "axis unit", kAny);
  v.num("stop", l.stop, "axis unit", kAny);
  v.integer("count", l.count, 1, 10000000);
}

template <class V> void visit_fields(AxisSpec& a, V& v) {
  v.text("name", a.name);
  v.text("path", a.path);
  v.numbers("values", a.values, "axis unit", kAny);
  v.object("linspace", a.linspace);
}

template <class V> void visit_fields(SweepSpec& s, V& v) {
  v.object("base", s.base);
  v.list("axes", s.axes);
  v.integer("horizon", s.horizon, -1, 100000);  // -1: none
  v.flag("early_exit", s.early_exit);
}

// validate(sc), its errors' paths prefixed with `where`
void validate_at(const Scenario& sc, const std::string& where) {
  try {
    validate(sc);
  } catch (const ConfigError& e) {
    throw ConfigError(e.path().empty() ? where : where + "." + e.path(), e.message());
  }
}

// the sweep sets these in every cell: a different value in the base would be silently lost
void check_base_stop(const Json& j, const SweepSpec& d) {
  if (!j.contains("base") || !j["base"].contains("stop")) return;
  const Json& st = j["base"]["stop"];
  if (st.contains("horizon") && d.base.stop.horizon != d.horizon)
    throw ConfigError("base.stop.horizon", "value " + std::to_string(d.base.stop.horizon) +
                                               " differs from the sweep's horizon (" + std::to_string(d.horizon) +
                                               "), which every cell uses: set the top-level horizon instead");
  if (st.contains("stop_on_recovery") && d.base.stop.stop_on_recovery != d.early_exit)
    throw ConfigError("base.stop.stop_on_recovery",
                      std::string("value ") + (d.base.stop.stop_on_recovery ? "true" : "false") +
                          " differs from the sweep's early_exit (" + (d.early_exit ? "true" : "false") +
                          "), which every cell uses: set early_exit instead");
}

// the grid must fit a map in memory (about 0.5 kB per cell) and the cell counters: checked
// from the axes' sizes before any value is made or validated
void check_grid_size(const std::vector<AxisSpec>& axes) {
  constexpr size_t kMaxCells = 100000000;
  size_t cells = 1;
  for (const AxisSpec& a : axes) {
    const size_t len = !a.values.empty() ? a.values.size() : a.linspace.count > 0 ? static_cast<size_t>(a.linspace.count) : 1;
    if (cells > kMaxCells / len)
      throw ConfigError("axes", "the grid has more than " + std::to_string(kMaxCells) +
                                    " cells (the product of the axes' sizes); split it into several sweeps");
    cells *= len;
  }
}

// an axis's listed values, or its linspace's, in increasing order; each value once
AxisValues axis_values(const AxisSpec& a, const std::string& where) {
  const bool has_v = !a.values.empty(), has_l = a.linspace.given();
  if (has_v && has_l) throw ConfigError(where, "give exactly one of values or linspace");
  if (!has_v && !has_l) throw ConfigError(where + ".values", "expected a non-empty array of numbers (or a linspace)");
  const LinspaceSpec& l = a.linspace;
  if (has_l && std::isnan(l.start)) throw ConfigError(where + ".linspace.start", "expected a number");
  if (has_l && std::isnan(l.stop)) throw ConfigError(where + ".linspace.stop", "expected a number");
  if (has_l && l.count == 0) throw ConfigError(where + ".linspace.count", "expected an integer >= 1, got nothing");
  const AxisValues v = has_v ? AxisValues::listed(a.values)
                             : AxisValues::linspace(l.start, l.stop, static_cast<size_t>(l.count));
  const size_t rep = v.first_repeat();
  if (rep < v.size())
    throw ConfigError(where + (has_v ? ".values" : ".linspace"),
                      "value " + format_number(v.at(rep)) + (has_v ? " is given twice" : " comes twice (the steps are below the resolution of a double)") +
                          ": an axis takes each value once (its values are sorted in increasing order)");
  return v;
}

// each value must be valid where it goes: the base with it set, as the reader and validate see it
// (listed: the values as the document gives them, to name a bad one by its place there)
void check_axis_values(const Scenario& base, const Axis& ax, const std::vector<double>& listed, const std::string& where) {
  for (const double v : ax.values) {
    Scenario sc = base;
    try {
      set_field(sc, ax.field, v, Check::as_reader);
      validate(sc);
    } catch (const ConfigError& e) {
      const size_t at = static_cast<size_t>(std::find(listed.begin(), listed.end(), v) - listed.begin());
      throw ConfigError(where + (listed.empty() ? ".linspace" : ".values[" + std::to_string(at) + "]"),
                        "value " + format_number(v) + " is invalid for " + e.what());
    }
  }
}

// keep: the value indices to make (a probe of the sweep; nullptr: all of them)
Axis make_axis(const AxisSpec& a, const Scenario& base, size_t k, std::set<std::string>& seen,
               const std::vector<size_t>* keep) {
  const std::string where = "axes[" + std::to_string(k) + "]";
  if (a.path.empty()) throw ConfigError(where + ".path", "expected a field path string");
  Axis ax;
  ax.field = parse_field_path(a.path, where + ".path");
  ax.path = ax.field.text;
  ax.name = a.name.empty() ? ax.path : a.name;
  if (ax.path == "stop.horizon")
    throw ConfigError(where + ".path", "'stop.horizon' is the sweep's top-level horizon, not an axis");
  if (!seen.insert(ax.path).second)
    throw ConfigError(where + ".path", "conflicting axes: '" + ax.path + "' is swept by an earlier axis too");
  const FieldInfo f = find_field(base, ax.field);
  if (!f.numeric)
    throw ConfigError(where + ".path", "no numeric field '" + ax.path + "' in the scenario ('reinit defaults' lists them)");
  ax.unit = f.unit;
  const AxisValues vals = axis_values(a, where);
  if (keep)
    for (size_t i : *keep) ax.values.push_back(vals.at(i));
  else
    ax.values = vals.all();
  check_axis_values(base, ax, a.values, where);
  return ax;
}

// the canonical form; its hash names this sweep in journals and maps
Json echo_of(const SweepConfig& s) {
  Json axes = Json::array();
  for (const Axis& a : s.axes)
    axes.push_back({{"name", a.name}, {"path", a.path}, {"unit", a.unit}, {"values", a.values}});
  return {{"base", to_json(s.base)}, {"axes", axes}, {"horizon", s.horizon}, {"early_exit", s.early_exit}};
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

Grid SweepConfig::grid() const {
  Grid g;
  for (const Axis& a : axes) g.shape.push_back(a.values.size());
  return g;
}

Scenario SweepConfig::scenario_at(const std::vector<int>& which, const std::vector<size_t>& at) const {
  Scenario sc = base;
  for (int pass = 0; pass < 2; ++pass)
    for (size_t n = 0; n < which.size(); ++n) {
      const Axis& ax = axes[static_cast<size_t>(which[n])];
      if (ax.field.is_schedule() == (pass == 1)) set_field(sc, ax.field, ax.values[at[n]]);
    }
  return sc;
}

Scenario SweepConfig::cell_fields(size_t cell) const {
  std::vector<int> all(axes.size());
  std::iota(all.begin(), all.end(), 0);
  Scenario sc = scenario_at(all, coords(cell));
  sc.stop.horizon = horizon;
  sc.stop.stop_on_recovery = early_exit;
  return sc;
}

Json SweepConfig::cell_json(size_t cell) const { return to_json(cell_fields(cell)); }

Scenario SweepConfig::cell_scenario(size_t cell) const {
  const Scenario sc = cell_fields(cell);
  try {
    validate(sc);
  } catch (const ConfigError& e) {  // name the cell and its axis values, then the field
    std::string where = "cell " + std::to_string(cell) + " [";
    const std::vector<size_t> c = coords(cell);
    for (size_t k = 0; k < axes.size(); ++k)
      where += (k ? ", " : "") + axes[k].path + " = " + format_number(axes[k].values[c[k]]);
    throw ConfigError(where + "]" + (e.path().empty() ? "" : "." + e.path()), e.message());
  }
  return sc;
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

namespace {

SweepSpec read_spec(const Json& j) {
  SweepSpec d;
  JsonReader in(j, "");
  visit_fields(d, in);
  in.finish();
  validate_at(d.base, "base");
  check_base_stop(j, d);
  if (d.axes.empty()) throw ConfigError("axes", "expected a non-empty array of axes");
  check_grid_size(d.axes);
  return d;
}

}  // namespace

std::vector<size_t> sweep_shape(const Json& j) {
  const SweepSpec d = read_spec(j);
  std::vector<size_t> shape;
  for (size_t k = 0; k < d.axes.size(); ++k) shape.push_back(axis_values(d.axes[k], "axes[" + std::to_string(k) + "]").size());
  return shape;
}

SweepConfig sweep_from_json(const Json& j, const std::vector<std::vector<size_t>>* keep) {
  const SweepSpec d = read_spec(j);
  SweepConfig s;
  s.base = d.base;
  s.horizon = d.horizon;
  s.early_exit = d.early_exit;
  std::set<std::string> seen;
  for (size_t k = 0; k < d.axes.size(); ++k)
    s.axes.push_back(make_axis(d.axes[k], s.base, k, seen, keep ? &(*keep)[k] : nullptr));
  s.echo = echo_of(s);
  s.hash = fnv1a_hex(s.echo.dump());
  return s;
}

}  // namespace reinit
