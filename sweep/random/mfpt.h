// Mean first-passage time under a random push process (`reinit mfpt`, docs/random_pushes.md):
// R realisations of a scenario with a push_process, each from the steady gait with the
// process keyed by (seed, realisation); a journal of finished realisations for resume after a
// kill, shards by index, and the Kaplan-Meier report (sweep/random/survival_km).
#pragma once

#include <string>
#include <vector>

#include "core/engine/simulate.h"
#include "core/model/scenario.h"
#include "sweep/run/runner.h"


namespace reinit {

struct MfptConfig {
  Scenario sc;           // with push_process.seed set to `seed`
  int realisations = 0;  // R [1]
  int seed = 0;          // S [1]
  Json echo;             // {"scenario": ..., "realisations": R, "seed": S} as parsed
  std::string hash;      // of echo
};

// a scenario document with a push_process plus "realisations" and "seed"; ConfigError names the field
MfptConfig mfpt_from_json(const Json& j);

// what one realisation gives
struct MfptRecord {
  bool done = false;
  int index = 0;
  int steps = 0;       // first-passage time in steps: the step in which it fell (BSPs completed + 1),
                       // or the BSPs walked when censored [1]
  double seconds = 0;  // fall time, or the end of the run when censored [s]
  Outcome outcome = Outcome::walking;
  std::vector<ProcessPush> pushes;
  std::vector<double> phi_c;  // the knee target in force at each BSP walked (entry k - 1: the
                              // process BSP k, the run's k-th), as a policy or schedule set it [rad]
  bool censored() const { return outcome == Outcome::walking; }
};

MfptRecord mfpt_record(int index, const RunResult& r);
Json record_to_json(const MfptRecord& r);
MfptRecord record_from_json(const Json& j);  // std::runtime_error if it is not one
// "" or why a record cannot come from a run of cfg (steps past max_steps, a time past
// stop.duration, a push after the record's end, a phi_c no knee can take, ...): a journal line
// or a shard's record with values no run gives is refused even when its checksum matches
std::string record_problem(const MfptRecord& r, const MfptConfig& cfg);
// the checksum a report keeps of each record (FNV-1a of its JSON, 16 hex digits)
std::string record_checksum(const Json& record);

struct MfptRun {
  std::vector<MfptRecord> records;  // by index; done for those this run (or its journal) holds
  Shard shard;
  bool sharded = false;
  bool interrupted = false;
  int threads = 1;
  std::string engine = "batch";  // the engine that ran the realisations (core/engine/batch.h)
  size_t resumed = 0, run = 0;
  double wall_time_s = 0;
  long rk4_steps = 0;
  Json snapshot;
};

// the realisations of this shard, journalled to opt.journal_path ("" for none); progress and
// stop as in sweeps
MfptRun run_mfpt(const MfptConfig& cfg, const SweepOptions& opt);
// the same from a model and steady gait made once (cfg.sc's), e.g. for many policies on the
// same realisations (reinit optimize's policy tuning); the snapshot's walk is not counted
MfptRun run_mfpt(const MfptConfig& cfg, const SweepOptions& opt, const Model& m, const Snapshot& snap);

// the scenario of realisation i
Scenario realisation_scenario(const MfptConfig& cfg, int i);

// the report: estimates from the done records (in index order), the records, provenance
Json mfpt_to_json(const MfptConfig& cfg, const MfptRun& r);
// the estimates alone: mfpt_steps, mfpt_seconds, survival, fall_classes
Json mfpt_estimates(const std::vector<MfptRecord>& done, int max_steps);
// one CSV row per realisation
std::string mfpt_csv(const Json& doc);

bool is_mfpt(const Json& doc);
// the shard reports of one mfpt run into the whole (ConfigError naming the file that does not fit)
Json merge_mfpt(const std::vector<Json>& docs, const std::vector<std::string>& paths, bool allow_mixed);

}  // namespace reinit
