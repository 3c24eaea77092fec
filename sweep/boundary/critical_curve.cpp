#include "sweep/boundary/critical_curve.h"

#include <sstream>

#include "core/engine/report.h"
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
  for (size_t a : cfg.point_axes()) j[lat.axes[a].path] = lat.axes[a].values[c[a]];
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
  for (size_t a : cfg.point_axes()) {
    j["axes"].push_back(lat.echo["axes"][a]);
    shape.push_back(lat.axes[a].values.size());
  }
  j["shape"] = shape;
  j["points"] = cfg.points();
  j["outcome_classes"] = outcome_classes_json();
  j["results"] = Json::array();
  for (size_t p = 0; p < r.points.size(); ++p)
    j["results"].push_back(r.points[p].done ? point_json(cfg, p, r.points[p]) : Json(nullptr));
  set_closing_blocks(j, lat, r.snapshots, r.run, r.sharded ? &r.shard : nullptr, cfg.echo);
  return j;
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
  o << ",runs,probe_runs" << (bands ? "" : ",islands") << "\n";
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
      o << tail << "," << csv_field(r["islands"]) << "\n";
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
  for (size_t p = 0; p < n; ++p) {
    const size_t d = set.doc_of[p % static_cast<size_t>(set.count)];
    const Json& r = shards[d]["results"][p];
    if (!r.is_object()) throw ConfigError(names[d], "point " + std::to_string(p) + " has no result: the shard did not finish");
    out["results"][p] = r;
  }
  merge_snapshots(out, shards);
  out["run"] = merged_run(shards, set.count);
  return out;
}

}  // namespace reinit
