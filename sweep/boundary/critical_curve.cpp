#include "sweep/boundary/critical_curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/engine/report.h"
#include "sweep/config/axis_values.h"
#include "sweep/store/shard_merge.h"

namespace reinit {

namespace {

constexpr const char* kFormat = "reinit-critical-curve";

Json value_at(const Axis& a, long k) { return k >= 0 ? Json(a.values[static_cast<size_t>(k)]) : Json(nullptr); }

Json band_json(const Axis& a, const Band& b) {
  return Json{{"from", value_at(a, b.from)},
              {"to", value_at(a, b.to)},
              {"below", value_at(a, b.below)},
              {"above", value_at(a, b.above)},
              {"outcome_below", b.below >= 0 ? Json(outcome_class_name(b.outcome_below)) : Json(nullptr)},
              {"outcome_above", b.above >= 0 ? Json(outcome_class_name(b.outcome_above)) : Json(nullptr)}};
}

// one point: the other axes' values keyed by their paths, then what the search found
Json point_json(const CriticalConfig& cfg, size_t p, const CriticalPoint& r) {
  const SweepConfig& lat = cfg.lattice;
  const Axis& ca = lat.axes[cfg.spec.axis];
  Json j = Json::object();
  const std::vector<size_t> c = lat.coords(cfg.cell(p, 0));
  for (size_t a : cfg.point_axes()) j[lat.axes[a].path] = lat.axes[a].values[c[lat.axes[a].dim]];
  j["status"] = point_status_name(r.status);
  if (r.status == PointStatus::bands) {
    j["bands"] = Json::array();
    for (const Band& b : r.bands) j["bands"].push_back(band_json(ca, b));
  } else {
    j["survived"] = value_at(ca, r.survived);
    j["fell"] = value_at(ca, r.fell);
    j["outcome"] = r.fell >= 0 ? Json(outcome_class_name(r.outcome)) : Json(nullptr);
    j["islands"] = Json::array();
    for (long k : r.islands) j["islands"].push_back(value_at(ca, k));
  }
  j["runs"] = r.runs;
  j["probe_runs"] = r.probe_runs;
  return j;
}

std::string csv_field(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {  // islands: values separated by ';'
    std::string s;
    for (const Json& x : v) s += (s.empty() ? "" : ";") + x.dump();
    return s;
  }
  return v.dump();
}

}  // namespace

// the checksum a curve keeps of point p's result
std::string point_checksum(size_t p, const Json& r) { return fnv1a_hex(Json::array({p, r}).dump()); }

Json point_checksums(const Json& results) {
  Json sums = Json::array();
  for (size_t p = 0; p < results.size(); ++p) sums.push_back(results[p].is_null() ? Json(nullptr) : Json(point_checksum(p, results[p])));
  return sums;
}

// "" or why point r cannot come from a search on this curve's critical axis: a status, an
// outcome or a count a search does not give, or a value off the axis's lattice
class PointCheck {
 public:
  explicit PointCheck(const Json& ca)
      : values_(AxisValues::linspace(ca.at("start").get<double>(), ca.at("stop").get<double>(), ca.at("values").get<size_t>())),
        n_(ca.at("values").get<size_t>()), bands_(ca.at("bands").get<bool>()) {}

  std::string problem(const Json& r) const {
    if (!r.is_object()) return "not an object";
    const Json& st = r.value("status", Json());
    if (!st.is_string()) return "status missing";
    const std::string s = st.get<std::string>();
    if (bands_ != (s == "bands")) return "status '" + s + "' in a " + (bands_ ? "bands" : "boundary") + " search";
    if (s != "bands" && s != "boundary" && s != "all_walk" && s != "fails_at_start") return "unknown status '" + s + "'";
    long long runs = 0, probes = 0;
    if (!integer_in(r.value("runs", Json()), 1, static_cast<long long>(n_), runs)) return "runs not a count of lattice values";
    if (!integer_in(r.value("probe_runs", Json()), 0, runs, probes)) return "probe_runs not within runs";
    if (s == "bands") return bands_problem(r.value("bands", Json()));
    long k_s = -1, k_f = -1;
    std::string bad = lattice(r.value("survived", Json()), k_s, "survived");
    if (bad.empty()) bad = lattice(r.value("fell", Json()), k_f, "fell");
    if (!bad.empty()) return bad;
    const bool need_s = s != "fails_at_start", need_f = s != "all_walk";
    if ((k_s >= 0) != need_s || (k_f >= 0) != need_f) return "survived/fell do not fit status '" + s + "'";
    if (k_s >= 0 && k_f >= 0 && k_f <= k_s) return "fell not above survived";
    if (!fall_class(r.value("outcome", Json()), need_f)) return "outcome not a fall's class";
    const Json& isl = r.value("islands", Json());
    if (!isl.is_array()) return "islands missing";
    for (const Json& v : isl) {
      long k = -1;
      if (!lattice(v, k, "islands").empty() || k <= k_f) return "an island off the lattice or not above fell";
    }
    return "";
  }

 private:
  // v null (k = -1) or a lattice value (its index k)
  std::string lattice(const Json& v, long& k, const char* what) const {
    k = -1;
    if (v.is_null()) return "";
    if (!v.is_number()) return std::string(what) + " not a number";
    const double x = v.get<double>(), lo = values_.at(0), hi = values_.at(n_ - 1);
    const double step = n_ > 1 ? (hi - lo) / static_cast<double>(n_ - 1) : 1.0;
    const long i = std::lround((x - lo) / step);
    if (i < 0 || i >= static_cast<long>(n_) || values_.at(static_cast<size_t>(i)) != x)
      return std::string(what) + " " + format_number(x) + " is not a value of the critical axis's lattice";
    k = i;
    return "";
  }
  static bool fall_class(const Json& o, bool present) {
    if (!present) return o.is_null();
    if (!o.is_string()) return false;
    for (const Json& c : outcome_classes_json())
      if (c == o && o != "walking") return true;
    return false;
  }
  std::string bands_problem(const Json& bands) const {
    if (!bands.is_array()) return "bands missing";
    long prev_to = -1;
    for (const Json& b : bands) {
      if (!b.is_object()) return "a band is not an object";
      long f = -1, t = -1, lo = -1, hi = -1;
      std::string bad = lattice(b.value("from", Json()), f, "from");
      if (bad.empty()) bad = lattice(b.value("to", Json()), t, "to");
      if (bad.empty()) bad = lattice(b.value("below", Json()), lo, "below");
      if (bad.empty()) bad = lattice(b.value("above", Json()), hi, "above");
      if (!bad.empty()) return bad;
      if (f < 0 || t < f || f <= prev_to || (lo >= 0 && lo >= f) || (hi >= 0 && hi <= t)) return "a band's ends out of order";
      if (!fall_class(b.value("outcome_below", Json()), lo >= 0) || !fall_class(b.value("outcome_above", Json()), hi >= 0))
        return "a band's outcomes not a fall's class";
      prev_to = t;
    }
    return "";
  }
  AxisValues values_;
  size_t n_;
  bool bands_;
};

bool is_curve(const Json& doc) { return doc.is_object() && doc.contains("format") && doc["format"] == kFormat; }

Json curve_to_json(const CriticalConfig& cfg, const CriticalRun& r) {
  const SweepConfig& lat = cfg.lattice;
  const CriticalSpec& s = cfg.spec;
  const Axis& ca = lat.axes[s.axis];
  Json j;
  j["format"] = kFormat;
  j["format_version"] = 1;
  j["reinit_version"] = version();
  j["git_commit"] = git_commit();
  j["config_hash"] = cfg.hash;
  j["critical_axis"] = {{"name", ca.name}, {"path", ca.path}, {"unit", ca.unit}, {"start", s.start}, {"stop", s.stop},
                        {"tolerance", s.tolerance}, {"step", (s.stop - s.start) / static_cast<double>(s.intervals)},
                        {"values", s.intervals + 1}, {"probes", s.probes}, {"bands", s.bands}};
  j["axes"] = Json::array();
  Json shape = Json::array();
  for (size_t a : cfg.point_axes()) j["axes"].push_back(lat.echo["axes"][a]);
  for (size_t d = 0; d < lat.dims.size(); ++d)  // the points' dimensions (a group's paths share one)
    if (d != lat.axes[s.axis].dim) shape.push_back(lat.dims[d]);
  j["shape"] = shape;
  j["points"] = cfg.points();
  j["outcome_classes"] = outcome_classes_json();
  j["results"] = Json::array();
  for (size_t p = 0; p < r.points.size(); ++p)
    j["results"].push_back(r.points[p].done ? point_json(cfg, p, r.points[p]) : Json(nullptr));
  j["point_checksums"] = point_checksums(j["results"]);
  set_closing_blocks(j, lat, r.snapshots, r.run, r.sharded ? &r.shard : nullptr, cfg.echo);
  return j;
}

namespace {

double midpoint(const Json& r) {
  if (!r.is_object() || !r.value("survived", Json()).is_number()) return NAN;
  const double lo = r["survived"].get<double>();
  return r.value("fell", Json()).is_number() ? 0.5 * (lo + r["fell"].get<double>()) : lo;
}

}  // namespace

Json curve_dt_check(const Json& curve, const Json& half, double dt) {
  const Json& a = curve.at("results");
  const Json& b = half.at("results");
  Json points = Json::array();
  double worst = 0;
  size_t changed = 0, compared = 0;
  for (size_t p = 0; p < a.size() && p < b.size(); ++p) {
    if (a[p].is_null() || b[p].is_null()) {
      points.push_back(nullptr);
      continue;
    }
    Json q = {{"status_dt2", b[p]["status"]}};
    const bool same = a[p]["status"] == b[p]["status"];
    changed += same ? 0 : 1;
    if (b[p].contains("bands")) {
      q["bands_dt2"] = b[p]["bands"].size();
    } else {
      q["survived_dt2"] = b[p].value("survived", Json());
      q["fell_dt2"] = b[p].value("fell", Json());
      const double shift = midpoint(b[p]) - midpoint(a[p]);
      q["shift"] = std::isfinite(shift) ? Json(shift) : Json(nullptr);
      if (same && std::isfinite(shift)) worst = std::max(worst, std::fabs(shift)), ++compared;
    }
    points.push_back(q);
  }
  const std::string unit = curve["critical_axis"].value("unit", std::string());
  char verdict[240];
  std::snprintf(verdict, sizeof verdict, "boundaries resolved to +-%s %s (the largest shift of %zu points from dt to dt/2)%s",
                format_number(worst).c_str(), unit.c_str(), compared,
                changed ? (", " + std::to_string(changed) + " points changed status").c_str() : "");
  return {{"dt", dt}, {"dt2", dt / 2}, {"checked", "every point's search, again at dt/2"}, {"points", points},
          {"max_shift", worst}, {"status_changed", changed}, {"verdict", verdict}};
}

std::string curve_json_to_csv(const Json& curve) {
  std::ostringstream o;
  const bool bands = curve["critical_axis"]["bands"].get<bool>();
  const char* const point_cols[] = {"survived", "fell", "outcome"};
  const char* const band_cols[] = {"from", "to", "below", "above", "outcome_below", "outcome_above"};
  o << "point";
  for (const Json& a : curve["axes"]) o << "," << a["path"].get<std::string>();
  o << ",status";
  if (bands) {
    o << ",band";
    for (const char* c : band_cols) o << "," << c;
  } else {
    for (const char* c : point_cols) o << "," << c;
  }
  const bool shifts = !bands && curve.contains("numerical") && curve["numerical"].contains("points");
  o << ",runs,probe_runs" << (bands ? "" : ",islands") << (shifts ? ",shift_dt2" : "") << "\n";
  const Json& res = curve["results"];
  for (size_t p = 0; p < res.size(); ++p) {
    const Json& r = res[p];
    if (r.is_null()) continue;
    std::string head = std::to_string(p);
    for (const Json& a : curve["axes"]) head += "," + r[a["path"].get<std::string>()].dump();
    head += "," + r["status"].get<std::string>();
    const std::string tail = "," + r["runs"].dump() + "," + r["probe_runs"].dump();
    if (!bands) {
      o << head;
      for (const char* c : point_cols) o << "," << csv_field(r[c]);
      o << tail << "," << csv_field(r["islands"]);
      if (shifts) {
        const Json& q = curve["numerical"]["points"][p];
        o << "," << (q.is_object() ? csv_field(q.value("shift", Json())) : std::string());
      }
      o << "\n";
      continue;
    }
    if (r["bands"].empty()) o << head << ",," << std::string(5, ',') << tail << "\n";
    for (size_t b = 0; b < r["bands"].size(); ++b) {
      o << head << "," << b;
      for (const char* c : band_cols) o << "," << csv_field(r["bands"][b][c]);
      o << tail << "\n";
    }
  }
  return o.str();
}

Json merge_curves(const std::vector<Json>& shards, const std::vector<std::string>& names, bool mixed_builds) {
  for (size_t s = 0; s < shards.size(); ++s) {
    const Json& j = shards[s];
    if (!is_curve(j)) throw ConfigError(names[s], "format: not a reinit critical curve (shards of one run are merged together)");
    if (!j.contains("results") || !j["results"].is_array() || !j.contains("points") || !j["points"].is_number_unsigned() ||
        j["results"].size() != j["points"].get<size_t>())
      throw ConfigError(names[s], "results: missing or not an array of one entry per point");
  }
  const ShardSet set = check_shard_set(shards, names, "points", mixed_builds);
  Json out = shards[0];
  const size_t n = out["points"].get<size_t>();
  for (size_t s = 0; s < shards.size(); ++s) {
    const Json& j = shards[s];
    if (!j.contains("config") || fnv1a_hex(j["config"].dump()) != j["config_hash"].get<std::string>())
      throw ConfigError(names[s], "config: missing or does not match config_hash (the curve was edited)");
    if (!j.contains("point_checksums") || !j["point_checksums"].is_array() || j["point_checksums"].size() != n)
      throw ConfigError(names[s], "point_checksums: missing, or not one per point");
  }
  const PointCheck check(out.at("critical_axis"));
  for (size_t p = 0; p < n; ++p) {
    const size_t d = set.doc_of[p % static_cast<size_t>(set.count)];
    const Json& r = shards[d]["results"][p];
    const std::string at = "point " + std::to_string(p) + ": ";
    if (!r.is_object()) throw ConfigError(names[d], at + "no result: the shard did not finish");
    if (shards[d]["point_checksums"][p] != Json(point_checksum(p, r)))
      throw ConfigError(names[d], at + "does not match its checksum (the point was edited)");
    const std::string bad = check.problem(r);
    if (!bad.empty()) throw ConfigError(names[d], at + "a result no search gives (" + bad + ")");
    out["results"][p] = r;
  }
  out["point_checksums"] = point_checksums(out["results"]);
  merge_snapshots(out, shards);
  out["run"] = merged_run(shards, set.count);
  return out;
}

}  // namespace reinit
