// reinit calibrate's config: reading, checks (each error names its field and value), the
// echo, and the candidate scenario of a parameter vector (optimizer/calibrate.h)
#include <algorithm>
#include <cmath>
#include <set>

#include "core/io/error.h"
#include "optimizer/calibrate.h"
#include "sweep/config/field_path.h"

namespace reinit {

std::vector<Push> SuccessiveTarget::default_pushes() {
  std::vector<Push> v(3);
  for (int i = 0; i < 3; ++i) {
    v[static_cast<size_t>(i)].force = 500.0;
    v[static_cast<size_t>(i)].duration = 0.1;
    v[static_cast<size_t>(i)].onset.after = OnsetRef::any_bsp;
    v[static_cast<size_t>(i)].onset.index = 4 + i;
    v[static_cast<size_t>(i)].onset.delay = 0.15;
  }
  return v;
}

StopParams SuccessiveTarget::default_stop() {
  StopParams s;
  s.duration = 14.0;
  s.horizon = 12;
  return s;
}

SearchParams SuccessiveTarget::default_search() {
  SearchParams s;
  s.lower = -0.3;
  s.upper = 0.3;
  s.search.maxeval = 200;
  s.search.local_maxeval = 100;
  s.search.starts = 2;
  s.search.maxtime = 600;
  return s;
}

namespace {

// the top level's fields; parameters and search through their own visitors
struct ConfigView {
  CalibrateConfig* c;
};
template <class V> void visit_fields(ConfigView& w, V& v) {
  v.object("scenario", w.c->scenario);
  v.list("parameters", w.c->parameters);
  v.object("targets", w.c->targets);
  cal::Search s{&w.c->search};
  v.object("search", s);
  v.object("evaluation", w.c->evaluation);
}

// an error of a nested check renamed under `prefix` ("scenario." -> "targets.successive.")
[[noreturn]] void rethrow_under(const ConfigError& e, const std::string& prefix, const std::string& strip = "") {
  std::string p = e.path();
  if (!strip.empty() && p.rfind(strip, 0) == 0) p = p.substr(strip.size());
  throw ConfigError(p.empty() ? prefix.substr(0, prefix.size() - 1) : prefix + p, e.message());
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// the comma-separated paths of a parameter, each a numeric model field
std::vector<FieldPath> param_paths(const Scenario& base, const CalParam& p, const std::string& where) {
  std::vector<FieldPath> out;
  size_t from = 0;
  while (from <= p.path.size()) {
    const size_t comma = std::min(p.path.find(',', from), p.path.size());
    const std::string one = trim(p.path.substr(from, comma - from));
    if (one.empty()) throw ConfigError(where, "empty path in '" + p.path + "'");
    const FieldPath fp = parse_field_path(one, where);
    if (fp.tokens.empty() || fp.tokens[0].key != "model")
      throw ConfigError(where, "'" + one + "' is not a model parameter (a path under model.)");
    bool numeric = false;
    try {
      numeric = find_field(base, fp).numeric;
    } catch (const ConfigError&) {
    }
    if (!numeric) throw ConfigError(where, "'" + one + "' names no numeric field ('reinit defaults' lists them)");
    out.push_back(fp);
    from = comma + 1;
  }
  return out;
}

// a numeric field's value in the scenario, read through its JSON form
double field_value(const Scenario& sc, const FieldPath& p) {
  Json j = to_json(sc);
  const Json* e = &j;
  for (const FieldPath::Token& t : p.tokens) e = t.key.empty() ? &e->at(t.index) : &e->at(t.key);
  return e->get<double>();
}

// the value a field takes for the parameter value v
double field_at(const Scenario& base, const CalParam& p, const FieldPath& fp, double v) {
  return p.scale ? v * field_value(base, fp) : v;
}

void check_parameter(const Scenario& base, CalParam& p, size_t i, std::set<std::string>& seen) {
  const std::string at = "parameters[" + std::to_string(i) + "]";
  const std::vector<FieldPath> paths = param_paths(base, p, at + ".path");
  for (const FieldPath& fp : paths)
    if (!seen.insert(fp.text).second) throw ConfigError(at + ".path", "'" + fp.text + "' is searched twice");
  if (!(p.lower < p.upper))
    throw ConfigError(at + ".upper", "value " + format_number(p.upper) + " is not above lower (" + format_number(p.lower) + ")");
  if (p.scale && !(p.lower > 0)) throw ConfigError(at + ".lower", "a scale must be above 0, got " + format_number(p.lower));
  for (const auto& [end, v] : {std::pair{".lower", p.lower}, std::pair{".upper", p.upper}})
    for (const FieldPath& fp : paths) {
      Scenario sc = base;
      try {
        set_field(sc, fp, field_at(base, p, fp, v), Check::as_reader);
      } catch (const ConfigError& e) {
        throw ConfigError(at + end, "value " + format_number(v) + " sets " + fp.text + " to " +
                                        format_number(field_at(base, p, fp, v)) + ", refused: " + e.message());
      }
    }
  if (std::isnan(p.start)) {
    p.start = std::clamp(p.scale ? 1.0 : field_value(base, paths[0]), p.lower, p.upper);
  } else if (!(p.start >= p.lower && p.start <= p.upper)) {
    throw ConfigError(at + ".start", "value " + format_number(p.start) + " is outside [lower, upper] = [" +
                                         format_number(p.lower) + ", " + format_number(p.upper) + "]");
  }
  if (p.name.empty()) p.name = p.path;
}

void check_targets(const CalibrateConfig& c) {
  const CalTargets& t = c.targets;
  if (t.speed.min >= t.speed.max)
    throw ConfigError("targets.speed.max", "value " + format_number(t.speed.max) + " is not above min (" +
                                               format_number(t.speed.min) + ")");
  if (t.critical_push.phases.empty()) throw ConfigError("targets.critical_push.phases", "at least one onset phase");
  if (t.critical_push.tolerance > t.critical_push.max)
    throw ConfigError("targets.critical_push.tolerance", "value " + format_number(t.critical_push.tolerance) + " is above max");
  if (t.phi_c_gain.lower >= t.phi_c_gain.upper)
    throw ConfigError("targets.phi_c_gain.upper", "value " + format_number(t.phi_c_gain.upper) + " is not above lower (" +
                                                      format_number(t.phi_c_gain.lower) + ")");
  if (t.phi_c_gain.tolerance > t.phi_c_gain.max)
    throw ConfigError("targets.phi_c_gain.tolerance", "value " + format_number(t.phi_c_gain.tolerance) + " is above max");
  if (t.critical_push.weight + t.torques.weight + t.speed.weight + t.phi_c_gain.weight + t.successive.weight <= 0)
    throw ConfigError("targets", "every weight is 0: nothing to calibrate");
  if (t.successive.weight > 0) {
    OptimizeConfig oc;
    oc.scenario = candidate_scenario(c, {});
    oc.scenario.pushes = t.successive.pushes;
    oc.scenario.stop = t.successive.stop;
    oc.optimize = t.successive.optimize;
    try {
      validate(oc);
    } catch (const ConfigError& e) {
      rethrow_under(e, "targets.successive.", "scenario.");
    }
  }
}

}  // namespace

Scenario candidate_scenario(const CalibrateConfig& c, const std::vector<double>& x) {
  Scenario sc = c.scenario;
  sc.pushes.clear();
  sc.phi_c_schedule.values.clear();
  sc.start = StartKind::snapshot;
  for (size_t i = 0; i < x.size() && i < c.parameters.size(); ++i) {
    const CalParam& p = c.parameters[i];
    for (const FieldPath& fp : param_paths(c.scenario, p, "parameters[" + std::to_string(i) + "].path"))
      set_field(sc, fp, field_at(c.scenario, p, fp, x[i]));
  }
  return sc;
}

CalibrateConfig calibrate_config_from_json(const Json& j) {
  CalibrateConfig c;
  ConfigView view{&c};
  JsonReader r(j, "");
  visit_fields(view, r);
  r.finish();
  try {
    validate(c.scenario);
    pin_snapshot_file(c.scenario);
  } catch (const ConfigError& e) {
    rethrow_under(e, "scenario.");
  }
  if (c.parameters.empty()) throw ConfigError("parameters", "at least one parameter to search");
  std::set<std::string> seen;
  for (size_t i = 0; i < c.parameters.size(); ++i) check_parameter(c.scenario, c.parameters[i], i, seen);
  check_targets(c);
  try {
    opt::validate(c.search);
  } catch (const ConfigError& e) {
    rethrow_under(e, "search.");
  }
  return c;
}

Json calibrate_config_to_json(const CalibrateConfig& c) {
  CalibrateConfig copy = c;
  ConfigView view{&copy};
  JsonWriter w;
  visit_fields(view, w);
  return w.take();
}

}  // namespace reinit
