// Running a sweep: one shared const Model per distinct model, one walker (Data) per cell run
// on its thread, results into preallocated slots, OpenMP across cells, a journal for resume.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "sweep/grid.h"
#include "sweep/survival_map.h"

namespace reinit {

struct SweepOptions {
  std::string journal_path;  // "" = no journal
  Shard shard;
  bool sharded = false;
  int threads = 0;           // 0 = OpenMP's default
  bool share_prefixes = true;  // resume shared run prefixes (off: every cell from its start)
  // called (serialised) after each finished cell with done/total counts
  std::function<void(size_t done, size_t total)> progress;
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT/SIGTERM) to stop early
};

struct SweepOutcome {
  SurvivalMap map;
  bool interrupted = false;
};

// the steady-gait snapshots a sweep needs: one per distinct value combination of the axes
// that change the model, dt, start or snapshot settings
struct SnapshotSet {
  std::vector<int> axes;            // indices of those axes
  std::vector<Snapshot> snaps;      // by combination, row-major over `axes`
  std::vector<char> computed;       // combinations this run computed (a shard needs only some)
  size_t index_of(const SweepConfig& cfg, size_t cell) const;
};
// only the combinations the shard's cells use; stops early (leaving unconverged slots) when
// *stop is set
SnapshotSet make_snapshots(const SweepConfig& cfg, int threads, const Shard& shard = Shard{},
                           const std::atomic<bool>* stop = nullptr);
Json snapshot_summary(const Snapshot& s);

// shared run prefixes: cells that agree on everything up to the first push's onset (they differ
// only in push force, duration, shape or a push-relative phi_c schedule) resume one paused run
// instead of each walking the same steps; bit for bit the same results (tested). Which cells
// share is planned from the axes before any cell runs, so the work (run.rk4_steps) does not
// depend on thread timing; a group's prefix is freed when its last cell is done.
class PrefixCache {
 public:
  // groups for these cells (the ones this run will integrate): cells with equal values on
  // every axis but those acting from the onset on; only groups of two or more share a prefix
  PrefixCache(const SweepConfig& cfg, const std::vector<size_t>& cells);
  ~PrefixCache();
  size_t group_of(size_t cell) const;  // run a group's cells together: few prefixes live at once
  // the prefix for this cell (walked once per group, on first use, from the group's first
  // cell; start is the cells' shared snapshot); nullptr when the cell
  // runs alone (no group, a run that ends before the push, or a scenario that differs from its
  // group's first cell before the onset after all)
  std::shared_ptr<const RunPrefix> get(size_t cell, const Json& cell_doc, const Scenario& sc, const Snapshot* start);
  void done(size_t cell);  // the cell no longer needs its group's prefix
  long steps() const { return steps_.load(); }  // RK4 steps of the prefixes walked

  // the scenario without what acts only from the first onset on
  static std::string key(const Json& cell_doc, const Scenario& sc);

 private:
  struct Group;
  std::vector<int> axes_;  // the axes that act before the onset
  const SweepConfig* cfg_;
  std::map<size_t, std::unique_ptr<Group>> groups_;  // filled by the constructor, then only looked up
  std::atomic<long> steps_{0};
};

// one cell, from its scenario (what `reinit simulate` of cell_json gives)
// *steps (when given): the RK4 steps the cell integrated beyond its shared prefix
CellResult run_cell(const SweepConfig& cfg, const SnapshotSet& snaps, size_t cell,
                    PrefixCache* cache = nullptr, long* steps = nullptr);

// parse every cell of the shard (cross-field checks included) before anything runs or is
// written; ConfigError names the first bad cell, its axis values and the field
void validate_cells(const SweepConfig& cfg, const Shard& shard, int threads);

SweepOutcome run_sweep(const SweepConfig& cfg, const SweepOptions& opt);

double peak_rss_mb();

}  // namespace reinit
