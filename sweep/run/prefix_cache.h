// Shared run prefixes: cells that agree on everything up to the first push's onset (they differ
// only in push force, duration, shape or a push-relative phi_c schedule) resume one paused run
// instead of each walking the same steps; bit for bit the same results (tested). Which cells
// share is planned from the axes before any cell runs, so the work (run.rk4_steps) does not
// depend on thread timing; a group's prefix is freed when its last cell is done.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "core/engine/simulate.h"
#include "sweep/config/cell_combos.h"
#include "sweep/config/grid.h"

namespace reinit {

// the axes whose values decide a cell's prefix group (those acting before the first push's onset)
std::vector<int> prefix_axes(const SweepConfig& cfg);

class PrefixCache {
 public:
  // groups for these cells (the ones this run will integrate): cells with equal values on
  // every axis but those acting from the onset on; only groups of two or more share a prefix
  PrefixCache(const SweepConfig& cfg, const std::vector<size_t>& cells);
  ~PrefixCache();
  size_t group_of(size_t cell) const;  // run a group's cells together: few prefixes live at once
  // the prefix for this cell of scenario sc (walked once per group, on first use, from the
  // group's first cell; start is the cells' shared snapshot); nullptr when the cell runs alone
  // (no group, a run that ends before the push, or a scenario that differs from its group's
  // first cell before the onset after all)
  std::shared_ptr<const RunPrefix> get(size_t cell, const Scenario& sc, const Snapshot* start);
  void done(size_t cell);  // the cell no longer needs its group's prefix
  long steps() const { return steps_.load(); }  // RK4 steps of the prefixes walked

  // a hash of every field of the scenario but those that act only from the first onset on
  static std::uint64_t key(const Scenario& sc);

 private:
  struct Group;
  CellCombos groups_;    // of the axes that act before the onset
  const SweepConfig* cfg_;
  std::map<size_t, std::unique_ptr<Group>> by_combo_;  // filled by the constructor, then only looked up
  std::atomic<long> steps_{0};
};

}  // namespace reinit
