// The commands as functions: a config document in, the document that the command's -o gets
// out, with no file written and nothing printed. The reinit executable (cli/cmd_*.cpp) and the
// Python package (python/module.cpp) both call these, so the two give the same numbers, bit
// for bit.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/engine/report.h"
#include "core/engine/trajectory.h"
#include "core/stability/gait_stability.h"
#include "optimizer/optimize.h"
#include "sweep/boundary/branch.h"
#include "sweep/boundary/critical.h"
#include "sweep/boundary/critical_run.h"
#include "sweep/boundary/shock.h"
#include "sweep/config/adaptive.h"
#include "sweep/random/mfpt.h"
#include "sweep/run/runner.h"

namespace reinit::cli {

// a config file read as every command reads it, then its --set PATH=VALUE overrides applied
Json read_config(const std::string& path, const std::vector<std::string>& sets);

// a finished (or stopped) batch run's document
struct Documented {
  Json doc;
  bool interrupted = false;  // stopped by opt.stop: doc is empty, the journal keeps the work
};

// the steady gait a run starts from; runtime_error saying what to try when it was not reached
Snapshot start_snapshot(const Model& m, const Scenario& sc);

// reinit simulate: the summary (metadata, result, the snapshot walked to, wall time, config)
// and, when traj is given, the decimated trajectory. `start` (may be null) is a snapshot of this
// scenario's gait made before (the Python package keeps one per gait), else it is walked to.
Json simulate_document(const Scenario& sc, const std::string& config_name, bool with_bsps, Trajectory* traj,
                       const Snapshot* start = nullptr, RunResult* result = nullptr);

// reinit snapshot [--stability]; *converged says whether the steady gait was reached, *g (may
// be null) gets the stability computed
// dt_check (with stability): the block "numerical", the stability again at dt/2 and dt/4 with
// Richardson extrapolation (core/stability/dt_check.h)
Json snapshot_document(const Scenario& sc, bool stability, bool* converged, GaitStability* g = nullptr,
                       bool dt_check = false);

// reinit sweep (plain, sampled or adaptive): the map; a shard's map holds its own cells only
Documented sweep_document(const AdaptiveSweep& s, const std::string& config_name, const SweepOptions& opt,
                          const std::function<void(const std::string&)>& on_stage = nullptr);

// reinit critical: the curve (*run, when given, gets the points as the search left them)
Documented critical_document(const CriticalConfig& cfg, const std::string& config_name, const SweepOptions& opt,
                             CriticalRun* run = nullptr);

// reinit shock: the survey's curve (a shard's when opt is sharded: merged by reinit merge,
// reported by shock_report_document) or, unsharded, the report with the survey and refinement
Documented shock_document(const ShockConfig& cfg, const std::string& config_name, const SweepOptions& opt);
// the report of a whole survey curve (a merged one): the radii, the minimum, the refinement
Json shock_report_document(const ShockConfig& cfg, const Json& curve, const std::string& config_name,
                           const SweepOptions& opt);

// reinit critical --dt-check: the curve of `config` (at its dt) with the block "numerical" from the
// same search at dt/2 (unjournalled: a stop loses the check, never the curve's runs)
Documented critical_dt_check(const Json& config, const Json& curve, const SweepOptions& opt);

// reinit mfpt: the report
Documented mfpt_document(const MfptConfig& cfg, const std::string& config_name, const SweepOptions& opt);

// reinit optimize (a schedule, or with "tune" a policy): the output and the found scenario
// (--scenario). threads 0 = all; stop and progress may be null
struct Optimized {
  Json doc, found;
  std::string error;  // the search's failure, if any (the output still holds the best so far)
  bool interrupted = false;
};
Optimized optimize_document(const Json& config, const std::string& config_name, int threads, RunEngine engine,
                            const std::atomic<bool>* stop, bool progress, const EvaluationProgress& on_evaluation);

// reinit branch: the gait followed along one parameter, resumable from `journal`; on_value
// is called after each value (done, total) with its journal line written
Documented branch_document(const Scenario& base, const BranchSpec& spec, const std::string& config_name,
                           const std::string& journal, const std::atomic<bool>* stop,
                           const std::function<void(size_t, size_t, const Json& row)>& on_value);

// reinit policy fit: the table policy (a scenario's phi_c_policy) with its provenance
Json policy_fit_document(const Json& map, const std::string& map_name);

}  // namespace reinit::cli
