// reinit mfpt's report: Kaplan-Meier estimates from the records, the document, its CSV and
// the merge of shard documents.
#include <algorithm>
#include <cmath>

#include "core/engine/report.h"
#include "core/model/outcome.h"
#include "core/physics/lanes.h"
#include "sweep/random/mfpt.h"
#include "sweep/random/survival_km.h"
#include "sweep/run/runner.h"
#include "sweep/store/shard_merge.h"

namespace reinit {

namespace {

Json interval_json(const Interval& r, double tau, bool restricted) {
  return Json{{"estimate", r.estimate}, {"ci95", Json{r.lo, r.hi}}, {"se", r.se}, {"restricted_to", tau},
              {"restricted", restricted}};
}

Json survival_json(const std::vector<KmPoint>& curve, int max_steps) {
  Json k = Json::array(), s = Json::array(), lo = Json::array(), hi = Json::array(), n = Json::array();
  for (int step = 0; step <= max_steps; ++step) {
    const KmPoint p = survival_at(curve, step);
    k.push_back(step), s.push_back(p.s), lo.push_back(p.lo), hi.push_back(p.hi), n.push_back(p.at_risk);
  }
  return Json{{"steps", k}, {"s", s}, {"lo", lo}, {"hi", hi}, {"at_risk", n}};
}

}  // namespace

Json mfpt_estimates(const std::vector<MfptRecord>& done, int max_steps) {
  std::vector<Observation> by_steps, by_seconds;
  bool censored = false;
  double tau_s = 0;
  Json classes = Json::object();
  for (int c = 0; c < 4; ++c) classes[outcome_name(static_cast<Outcome>(c))] = 0;
  for (const MfptRecord& r : done) {
    by_steps.push_back({static_cast<double>(r.steps), !r.censored()});
    by_seconds.push_back({r.seconds, !r.censored()});
    censored = censored || r.censored();
    tau_s = std::max(tau_s, r.seconds);
    classes[outcome_name(r.outcome)] = classes[outcome_name(r.outcome)].get<int>() + 1;
  }
  const std::vector<KmPoint> ks = kaplan_meier(by_steps), kt = kaplan_meier(by_seconds);
  // both restricted to the longest time observed: past it nobody is at risk and the curve
  // estimates nothing (with runs censored at max_steps that is max_steps itself)
  int tau_k = 0;
  for (const MfptRecord& r : done) tau_k = std::max(tau_k, r.steps);
  Json steps = interval_json(restricted_mean(ks, tau_k), tau_k, censored);
  if (censored && tau_k < max_steps)
    steps["short_follow_up"] = "no run was observed past " + std::to_string(tau_k) + " steps (stop.duration ended the "
                               "walking runs before max_steps " + std::to_string(max_steps) + "): restricted to " +
                               std::to_string(tau_k) + " steps";
  return Json{{"estimator", "Kaplan-Meier restricted mean survival time, Greenwood variance (docs/random_pushes.md)"},
              {"mfpt_steps", steps},
              {"mfpt_seconds", interval_json(restricted_mean(kt, tau_s), tau_s, censored)},
              {"survival", survival_json(ks, max_steps)},
              {"fall_classes", classes},
              {"realisations_done", done.size()}};
}

Json mfpt_to_json(const MfptConfig& cfg, const MfptRun& r) {
  std::vector<MfptRecord> done;
  Json recs = Json::array();
  for (const MfptRecord& m : r.records)
    if (m.done) done.push_back(m), recs.push_back(record_to_json(m));
  Json doc = Json{{"kind", "reinit-mfpt"}, {"config", cfg.echo}, {"config_hash", cfg.hash},
                  {"realisations", static_cast<size_t>(cfg.realisations)}};
  doc["reinit_version"] = version();
  doc["git_commit"] = git_commit();
  doc.update(mfpt_estimates(done, cfg.sc.push_process.max_steps));
  doc["snapshot"] = r.snapshot;
  doc["run"] = Json{{"threads", r.threads},
                    {"shard", r.sharded ? Json{{"index", r.shard.index}, {"count", r.shard.count}} : Json(nullptr)},
                    {"cells_run", r.run},
                    {"cells_resumed", r.resumed},
                    {"wall_time_s", r.wall_time_s},
                    {"realisations_per_s", r.wall_time_s > 0 ? static_cast<double>(r.run) / r.wall_time_s : 0.0},
                    {"peak_rss_mb", peak_rss_mb()},
                    {"rk4_steps", r.rk4_steps},
                    {"engine", r.engine},
                    {"simd", simd_target()}};
  Json sums = Json::array();
  for (const Json& j : recs) sums.push_back(record_checksum(j));
  doc["records"] = recs;
  doc["record_checksums"] = sums;
  return doc;
}

std::string mfpt_csv(const Json& doc) {
  std::string t = "index,steps,seconds,outcome,censored,pushes,push_bsps,push_onsets,push_forces,push_durations,push_directions,phi_c\n";
  for (const Json& r : doc["records"]) {
    std::string cols[5];
    for (const Json& p : r["pushes"]) {
      const std::string sep = cols[0].empty() ? "" : " ";
      cols[0] += sep + p["bsp"].dump(), cols[1] += sep + p["onset"].dump(), cols[2] += sep + p["force"].dump();
      cols[3] += sep + p["duration"].dump(), cols[4] += sep + p["direction"].get<std::string>();
    }
    t += r["index"].dump() + "," + r["steps"].dump() + "," + r["seconds"].dump() + "," + r["outcome"].get<std::string>() + "," +
         r["censored"].dump() + "," + std::to_string(r["pushes"].size());
    for (const std::string& c : cols) t += "," + c;
    std::string phis;
    for (const Json& v : r["phi_c"]) phis += (phis.empty() ? "" : " ") + v.dump();
    t += "," + phis + "\n";
  }
  return t;
}

bool is_mfpt(const Json& doc) { return doc.is_object() && doc.contains("kind") && doc["kind"] == "reinit-mfpt"; }

namespace {

// a shard's config: its config against config_hash, read back as an mfpt config
MfptConfig shard_config(const Json& doc, const std::string& path) {
  if (!doc.contains("config") || !doc["config"].is_object() || !doc.contains("config_hash") || !doc["config_hash"].is_string())
    throw ConfigError(path, "config, config_hash: missing");
  if (fnv1a_hex(doc["config"].dump()) != doc["config_hash"].get<std::string>())
    throw ConfigError(path, "config: does not match config_hash " + doc["config_hash"].get<std::string>() + " (the report was edited)");
  const Json& c = doc["config"];
  try {
    Json flat = c.at("scenario");
    flat["realisations"] = c.at("realisations");
    flat["seed"] = c.at("seed");
    if (flat.contains("push_process") && flat["push_process"].is_object())  // both set by reinit mfpt
      for (const char* k : {"seed", "realisation"}) flat["push_process"].erase(k);
    return mfpt_from_json(flat);
  } catch (const std::exception& e) {
    throw ConfigError(path, std::string("config: not an mfpt config (") + e.what() + ")");
  }
}

}  // namespace

Json merge_mfpt(const std::vector<Json>& docs, const std::vector<std::string>& paths, bool allow_mixed) {
  const ShardSet set = check_shard_set(docs, paths, "realisations", allow_mixed);
  const size_t R = docs[0]["realisations"].get<size_t>();
  std::vector<MfptRecord> recs(R);
  for (size_t s = 0; s < docs.size(); ++s) {
    if (!is_mfpt(docs[s]) || !docs[s].contains("records") || !docs[s]["records"].is_array())
      throw ConfigError(paths[s], "not a reinit mfpt document (kind, records)");
    const MfptConfig cfg = shard_config(docs[s], paths[s]);
    const Json& records = docs[s]["records"];
    const Json* sums = docs[s].contains("record_checksums") ? &docs[s]["record_checksums"] : nullptr;
    if (!sums || !sums->is_array() || sums->size() != records.size())
      throw ConfigError(paths[s], "record_checksums: missing, or not one per record");
    const int idx = docs[s]["run"]["shard"]["index"].get<int>();
    for (size_t k = 0; k < records.size(); ++k) {
      const Json& j = records[k];
      const Json& ix = j.is_object() ? j.value("index", Json()) : Json();
      const std::string at = "records[" + std::to_string(k) + "]" + (ix.is_number_integer() ? " (realisation " + ix.dump() + ")" : "") + ": ";
      if ((*sums)[k] != Json(record_checksum(j)))
        throw ConfigError(paths[s], at + "does not match its checksum (the record was edited)");
      MfptRecord r;
      try {
        r = record_from_json(j);
      } catch (const std::exception& e) {
        throw ConfigError(paths[s], at + e.what());
      }
      if (r.index < 0 || static_cast<size_t>(r.index) >= R || r.index % set.count != idx || recs[static_cast<size_t>(r.index)].done)
        throw ConfigError(paths[s], at + "realisation " + std::to_string(r.index) + " is not one of shard " +
                                        std::to_string(idx) + "/" + std::to_string(set.count) + " (or is given twice)");
      const std::string bad = record_problem(r, cfg);
      if (!bad.empty()) throw ConfigError(paths[s], at + "a value no run of its config gives (" + bad + ")");
      recs[static_cast<size_t>(r.index)] = r;
    }
  }
  std::vector<MfptRecord> done;
  Json out = docs[0], all = Json::array(), sums = Json::array();
  for (size_t i = 0; i < R; ++i) {
    const MfptRecord& r = recs[i];
    if (!r.done)
      throw ConfigError(paths[set.doc_of[i % static_cast<size_t>(set.count)]],
                        "records: realisation " + std::to_string(i) + " is missing (every realisation 0.." +
                            std::to_string(R - 1) + " must be in its shard exactly once; did the shard finish?)");
    done.push_back(r), all.push_back(record_to_json(r)), sums.push_back(record_checksum(all.back()));
  }
  const int max_steps = out["config"]["scenario"]["push_process"]["max_steps"].get<int>();
  out.update(mfpt_estimates(done, max_steps));
  out["run"] = merged_run(docs, set.count);
  out["records"] = all;
  out["record_checksums"] = sums;
  return out;
}

}  // namespace reinit
