#include "sweep/store/shard_merge.h"

#include <algorithm>

namespace reinit {

void check_shard_fields(const Json& j, const std::string& nm, const char* size_field) {
  auto need = [&](bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw ConfigError(nm, field + ": " + what);
  };
  need(j.contains("config_hash") && j["config_hash"].is_string(), "config_hash", "missing or not a string");
  need(j.contains(size_field) && j[size_field].is_number_unsigned(), size_field, "missing or not a count");
  need(j.contains("run") && j["run"].is_object(), "run", "missing");
  const Json& run = j["run"];
  need(run.contains("shard") && run["shard"].is_object(), "run.shard", "not a shard document (made without --shard I/N)");
  for (const char* k : {"index", "count"}) {
    const Json& v = run["shard"].contains(k) ? run["shard"][k] : Json();
    need(v.is_number_integer() && v.get<long long>() >= 0 && v.get<long long>() <= 1000000,
         std::string("run.shard.") + k, "missing or not an integer in [0, 1000000], got " + v.dump());
  }
  for (const char* k : {"wall_time_s", "peak_rss_mb"})
    need(run.contains(k) && run[k].is_number() && run[k].get<double>() >= 0, std::string("run.") + k, "missing or not a number >= 0");
  for (const char* k : {"cells_run", "cells_resumed"})
    need(run.contains(k) && run[k].is_number_unsigned(), std::string("run.") + k, "missing or not a count >= 0");
}

ShardSet check_shard_set(const std::vector<Json>& docs, const std::vector<std::string>& names,
                         const char* size_field, bool mixed_builds) {
  if (docs.empty()) throw ConfigError("merge", "no shard documents given");
  ShardSet set;
  std::vector<int> owner;
  const Json& first = docs[0];
  for (size_t s = 0; s < docs.size(); ++s) {
    const Json& j = docs[s];
    const std::string& nm = names[s];
    check_shard_fields(j, nm, size_field);
    for (const char* k : {"reinit_version", "git_commit"})
      if (!j.contains(k) || !j[k].is_string()) throw ConfigError(nm, std::string(k) + ": missing or not a string");
    const int idx = j["run"]["shard"]["index"].get<int>(), cnt = j["run"]["shard"]["count"].get<int>();
    if (cnt < 1) throw ConfigError(nm, "run.shard.count: " + std::to_string(cnt) + " is not a shard count");
    if (s == 0) {
      set.count = cnt;
      owner.assign(static_cast<size_t>(cnt), -1);
    }
    if (cnt != set.count)
      throw ConfigError(nm, "shard of " + std::to_string(cnt) + " where " + names[0] + " is one of " + std::to_string(set.count));
    if (!mixed_builds && (j["git_commit"] != first["git_commit"] || j["reinit_version"] != first["reinit_version"]))
      throw ConfigError(nm, "made by reinit " + j["reinit_version"].get<std::string>() + " (commit " + j["git_commit"].get<std::string>() +
                                ") where " + names[0] + " was made by " + first["reinit_version"].get<std::string>() + " (commit " +
                                first["git_commit"].get<std::string>() + "): rerun the shard with the same build (or merge with --allow-mixed-builds)");
    if (j["config_hash"] != first["config_hash"])
      throw ConfigError(nm, "config hash " + j["config_hash"].get<std::string>() + " differs from " + names[0] + "'s " +
                                first["config_hash"].get<std::string>() + ": shards of different runs");
    if (j[size_field] != first[size_field])
      throw ConfigError(nm, "has " + j[size_field].dump() + " " + size_field + " where " + names[0] + " has " + first[size_field].dump());
    if (idx >= set.count) throw ConfigError(nm, "shard index " + std::to_string(idx) + " out of range");
    if (owner[static_cast<size_t>(idx)] >= 0)
      throw ConfigError(nm, "shard " + std::to_string(idx) + "/" + std::to_string(set.count) + " given twice (also " +
                                names[static_cast<size_t>(owner[static_cast<size_t>(idx)])] + ")");
    owner[static_cast<size_t>(idx)] = static_cast<int>(s);
  }
  std::string missing;
  for (int i = 0; i < set.count; ++i)
    if (owner[static_cast<size_t>(i)] < 0) missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(set.count);
  if (!missing.empty()) throw ConfigError("merge", "missing shard(s) " + missing);
  for (int o : owner) set.doc_of.push_back(static_cast<size_t>(o));
  return set;
}

Json merged_run(const std::vector<Json>& docs, int count) {
  Json run = docs[0]["run"];
  double wall = 0, rss = 0;
  size_t ran = 0, resumed = 0;
  long steps = 0;
  for (const Json& j : docs) {
    const Json& r = j["run"];
    wall += r["wall_time_s"].get<double>();
    rss = std::max(rss, r["peak_rss_mb"].get<double>());
    ran += r["cells_run"].get<size_t>();
    resumed += r["cells_resumed"].get<size_t>();
    if (steps >= 0 && r.contains("rk4_steps") && r["rk4_steps"].is_number_integer())
      steps += r["rk4_steps"].get<long>();
    else
      steps = -1;  // a shard without the count: the sum is unknown
  }
  run["shard"] = nullptr;
  run["merged_from"] = count;
  run["wall_time_s"] = wall;
  run["cells_run"] = ran;
  run["cells_resumed"] = resumed;
  run["cells_per_s"] = wall > 0 ? static_cast<double>(ran) / wall : 0.0;
  run["peak_rss_mb"] = rss;
  run["rk4_steps"] = steps >= 0 ? Json(steps) : Json(nullptr);
  return run;
}

void merge_snapshots(Json& out, const std::vector<Json>& docs) {
  if (!out.contains("snapshots") || !out["snapshots"].is_array()) return;
  for (size_t k = 0; k < out["snapshots"].size(); ++k)
    for (const Json& sh : docs)
      if (out["snapshots"][k].is_null() && sh.contains("snapshots") && sh["snapshots"].is_array() && k < sh["snapshots"].size() &&
          !sh["snapshots"][k].is_null())
        out["snapshots"][k] = sh["snapshots"][k];
}

}  // namespace reinit
