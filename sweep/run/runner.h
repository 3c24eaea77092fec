// Running a sweep: one shared const Model per distinct model, one walker (Data) per cell run
// on its thread, results into preallocated slots, OpenMP across cells, a journal for resume.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "core/engine/batch.h"
#include "sweep/config/grid.h"
#include "sweep/run/prefix_cache.h"
#include "sweep/run/snapshot_set.h"
#include "sweep/store/survival_map.h"

namespace reinit {

struct SweepOptions {
  std::string journal_path;  // "" = no journal
  Shard shard;
  bool sharded = false;
  int threads = 0;           // 0 = OpenMP's default
  bool share_prefixes = true;  // resume shared run prefixes (off: every cell from its start)
  Engine engine = Engine::batch;  // batch: walkers in SIMD lanes (core/engine/batch); scalar: one at a time
  int width = 0;               // lanes of the batch engine (0: the instruction set's)
  // called (serialised) after each finished cell with done/total counts
  std::function<void(size_t done, size_t total)> progress;
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT/SIGTERM) to stop early
  // when given (sized to the cells): each run cell's RK4 steps beyond its shared prefix, for
  // --dry-run's timed probe (sweep/run/estimate.h)
  std::vector<long>* cell_steps = nullptr;
};

struct SweepOutcome {
  SurvivalMap map;
  bool interrupted = false;
};

// one cell, from its scenario (what `reinit simulate` of cell_json gives)
// *steps (when given): the RK4 steps the cell integrated beyond its shared prefix
CellResult run_cell(const SweepConfig& cfg, const SnapshotSet& snaps, size_t cell,
                    PrefixCache* cache = nullptr, long* steps = nullptr);

// a cell as a run for the batch engine (scenario, model, start or shared prefix); false, with
// c its result, when it needs no run (its snapshot found no steady gait)
bool cell_job(const SweepConfig& cfg, const SnapshotSet& snaps, size_t cell, PrefixCache* cache, BatchJob& job,
              CellResult& c);

// parse every cell of the shard (cross-field checks included) before anything runs or is
// written; ConfigError names the first bad cell, its axis values and the field
void validate_cells(const SweepConfig& cfg, const Shard& shard, int threads);

SweepOutcome run_sweep(const SweepConfig& cfg, const SweepOptions& opt);

double peak_rss_mb();

}  // namespace reinit
