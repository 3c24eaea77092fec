#include "sweep/config/grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>

#include "core/model/phi_policy.h"
#include "core/model/push_process.h"
#include "sweep/config/axis_values.h"
#include "sweep/sampling/sobol.h"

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

// an axis entry's parts the field reader does not take: a group's paths, names and points,
// a sampled axis's distribution (kept as written, read by sweep/sampling/distribution)
struct EntryExtra {
  std::vector<std::string> paths, names;
  std::vector<std::vector<double>> points;
  bool group = false;
  Json dist;  // null: none
};

struct SweepSpec {
  Scenario base;
  std::vector<AxisSpec> axes;
  std::vector<EntryExtra> extra;  // one per axis entry
  int horizon = 10;
  bool early_exit = true;
  bool sampled = false;
  SampleSpec sample;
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
  v.object("sample", s.sample);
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
// from the entries' sizes before any value is made or validated (a sample's n is read in range)
void check_grid_size(const SweepSpec& d) {
  constexpr size_t kMaxCells = 100000000;
  size_t cells = 1;
  for (size_t k = 0; k < d.axes.size() && !d.sampled; ++k) {
    const AxisSpec& a = d.axes[k];
    size_t len = !a.values.empty() ? a.values.size() : a.linspace.count > 0 ? static_cast<size_t>(a.linspace.count) : 1;
    if (d.extra[k].group) len = std::max<size_t>(1, d.extra[k].points.size());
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


// the field an axis path names, checked: numeric, not the horizon, not swept twice
Axis axis_for_path(const std::string& path, const std::string& name, const Scenario& base, const std::string& where,
                   std::set<std::string>& seen) {
  if (path.empty()) throw ConfigError(where, "expected a field path string");
  Axis ax;
  ax.field = parse_field_path(path, where);
  ax.path = ax.field.text;
  ax.name = name.empty() ? ax.path : name;
  if (ax.path == "stop.horizon")
    throw ConfigError(where, "'stop.horizon' is the sweep's top-level horizon, not an axis");
  if (!seen.insert(ax.path).second)
    throw ConfigError(where, "conflicting axes: '" + ax.path + "' is swept by an earlier axis too");
  const FieldInfo f = find_field(base, ax.field);
  if (!f.numeric)
    throw ConfigError(where, "no numeric field '" + ax.path + "' in the scenario ('reinit defaults' lists them)");
  ax.unit = f.unit;
  return ax;
}

// keep: the value indices to make (a probe of the sweep; nullptr: all of them)
Axis make_axis(const AxisSpec& a, const Scenario& base, size_t k, std::set<std::string>& seen,
               const std::vector<size_t>* keep) {
  const std::string where = "axes[" + std::to_string(k) + "]";
  Axis ax = axis_for_path(a.path, a.name, base, where + ".path", seen);
  const AxisValues vals = axis_values(a, where);
  if (keep)
    for (size_t i : *keep) ax.values.push_back(vals.at(i));
  else
    ax.values = vals.all();
  check_axis_values(base, ax, a.values, where);
  return ax;
}

// each value of one of a group's paths, set alone on the base, must be valid there
void check_point_values(const Scenario& base, const Axis& ax, const std::vector<size_t>& at, const std::string& where) {
  for (size_t i = 0; i < ax.values.size(); ++i) {
    Scenario sc = base;
    try {
      set_field(sc, ax.field, ax.values[i], Check::as_reader);
      validate(sc);
    } catch (const ConfigError& e) {
      throw ConfigError(where + ".points[" + std::to_string(at[i]) + "]",
                        "value " + format_number(ax.values[i]) + " is invalid for " + e.what());
    }
  }
}

// a group's axes, one per path, each holding its column of the points (a grid: those keep
// names; a sample: all of them, drawn by index later)
std::vector<Axis> make_group(const EntryExtra& e, const Scenario& base, size_t k, int group, std::set<std::string>& seen,
                             const std::vector<size_t>* keep) {
  const std::string where = "axes[" + std::to_string(k) + "]";
  std::vector<size_t> at(e.points.size());
  for (size_t i = 0; i < at.size(); ++i) at[i] = i;
  if (keep) at = *keep;
  std::vector<Axis> out;
  for (size_t p = 0; p < e.paths.size(); ++p) {
    Axis ax = axis_for_path(e.paths[p], e.names.empty() ? "" : e.names[p], base,
                            where + ".paths[" + std::to_string(p) + "]", seen);
    ax.group = group;
    for (size_t i : at) ax.values.push_back(e.points[i][p]);
    check_point_values(base, ax, at, where);
    out.push_back(std::move(ax));
  }
  return out;
}

// a sampled axis: its field and distribution (values drawn once the echo is made)
Axis make_sampled_axis(const AxisSpec& a, const EntryExtra& e, const Scenario& base, size_t k, std::set<std::string>& seen) {
  const std::string where = "axes[" + std::to_string(k) + "]";
  Axis ax = axis_for_path(a.path, a.name, base, where + ".path", seen);
  distribution_from_json(e.dist, where);  // checked here, read again from the echo
  return ax;
}

// the numbers of one point of a group: as many as the group has paths
std::vector<double> point_of(const Json& v, size_t paths, const std::string& where) {
  if (!v.is_array() || v.size() != paths)
    throw ConfigError(where, "expected " + std::to_string(paths) + " numbers (one per path), got " + v.dump().substr(0, 60));
  std::vector<double> p;
  for (const Json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) throw ConfigError(where, "expected numbers, got " + x.dump());
    p.push_back(x.get<double>());
  }
  return p;
}

std::vector<std::string> strings_of(const Json& v, const std::string& where) {
  if (!v.is_array() || v.empty()) throw ConfigError(where, "expected a non-empty array of strings, got " + v.dump().substr(0, 60));
  std::vector<std::string> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) throw ConfigError(where + "[" + std::to_string(i) + "]", "expected a string, got " + v[i].dump());
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

// an axis entry's group (paths, names, points) and distribution, taken out of a (the reader
// reads the rest)
EntryExtra take_entry_extra(Json& a, const std::string& where) {
  EntryExtra e;
  for (const char* kind : {"uniform", "normal", "log_uniform", "choice"})
    if (a.contains(kind)) {
      if (e.dist.is_null()) e.dist = Json::object();
      e.dist[kind] = a[kind];
      a.erase(kind);
    }
  e.group = a.contains("paths") || a.contains("points") || a.contains("names");
  if (!e.group) return e;
  if (!a.contains("paths")) throw ConfigError(where + ".paths", "expected the group's field paths (\"paths\": [p1, p2, ...])");
  if (!a.contains("points")) throw ConfigError(where + ".points", "expected the group's points (\"points\": [[a1, b1], ...])");
  e.paths = strings_of(a["paths"], where + ".paths");
  if (a.contains("names")) {
    e.names = strings_of(a["names"], where + ".names");
    if (e.names.size() != e.paths.size())
      throw ConfigError(where + ".names", "expected " + std::to_string(e.paths.size()) + " names (one per path), got " + std::to_string(e.names.size()));
  }
  const Json& pts = a["points"];
  if (!pts.is_array() || pts.empty()) throw ConfigError(where + ".points", "expected a non-empty array of points, got " + pts.dump().substr(0, 60));
  for (size_t i = 0; i < pts.size(); ++i) e.points.push_back(point_of(pts[i], e.paths.size(), where + ".points[" + std::to_string(i) + "]"));
  for (const char* k : {"paths", "points", "names"}) a.erase(k);
  return e;
}

// the document with every axis entry's group and distribution parts set aside into extra
Json take_extras(const Json& j, std::vector<EntryExtra>& extra) {
  if (!j.is_object() || !j.contains("axes") || !j["axes"].is_array()) return j;
  Json doc = j;
  for (size_t k = 0; k < doc["axes"].size(); ++k) {
    Json& a = doc["axes"][k];
    extra.push_back(a.is_object() ? take_entry_extra(a, "axes[" + std::to_string(k) + "]") : EntryExtra{});
  }
  return doc;
}

// a grid entry gives values, a linspace or a group; a sampled one a distribution or a group
void check_entry_kind(const SweepSpec& d, size_t k) {
  const std::string where = "axes[" + std::to_string(k) + "]";
  const AxisSpec& a = d.axes[k];
  const EntryExtra& e = d.extra[k];
  const std::string dist = e.dist.is_null() ? "" : e.dist.begin().key();
  const char* grid_key = !a.values.empty() ? "values" : a.linspace.given() ? "linspace" : nullptr;
  if (e.group) {
    if (!a.path.empty()) throw ConfigError(where + ".path", "a group names its fields in \"paths\", not \"path\"");
    if (grid_key) throw ConfigError(where + "." + grid_key, "a group gives its values as \"points\"");
    if (!dist.empty()) throw ConfigError(where + "." + dist, "a group draws its points by index: no distribution");
    if (!a.name.empty()) throw ConfigError(where + ".name", "a group names its paths in \"names\"");
  } else if (d.sampled) {
    if (grid_key)
      throw ConfigError(where + "." + grid_key, std::string("a sampled sweep (\"sample\") draws its axes: give uniform, normal, log_uniform or ") +
                                                    "choice (or paths + points) instead of " + grid_key);
    if (dist.empty()) throw ConfigError(where, "expected one of uniform, normal, log_uniform, choice (the sweep has a \"sample\")");
  } else if (!dist.empty()) {
    throw ConfigError(where + "." + dist, "a distribution needs the sweep-level \"sample\": {\"n\": N, \"seed\": S, \"method\": \"random\" | \"sobol\"}");
  }
}

// a sampled sweep's cells: every axis's values drawn from the echo (as a map's reader
// redraws them), each checked against its field
void draw_sample(SweepConfig& s, const SweepSpec& d) {
  s.dims = {static_cast<size_t>(s.sample.n)};
  const std::vector<SampledAxis> sa = sampled_axes_from_echo(s.echo);
  for (size_t ax = 0; ax < s.axes.size(); ++ax) {
    Axis& a = s.axes[ax];
    a.values = draw_values(s.sample, sa[ax]);
    const size_t k = sa[ax].entry;
    if (d.extra[k].group) continue;  // its points were checked
    const std::string where = "axes[" + std::to_string(k) + "]." + d.extra[k].dist.begin().key();
    for (size_t i = 0; i < a.values.size(); ++i) {
      Scenario sc = s.base;
      try {
        set_field(sc, a.field, a.values[i], Check::as_reader);
        validate(sc);
      } catch (const ConfigError& e) {
        throw ConfigError(where, "value " + format_number(a.values[i]) + " drawn for cell " + std::to_string(i) +
                                     " is invalid for " + e.what());
      }
    }
  }
}

// the canonical form; its hash names this sweep in journals and maps. A grid axis holds its
// values, a sampled one its distribution; a group's paths each hold "group" and their column
Json echo_of(const SweepConfig& s, const SweepSpec& d) {
  Json axes = Json::array();
  for (const Axis& a : s.axes) {
    Json e = {{"name", a.name}, {"path", a.path}, {"unit", a.unit}};
    if (a.group >= 0) e["group"] = a.group;
    if (!s.sampled) e["values"] = a.values;
    axes.push_back(std::move(e));
  }
  for (size_t k = 0, ax = 0; k < d.axes.size(); ++k) {  // a sample's distributions and points
    const EntryExtra& x = d.extra[k];
    const size_t n = x.group ? x.paths.size() : 1;
    for (size_t p = 0; p < n && s.sampled; ++p) {
      if (x.group) axes[ax + p]["points"] = s.axes[ax + p].values;
      else axes[ax + p].update(distribution_from_json(x.dist, "").to_json());
    }
    ax += n;
  }
  Json echo = {{"base", to_json(s.base)}, {"axes", axes}, {"horizon", s.horizon}, {"early_exit", s.early_exit}};
  if (s.sampled) echo["sample"] = s.sample.to_json();
  return echo;
}

}  // namespace


Grid SweepConfig::grid() const {
  Grid g;
  g.shape = dims;
  return g;
}

bool SweepConfig::plain_grid() const {
  if (sampled) return false;
  for (size_t k = 0; k < axes.size(); ++k)
    if (axes[k].group >= 0 || axes[k].dim != k) return false;
  return true;
}

double SweepConfig::value(size_t axis, size_t cell) const {
  const Axis& a = axes[axis];
  return a.values[sampled ? cell : coords(cell)[a.dim]];
}

std::vector<int> SweepConfig::dims_of(const std::vector<int>& which) const {
  std::set<int> d;
  for (int a : which) d.insert(static_cast<int>(axes[static_cast<size_t>(a)].dim));
  return {d.begin(), d.end()};
}

Scenario SweepConfig::scenario_at(const std::vector<int>& which, size_t cell) const {
  Scenario sc = base;
  const std::vector<size_t> c = sampled ? std::vector<size_t>{cell} : coords(cell);
  for (int pass = 0; pass < 2; ++pass)
    for (int k : which) {
      const Axis& ax = axes[static_cast<size_t>(k)];
      if (ax.field.is_schedule() == (pass == 1)) set_field(sc, ax.field, ax.values[c[ax.dim]]);
    }
  return sc;
}

Scenario SweepConfig::cell_fields(size_t cell) const {
  std::vector<int> all(axes.size());
  std::iota(all.begin(), all.end(), 0);
  Scenario sc = scenario_at(all, cell);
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
    for (size_t k = 0; k < axes.size(); ++k)
      where += (k ? ", " : "") + axes[k].path + " = " + format_number(value(k, cell));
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
  Json doc = take_extras(j, d.extra);  // the axes' group and distribution parts, set aside
  if (doc.is_object() && doc.contains("base")) {  // the scenario's short forms, as reinit simulate reads them
    try {
      normalise_push_process(doc["base"]);
      normalise_phi_policy(doc["base"]);
    } catch (const ConfigError& e) {
      throw ConfigError("base." + e.path(), e.message());
    }
  }
  JsonReader in(doc, "");
  visit_fields(d, in);
  in.finish();
  d.sampled = j.contains("sample");
  validate_at(d.base, "base");
  pin_snapshot_file(d.base, "base.");
  check_base_stop(j, d);
  if (d.axes.empty()) throw ConfigError("axes", "expected a non-empty array of axes");
  if (d.sampled && d.sample.n == 0) throw ConfigError("sample.n", "expected an integer >= 1 (the number of cells), got nothing");
  for (size_t k = 0; k < d.axes.size(); ++k) check_entry_kind(d, k);
  if (d.sampled && d.sample.method == SampleMethod::sobol && d.axes.size() > static_cast<size_t>(kSobolDims))
    throw ConfigError("sample.method", "sobol draws at most " + std::to_string(kSobolDims) + " axis entries (dimensions), this sweep has " +
                                           std::to_string(d.axes.size()) + ": use \"random\" or fewer axes");
  check_grid_size(d);
  return d;
}

}  // namespace

std::vector<size_t> sweep_shape(const Json& j) {
  const SweepSpec d = read_spec(j);
  if (d.sampled) return {static_cast<size_t>(d.sample.n)};
  std::vector<size_t> shape;
  for (size_t k = 0; k < d.axes.size(); ++k)
    shape.push_back(d.extra[k].group ? d.extra[k].points.size() : axis_values(d.axes[k], "axes[" + std::to_string(k) + "]").size());
  return shape;
}

SweepConfig sweep_from_json(const Json& j, const std::vector<std::vector<size_t>>* keep) {
  const SweepSpec d = read_spec(j);
  SweepConfig s;
  s.base = d.base;
  s.horizon = d.horizon;
  s.early_exit = d.early_exit;
  s.sampled = d.sampled;
  s.sample = d.sample;
  std::set<std::string> seen;
  int groups = 0;
  for (size_t k = 0; k < d.axes.size(); ++k) {
    const std::vector<size_t>* kk = keep && !d.sampled ? &(*keep)[k] : nullptr;
    std::vector<Axis> made;
    if (d.extra[k].group) made = make_group(d.extra[k], s.base, k, groups++, seen, kk);
    else if (d.sampled) made.push_back(make_sampled_axis(d.axes[k], d.extra[k], s.base, k, seen));
    else made.push_back(make_axis(d.axes[k], s.base, k, seen, kk));
    for (Axis& a : made) a.dim = d.sampled ? 0 : s.dims.size();
    if (!d.sampled) s.dims.push_back(made[0].values.size());
    for (Axis& a : made) s.axes.push_back(std::move(a));
  }
  s.echo = echo_of(s, d);
  s.hash = fnv1a_hex(s.echo.dump());
  if (s.sampled) draw_sample(s, d);
  return s;
}

}  // namespace reinit
