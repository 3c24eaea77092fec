#include "sweep/store/survival_map.h"

#include <cstring>
#include <sstream>
#include <stdexcept>

#include "core/engine/report.h"
#include "sweep/store/adaptive_columns.h"
#include "sweep/store/shard_check.h"
#include "sweep/store/shard_merge.h"

namespace reinit {

namespace {

// the per-cell result columns, in their order in the map's results, the CSV and a journal line
struct Column {
  const char* name;  // results key and CSV column
  const char* key;   // journal key
  // count_or_none: -1 is null in the map; reason: text in the map, a code in a journal line
  enum Kind { outcome, count, real, count_or_none, reason } kind;
  int CellResult::*count_field;
  double CellResult::*real_field;
};

const Column kColumns[] = {
    {"outcome", "o", Column::outcome, nullptr, nullptr},
    {"bsps_survived", "b", Column::count, &CellResult::bsps_survived, nullptr},
    {"time_to_fall", "t", Column::real, nullptr, &CellResult::time_to_fall},
    {"distance", "d", Column::real, nullptr, &CellResult::distance},
    {"min_hip_height", "h", Column::real, nullptr, &CellResult::min_hip_height},
    {"steps_to_recover", "r", Column::count_or_none, &CellResult::steps_to_recover, nullptr},
    {"no_gait_reason", "n", Column::reason, nullptr, nullptr},
};

const char* const kReasonTexts[] = {"", "the walk to the steady gait fell or diverged",
                                    "no steady gait within snapshot.max_strides"};
static_assert(sizeof kReasonTexts / sizeof kReasonTexts[0] == kNoGaitReasons, "one text per reason");

// the value in the map (outcome by name) or in a journal line (outcome by code, -1 as is)
Json column_value(const Column& col, const CellResult& c, bool journal) {
  switch (col.kind) {
    case Column::outcome:
      return journal ? Json(static_cast<int>(c.outcome)) : Json(outcome_class_name(c.outcome));
    case Column::count: return c.*col.count_field;
    case Column::real: return num_or_null(c.*col.real_field);
    case Column::count_or_none:
      return journal || c.*col.count_field >= 0 ? Json(c.*col.count_field) : Json(nullptr);
    case Column::reason:
      if (journal) return static_cast<int>(c.no_gait_reason);
      return c.no_gait_reason == NoGaitReason::none ? Json(nullptr) : Json(no_gait_reason_text(c.no_gait_reason));
  }
  return nullptr;
}

// a journal line's value; throws on a bad one
void read_column(const Column& col, const Json& v, CellResult& c) {
  switch (col.kind) {
    case Column::outcome:
      if (!outcome_from_code(v.get<long long>(), c.outcome)) throw std::runtime_error("bad outcome code");
      return;
    case Column::count:
    case Column::count_or_none: c.*col.count_field = v.get<int>(); return;
    case Column::real: c.*col.real_field = v.is_null() ? NAN : v.get<double>(); return;
    case Column::reason: {
      const long long r = v.get<long long>();
      if (r < 0 || r >= kNoGaitReasons) throw std::runtime_error("bad no_gait reason code");
      c.no_gait_reason = static_cast<NoGaitReason>(r);
      return;
    }
  }
}

// a map's value back; throws on a bad one
void read_map_column(const Column& col, const Json& v, CellResult& c) {
  switch (col.kind) {
    case Column::outcome:
      if (!v.is_string() || !outcome_from_name(v.get<std::string>(), c.outcome)) throw std::runtime_error("not an outcome class");
      return;
    case Column::count_or_none: c.*col.count_field = v.is_null() ? -1 : v.get<int>(); return;
    case Column::reason:
      for (int r = 0; r < kNoGaitReasons; ++r)
        if (v.is_null() ? r == 0 : v.is_string() && v.get<std::string>() == kReasonTexts[r]) {
          c.no_gait_reason = static_cast<NoGaitReason>(r);
          return;
        }
      throw std::runtime_error("not a no_gait reason");
    default: read_column(col, v, c);
  }
}

bool same_column(const Column& col, const CellResult& a, const CellResult& b) {
  switch (col.kind) {
    case Column::outcome: return a.outcome == b.outcome;
    case Column::reason: return a.no_gait_reason == b.no_gait_reason;
    case Column::count:
    case Column::count_or_none: return a.*col.count_field == b.*col.count_field;
    case Column::real: {
      const double x = a.*col.real_field, y = b.*col.real_field;
      return std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y));
    }
  }
  return false;
}

std::string csv_value(const Json& v) {
  if (v.is_null()) return "";
  return v.is_string() ? v.get<std::string>() : v.dump();
}

}  // namespace

const char* no_gait_reason_text(NoGaitReason r) { return kReasonTexts[static_cast<int>(r)]; }

NoGaitReason no_gait_reason_of(const Snapshot& s, const SnapshotParams& sp) {
  if (s.converged) return NoGaitReason::none;
  return s.strides >= sp.max_strides ? NoGaitReason::not_converged : NoGaitReason::lost;
}

CellResult cell_result_from(const RunResult& r, int horizon) {
  CellResult c;
  c.done = true;
  c.outcome = static_cast<CellOutcome>(r.outcome);  // the same codes (core/model/outcome.h)
  if (horizon >= 0 && r.outcome == Outcome::walking && !r.stopped_early) c.outcome = CellOutcome::undecided;
  c.bsps_survived = r.bsps_after_push;
  if (r.outcome != Outcome::walking && std::isfinite(r.first_push_time))
    c.time_to_fall = r.fall_time - r.first_push_time;
  c.distance = r.distance;
  c.min_hip_height = r.min_hip_height;
  c.steps_to_recover = r.steps_to_recover;
  return c;
}

Json cell_to_json(size_t index, const CellResult& c) {
  Json j = {{"i", index}};
  for (const Column& col : kColumns) j[col.key] = column_value(col, c, true);
  return j;
}

CellResult cell_from_json(const Json& j, size_t& index) {
  CellResult c;
  index = j.at("i").get<size_t>();
  for (const Column& col : kColumns) read_column(col, j.at(col.key), c);
  c.done = true;
  return c;
}

std::string cell_from_map(const Json& results, size_t i, CellResult& c) {
  c = CellResult{};
  c.done = true;
  for (const Column& col : kColumns) {
    const Json& v = results.at(col.name).at(i);
    try {
      read_map_column(col, v, c);
    } catch (const std::exception& e) {
      return std::string(col.name) + ": " + v.dump() + " (" + e.what() + ")";
    }
  }
  for (const Column& col : kColumns)  // the types as a map holds them (2.5 read as 2 is not)
    if (column_value(col, c, false) != results[col.name][i])
      return std::string(col.name) + ": " + results[col.name][i].dump() + " is not a value of its type";
  return "";
}

bool same_bits(const CellResult& a, const CellResult& b) {
  if (a.done != b.done) return false;
  for (const Column& col : kColumns)
    if (!same_column(col, a, b)) return false;
  return true;
}

Json outcome_classes_json() {
  Json names = Json::array();
  for (const OutcomeInfo& o : kOutcomes) names.push_back(o.name);
  return names;
}

void set_closing_blocks(Json& doc, const SweepConfig& grid, const std::vector<Json>& snapshots, const RunInfo& run,
                        const Shard* shard, const Json& echo) {
  doc["markers"] = {{"phi_c_normal", grid.base.model.posture.phi_c_normal}, {"horizon", grid.horizon}};
  doc["snapshots"] = snapshots;
  doc["run"] = run_info_json(run, grid.base.dt, shard);
  doc["config"] = echo;
}

Json run_info_json(const RunInfo& run, double dt, const Shard* shard) {
  Json j = {{"dt", dt},
            {"threads", run.threads},
            {"wall_time_s", run.wall_time_s},
            {"cells_run", run.cells_run},
            {"cells_resumed", run.cells_resumed},
            {"cells_per_s", run.wall_time_s > 0 ? static_cast<double>(run.cells_run) / run.wall_time_s : 0.0},
            {"peak_rss_mb", run.peak_rss_mb},
            {"rk4_steps", run.rk4_steps},
            {"engine", run.engine},
            {"simd", run.simd}};
  j["shard"] = shard ? Json{{"index", shard->index}, {"count", shard->count}} : Json(nullptr);
  return j;
}

Json map_to_json(const SweepConfig& cfg, const SurvivalMap& m) {
  Json j;
  j["format"] = "reinit-survival-map";
  j["format_version"] = 1;
  j["reinit_version"] = version();
  j["git_commit"] = git_commit();
  j["config_hash"] = cfg.hash;
  j["axes"] = cfg.echo["axes"];
  if (cfg.sampled)  // a list of cells: each axis's value in each
    for (size_t k = 0; k < cfg.axes.size(); ++k) j["axes"][k]["values"] = cfg.axes[k].values;
  j["shape"] = cfg.shape();
  j["cells"] = cfg.cells();
  j["outcome_classes"] = outcome_classes_json();
  Json results = Json::object();
  for (const Column& col : kColumns) {
    Json& a = results[col.name] = Json::array();
    for (const CellResult& c : m.cells) a.push_back(c.done ? column_value(col, c, false) : Json(nullptr));
  }
  j["results"] = std::move(results);
  j["cell_checksums"] = cell_checksums(j["results"], cfg.cells());
  if (cfg.sampled) {
    j["sample"] = cfg.echo["sample"];
    j["basin_stability"] = basin_stability(j["results"]["outcome"]);
  }
  set_closing_blocks(j, cfg, m.snapshots, m.run, m.sharded ? &m.shard : nullptr, cfg.echo);
  return j;
}

std::string map_json_to_csv(const Json& map) {
  std::ostringstream o;
  const Json& axes = map["axes"];
  const Json& res = map["results"];
  o << "cell";
  for (const Json& a : axes) o << "," << a["path"].get<std::string>();
  for (const Column& col : kColumns) o << "," << col.name;
  const bool adaptive = res.contains("simulated");  // an adaptive map: run or filled
  o << (adaptive ? ",simulated\n" : "\n");
  const StoredCells stored = stored_cells(map);  // a compact shard map: its own cells only
  const MapLayout lay = map_layout(axes, map.contains("sample"), "map");
  for (size_t e = 0; e < stored.count; ++e) {
    const size_t i = stored.cell(e);
    o << i;
    for (size_t k = 0; k < axes.size(); ++k) o << "," << axes[k]["values"][lay.index(k, i)].dump();
    for (const Column& col : kColumns) o << "," << csv_value(res[col.name][e]);
    o << (adaptive ? "," + csv_value(res["simulated"][e]) + "\n" : "\n");
  }
  return o.str();
}

Json compact_shard_map(const Json& map) {
  const Json& shard = map["run"]["shard"];
  const size_t n = map["cells"].get<size_t>();
  const auto shard_of = shard_of_cell(map, shard["count"].get<int>());
  const size_t index = shard["index"].get<size_t>();
  Json cells = Json::array();
  std::vector<size_t> mine;
  for (size_t i = 0; i < n; ++i)
    if (shard_of(i) == index) mine.push_back(i), cells.push_back(i);
  // the fields in their order (merge, erasing cell_index, gives the unsplit map's bytes)
  Json out = Json::object();
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it.key() == "results") {
      Json& res = out["results"] = Json::object();
      for (auto col = it.value().begin(); col != it.value().end(); ++col) {
        Json& a = res[col.key()] = Json::array();
        for (size_t i : mine) a.push_back(col.value()[i]);
      }
    } else if (it.key() == "cell_checksums") {
      Json& sums = out["cell_checksums"] = Json::array();
      for (size_t i : mine) sums.push_back(it.value()[i]);
      out["cell_index"] = cells;
    } else {
      out[it.key()] = it.value();
    }
  }
  return out;
}

namespace {

// the fields merge reads, with their types and sizes; ConfigError naming the file and field
void check_shard_map(const Json& j, const std::string& nm) {
  auto need = [&](bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw ConfigError(nm, field + ": " + what);
  };
  need(j.is_object(), "(top level)", "not a JSON object");
  need(j.contains("format") && j["format"].is_string() && j["format"] == "reinit-survival-map",
       "format", "not a reinit survival map");
  check_shard_fields(j, nm, "cells");
  need(j.contains("results") && j["results"].is_object(), "results", "missing");
  check_cell_index(j, j["cells"].get<size_t>(), nm);
  const size_t n = stored_cells(j).count;
  for (const Column& col : kColumns)
    need(j["results"].contains(col.name) && j["results"][col.name].is_array() && j["results"][col.name].size() == n,
         std::string("results.") + col.name, "missing or not an array of " + std::to_string(n) + " cells");
  const Json& outcomes = j["results"]["outcome"];
  for (size_t i = 0; i < n; ++i) {
    const Json& o = outcomes[i];
    OutcomeClass c;
    const bool known = o.is_null() || (o.is_string() && outcome_from_name(o.get<std::string>(), c));
    need(known, "results.outcome[" + std::to_string(i) + "]", "not an outcome class: " + o.dump());
  }
}

}  // namespace

Json merge_shards(const std::vector<Json>& shards, const std::vector<std::string>& names, bool mixed_builds) {
  if (shards.empty()) throw ConfigError("merge", "no shard maps given");
  for (size_t s = 0; s < shards.size(); ++s) {
    check_shard_map(shards[s], names[s]);
    if (is_adaptive_map(shards[s])) check_adaptive_columns(shards[s], names[s]);
  }
  const ShardSet set = check_shard_set(shards, names, "cells", mixed_builds);
  for (size_t s = 0; s < shards.size(); ++s) {
    const int index = shards[s]["run"]["shard"]["index"].get<int>();
    check_shard_content(shards[s], names[s], index, shard_of_cell(shards[s], set.count));
  }
  Json out = shards[0];
  out.erase("cell_index");
  const size_t n = out["cells"].get<size_t>();
  const auto shard_of = shard_of_cell(out, set.count);  // i % count; an adaptive map's by box
  const auto owner = [&](size_t i) { return set.doc_of[shard_of(i)]; };
  for (auto& [key, arr] : out["results"].items()) {
    arr = Json::array();
    arr.get_ref<Json::array_t&>().resize(n);  // null: no result yet
  }
  // each shard's own cells, whether it stores them compactly (cell_index) or in a whole grid
  for (const Json& s : shards) {
    const StoredCells stored = stored_cells(s);
    const size_t own = static_cast<size_t>(s["run"]["shard"]["index"].get<int>());
    for (size_t k = 0; k < stored.count; ++k) {
      const size_t i = stored.cell(k);
      if (shard_of(i) != own) continue;  // another shard's (null: checked)
      for (auto& [key, arr] : out["results"].items()) arr[i] = s["results"][key][k];
    }
  }
  out["cell_checksums"] = cell_checksums(out["results"], n);
  for (size_t i = 0; i < n; ++i)
    if (out["results"]["outcome"][i].is_null())
      throw ConfigError(names[owner(i)], "cell " + std::to_string(i) + " has no result: the shard did not finish (or lost the cell)");
  merge_snapshots(out, shards);  // each shard computed the snapshots its cells use
  out["run"] = merged_run(shards, set.count);
  if (is_adaptive_map(out)) out["adaptive"] = adaptive_summary(out);
  if (out.contains("sample")) out["basin_stability"] = basin_stability(out["results"]["outcome"]);
  return out;
}

}  // namespace reinit
