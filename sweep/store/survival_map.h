// Per-cell results of a sweep and the survival map they form (docs/sweep.md has the format).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/engine/simulate.h"
#include "core/io/config_io.h"
#include "core/model/outcome.h"
#include "sweep/config/grid.h"

namespace reinit {

// a run's outcome, or no_gait or undecided (core/model/outcome.h)
using CellOutcome = OutcomeClass;

// why a cell has no steady gait to start from (none: it has one)
enum class NoGaitReason : std::uint8_t { none, lost, not_converged };
constexpr int kNoGaitReasons = 3;
const char* no_gait_reason_text(NoGaitReason r);  // the map's words; "" for none
NoGaitReason no_gait_reason_of(const Snapshot& s, const SnapshotParams& sp);

struct CellResult {
  bool done = false;
  CellOutcome outcome = CellOutcome::walking;
  NoGaitReason no_gait_reason = NoGaitReason::none;  // set for no_gait cells only
  int bsps_survived = 0;        // BSPs after the last push ended [1]
  double time_to_fall = NAN;    // fall time after the first push onset, > 0 (NaN: walking, or no push
                                // began before the run fell or diverged) [s]
  double distance = NAN;        // hip travel of the run [m]
  double min_hip_height = NAN;  // [m]
  int steps_to_recover = -1;    // BSPs after the last push until back at the snapshot [1]
};

// horizon as in the sweep (-1: none, walking means surviving stop.duration)
CellResult cell_result_from(const RunResult& r, int horizon);
Json cell_to_json(size_t index, const CellResult& c);           // one journal line
CellResult cell_from_json(const Json& j, size_t& index);         // throws on a bad line
// cell i of a map's results, read back; "" or why the values are not what a map holds
std::string cell_from_map(const Json& results, size_t i, CellResult& c);
bool same_bits(const CellResult& a, const CellResult& b);

struct Shard {
  int index = 0, count = 1;  // this run covers cells with cell % count == index
  bool owns(size_t cell) const { return static_cast<int>(cell % static_cast<size_t>(count)) == index; }
};

struct RunInfo {
  double wall_time_s = 0;
  int threads = 1;
  size_t cells_run = 0;      // cells computed by this process (not taken from a journal)
  size_t cells_resumed = 0;  // cells taken from the journal
  double peak_rss_mb = 0;
  // RK4 steps this process integrated: snapshots, shared prefixes (each once) and cells. The
  // sweep's work, independent of timing noise and thread count (a benchmark's cost measure)
  long rk4_steps = 0;
  std::string engine = "scalar";  // the engine that ran the cells (core/engine/batch.h) and its
  std::string simd;               // instruction set (core/physics/lanes.h)
  // not written: what --dry-run's timed probe needs to price cells apart from snapshots
  double snapshot_wall_s = 0;  // wall time of the snapshots
  long cell_rk4_steps = 0;     // RK4 steps of the cells and prefixes (rk4_steps less the snapshots')
};

struct SurvivalMap {
  std::vector<CellResult> cells;  // all cells of the grid; a shard fills only its own
  Shard shard;
  bool sharded = false;
  std::vector<Json> snapshots;    // one summary per distinct snapshot
  RunInfo run;
};

// a document's `run` block: what differs between runs (timing, threads, shard: null unsharded)
Json run_info_json(const RunInfo& run, double dt, const Shard* shard);
// the outcome class names, in their codes' order (every result document lists them)
Json outcome_classes_json();
// the blocks a result document ends with: markers of the base scenario (phi_c_normal, horizon),
// the snapshots used, the run's facts (shard when sharded) and the config as parsed
void set_closing_blocks(Json& doc, const SweepConfig& grid, const std::vector<Json>& snapshots, const RunInfo& run,
                        const Shard* shard, const Json& echo);

// the map document; `run` holds what differs between runs (timing, threads, shard)
Json map_to_json(const SweepConfig& cfg, const SurvivalMap& m);

// merge shard documents into the map an unsplit run gives; ConfigError for missing,
// duplicate or mismatched shards
Json merge_shards(const std::vector<Json>& shards, const std::vector<std::string>& names,
                  bool mixed_builds = false);
// one row per stored cell (a compact shard map: its own cells)
std::string map_json_to_csv(const Json& map);

// a shard map (run.shard set) as `reinit sweep --shard` writes it: only the shard's own cells,
// listed in cell_index, each column and cell_checksums one entry per listed cell (its size
// follows the shard's cells, not the grid's); every other field as it is (sweep/store/shard_check.h)
Json compact_shard_map(const Json& map);

}  // namespace reinit
