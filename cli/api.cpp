#include "cli/api.h"

#include <chrono>
#include <fstream>

#include "cli/commands.h"
#include "core/engine/snapshot.h"
#include "core/stability/dt_check.h"
#include "core/model/overrides.h"
#include "optimizer/policy_tune.h"
#include "optimizer/shock_refine.h"
#include "sweep/boundary/adaptive_map.h"
#include "sweep/boundary/adaptive_run.h"
#include "sweep/boundary/critical_curve.h"
#include "sweep/boundary/critical_run.h"
#include "sweep/random/policy_fit.h"
#include "sweep/store/journal.h"

namespace reinit::cli {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Json read_config(const std::string& path, const std::vector<std::string>& sets) {
  Json doc = read_json_file(path);
  apply_set_arguments(doc, sets);
  return doc;
}

Snapshot start_snapshot(const Model& m, const Scenario& sc) {
  Snapshot snap = make_snapshot(m, sc);
  if (!snap.converged)
    throw std::runtime_error(std::string("snapshot: the steady gait was not reached ") +
                             (sc.snapshot.continuation ? "by continuation from the default gait ("
                                                       : "from the start state (") +
                             std::to_string(snap.strides) + " strides, residual " + format_number(snap.residual) +
                             "): try snapshot.continuation, start \"initial\" or other parameters");
  return snap;
}

Json simulate_document(const Scenario& sc, const std::string& config_name, bool with_bsps, Trajectory* traj,
                       const Snapshot* start, RunResult* result) {
  const Model m = make_model(sc.model);
  const auto t0 = std::chrono::steady_clock::now();
  const bool need_snap = sc.start == StartKind::snapshot;
  Snapshot made;
  if (need_snap && !start) made = start_snapshot(m, sc);
  const Snapshot* snap = need_snap ? (start ? start : &made) : nullptr;
  const RunResult r = simulate(m, sc, snap, traj);
  const double wall = seconds_since(t0);
  Json j = metadata();
  j["config_file"] = utf8_or_escaped(config_name);
  j["result"] = result_to_json(r, with_bsps);
  if (need_snap)
    j["snapshot"] = {{"strides", snap->strides}, {"residual", snap->residual}, {"period", snap->period}, {"time", snap->time}};
  j["wall_time_s"] = wall;
  j["config"] = to_json(sc);
  if (result) *result = r;
  return j;
}

Json snapshot_document(const Scenario& sc, bool stability, bool* converged, GaitStability* g, bool dt_check) {
  const Model m = make_model(sc.model);
  const Snapshot s = make_snapshot(m, sc);
  Json j = metadata();
  j["snapshot"] = snapshot_to_json(s, sc.model);
  if (stability && s.converged) {
    const GaitStability gs = gait_stability(m, s, sc.dt);
    j["stability"] = gait_stability_to_json(gs);
    if (dt_check && gs.ok) j["numerical"] = stability_dt_check(m, sc, gs);
    if (g) *g = gs;
  }
  if (converged) *converged = s.converged;
  return j;
}

Documented sweep_document(const AdaptiveSweep& s, const std::string& config_name, const SweepOptions& opt,
                          const std::function<void(const std::string&)>& on_stage) {
  Documented d;
  if (s.adaptive) {
    const AdaptiveRun r = run_adaptive(s, opt, on_stage);
    d.interrupted = r.sweep.interrupted;
    if (d.interrupted) return d;
    d.doc = adaptive_map_to_json(s, r);
  } else {
    const SweepOutcome r = run_sweep(s.cfg, opt);
    d.interrupted = r.interrupted;
    if (d.interrupted) return d;
    d.doc = map_to_json(s.cfg, r.map);
  }
  if (opt.sharded) d.doc = compact_shard_map(d.doc);  // its own cells only
  d.doc["run"]["config_file"] = utf8_or_escaped(config_name);
  return d;
}

Documented critical_document(const CriticalConfig& cfg, const std::string& config_name, const SweepOptions& opt,
                             CriticalRun* run) {
  Documented d;
  CriticalRun mine;
  CriticalRun& r = run ? *run : mine;
  r = run_critical(cfg, opt);
  d.interrupted = r.interrupted;
  if (d.interrupted) return d;
  d.doc = curve_to_json(cfg, r);
  d.doc["run"]["config_file"] = utf8_or_escaped(config_name);
  return d;
}

Documented critical_dt_check(const Json& config, const Json& curve, const SweepOptions& opt) {
  const double dt = critical_from_json(config).lattice.base.dt;
  Json halved = config;
  halved["base"]["dt"] = dt / 2;
  SweepOptions o = opt;
  o.journal_path.clear();
  const Documented half = critical_document(critical_from_json(halved), "", o);
  Documented d;
  d.interrupted = half.interrupted;
  if (d.interrupted) return d;
  d.doc = curve;
  d.doc["numerical"] = curve_dt_check(curve, half.doc, dt);
  return d;
}

Documented shock_document(const ShockConfig& cfg, const std::string& config_name, const SweepOptions& opt) {
  const CriticalConfig c = critical_from_json(cfg.critical);
  Documented d = critical_document(c, config_name, opt);
  if (d.interrupted || opt.sharded) return d;
  d.doc = shock_report_document(cfg, d.doc, config_name, opt);
  return d;
}

Json shock_report_document(const ShockConfig& cfg, const Json& curve, const std::string& config_name,
                           const SweepOptions& opt) {
  if (!is_curve(curve)) throw std::runtime_error("the survey is not a critical curve (reinit critical / merge output)");
  const CriticalConfig c = critical_from_json(cfg.critical);
  if (curve.value("config_hash", "") != c.hash)
    throw std::runtime_error("the survey curve is not this config's (config_hash " + curve.value("config_hash", std::string("none")) +
                             ", the config's survey " + c.hash + ")");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<ShockRadius> radii = shock_radii(cfg, curve);
  const Json refined = cfg.spec.refine_best > 0 ? refine_shock(cfg, radii, opt) : Json(nullptr);
  Json doc = metadata();
  doc.update(shock_report(cfg, curve, refined));
  doc["survey"] = curve;
  doc["run"] = {{"config_file", utf8_or_escaped(config_name)},
                {"refine_wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  return doc;
}

Documented mfpt_document(const MfptConfig& cfg, const std::string& config_name, const SweepOptions& opt) {
  Documented d;
  const MfptRun r = run_mfpt(cfg, opt);
  d.interrupted = r.interrupted;
  if (d.interrupted) return d;
  d.doc = mfpt_to_json(cfg, r);
  d.doc["run"]["config_file"] = utf8_or_escaped(config_name);
  return d;
}

Optimized optimize_document(const Json& config, const std::string& config_name, int threads, RunEngine engine,
                            const std::atomic<bool>* stop, bool progress, const EvaluationProgress& on_evaluation) {
  Optimized out;
  Json j = metadata();
  j["config_file"] = utf8_or_escaped(config_name);
  Json found;
  if (is_policy_tune(config)) {
    PolicyTuneConfig c = policy_tune_from_json(config);
    c.engine = engine.engine;
    PolicyTuneOutput o = run_policy_tune(c, thread_count(threads), stop, progress, on_evaluation);
    j["threads"] = thread_count(threads);
    for (auto it = o.json.begin(); it != o.json.end(); ++it) j[it.key()] = std::move(it.value());
    out.found = std::move(o.found);
    out.error = o.error, out.interrupted = o.interrupted;
  } else {
    const OptimizeConfig c = optimize_config_from_json(config);
    OptimizeOutput o = run_optimize(c, stop, progress, on_evaluation, engine);
    for (auto it = o.json.begin(); it != o.json.end(); ++it) j[it.key()] = std::move(it.value());
    out.found = to_json(o.found);
    out.error = o.error, out.interrupted = o.interrupted;
  }
  out.doc = std::move(j);
  return out;
}

namespace {

// what a branch journal must match to be resumed
Json branch_key(const Scenario& base, const BranchSpec& s) {
  Json k{{"param", s.param.text}, {"from", s.from}, {"to", s.to}, {"steps", s.steps}, {"duration", s.summary_duration},
         {"config", to_json(base)}};
  if (s.critical)
    k["critical"] = {{"phase", s.critical_phase}, {"max", s.critical_max}, {"tolerance", s.critical_tolerance},
                     {"duration", s.critical_duration}};
  return k;
}

struct BranchJournal {
  std::vector<Json> rows;
  std::vector<Json> snaps;  // the "snapshot" block of each row (null when lost)
};

// "" or why a journalled row cannot be value i of this branch: another value, or numbers no
// walk of the gait gives
std::string branch_row_problem(const BranchSpec& s, int i, const Json& row) {
  if (!row.is_object() || row.value("index", Json()) != Json(i)) return "not the row of value " + std::to_string(i);
  if (row.value("value", Json()) != Json(s.value(i))) return "its value is not " + format_number(s.value(i));
  const auto in = [](const Json& v, double lo, double hi) { return v.is_number() && v.get<double>() >= lo && v.get<double>() <= hi; };
  if (row.contains("walking") && row["walking"].contains("speed") && !in(row["walking"]["speed"], 0.0, 10.0))
    return "a walking speed no gait has";
  if (row.contains("stability") && row["stability"].contains("dominant_modulus") &&
      !row["stability"]["dominant_modulus"].is_null() && !in(row["stability"]["dominant_modulus"], 0.0, 1e6))
    return "a multiplier modulus no map gives";
  if (row.contains("critical") && row["critical"].contains("survived_N") && !row["critical"]["survived_N"].is_null() &&
      !in(row["critical"]["survived_N"], 0.0, s.critical_max))
    return "a critical push outside [0, " + format_number(s.critical_max) + "] N";
  return "";
}

// the finished values of an interrupted run of the same branch, each line against its
// checksum and its row against the branch; a torn last line is dropped
BranchJournal read_branch_journal(const std::string& path, const Json& key, const BranchSpec& s) {
  BranchJournal j;
  const std::vector<Json> entries = journal_io::checked_entries(path, "branch_journal", key, "not this branch run's journal");
  for (size_t k = 0; k < entries.size(); ++k) {
    const Json& e = entries[k];
    const int i = static_cast<int>(j.rows.size());
    const std::string bad = e.is_object() && e.value("index", Json()) == Json(i) && e.contains("row") && e.contains("snapshot")
                                ? branch_row_problem(s, i, e["row"])
                                : "not value " + std::to_string(i) + "'s entry";
    if (!bad.empty())
      throw ConfigError(path, "line " + std::to_string(k + 2) + ": " + bad + ": remove that line (and those after it) to redo it");
    j.rows.push_back(e["row"]);
    j.snaps.push_back(e["snapshot"]);
  }
  return j;
}

void append_branch_journal(const std::string& path, const Json& e) {
  std::ofstream o(path, std::ios::app);
  o << journal_io::checked_line(e);
  o.flush();
  if (!o) throw std::runtime_error("cannot append to the journal '" + path + "'");
}

Json branch_doc(const std::string& config_name, const BranchSpec& s, const Scenario& base, const BranchJournal& j,
                size_t resumed, double wall) {
  Json doc = metadata();
  doc["format"] = "reinit-branch";
  doc["param"] = s.param.text;
  doc["from"] = s.from, doc["to"] = s.to, doc["steps"] = s.steps;
  doc["values"] = j.rows;
  doc["lost"] = nullptr;  // the first value where the period-1 gait is lost
  for (const Json& r : j.rows)
    if (r.contains("lost")) {
      doc["lost"] = {{"value", r["value"]}, {"reason", r["lost"]}};
      break;
    }
  doc["ended"] = nullptr;  // where no gait was reached (the last value then)
  if (!j.rows.empty() && j.snaps.back().is_null())
    doc["ended"] = {{"value", j.rows.back()["value"]}, {"reason", j.rows.back()["lost"]}};
  doc["run"] = {{"config_file", utf8_or_escaped(config_name)}, {"values_resumed", resumed}, {"wall_time_s", wall}};
  doc["config"] = to_json(base);
  return doc;
}

}  // namespace

Documented branch_document(const Scenario& base, const BranchSpec& s, const std::string& config_name,
                           const std::string& journal, const std::atomic<bool>* stop,
                           const std::function<void(size_t, size_t, const Json& row)>& on_value) {
  const auto t0 = std::chrono::steady_clock::now();
  BranchJournal j = read_branch_journal(journal, branch_key(base, s), s);
  const journal_io::Lock lock(journal, "branch");
  const size_t resumed = j.rows.size(), total = static_cast<size_t>(s.steps) + 1;
  Snapshot prev;
  bool have_prev = false;
  if (resumed > 0 && !j.snaps.back().is_null()) {
    prev = snapshot_from_json(j.snaps.back(), base.dt);
    have_prev = true;
  }
  Documented d;
  for (int i = static_cast<int>(resumed); i <= s.steps && (i == 0 || have_prev); ++i) {
    if (stop && stop->load()) {
      d.interrupted = true;
      return d;
    }
    const BranchPoint p = branch_point(base, s, i, have_prev ? &prev : nullptr);
    const Json snap = p.ended ? Json(nullptr) : snapshot_to_json(p.snap, branch_scenario(base, s, i).model);
    append_branch_journal(journal, Json{{"index", i}, {"row", p.row}, {"snapshot", snap}});
    j.rows.push_back(p.row);
    j.snaps.push_back(snap);
    if (on_value) on_value(static_cast<size_t>(i) + 1, total, p.row);
    prev = p.snap;
    have_prev = !p.ended;
  }
  d.doc = branch_doc(config_name, s, base, j, resumed, seconds_since(t0));
  return d;
}

Json policy_fit_document(const Json& map, const std::string& map_name) {
  Json p = fit_table_policy(map, map_name);
  // provenance as comments, which a scenario's reader skips
  p["_fitted_from"] = utf8_or_escaped(map_name);
  p["_map_config_hash"] = map.value("config_hash", std::string("unknown"));
  p["_reinit"] = metadata();
  // the policy reads back as a scenario's phi_c_policy
  scenario_from_json(Json{{"phi_c_policy", p}});
  return p;
}

}  // namespace reinit::cli
