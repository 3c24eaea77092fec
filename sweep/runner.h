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
// instead of each walking the same steps; bit for bit the same results (tested)
class PrefixCache {
 public:
  explicit PrefixCache(size_t capacity = 64) : capacity_(capacity) {}
  // the prefix for this cell (walked on first use); nullptr when it has none or the cache is full
  std::shared_ptr<const RunPrefix> get(const Json& cell_doc, const Model& m, const Scenario& sc,
                                       const Snapshot* start);
  // RK4 steps of the prefixes kept (a prefix walked twice by a race is counted once)
  long steps() const { return steps_.load(); }

 private:
  size_t capacity_;
  std::mutex mu_;
  std::map<std::string, std::shared_ptr<const RunPrefix>> prefixes_;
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
