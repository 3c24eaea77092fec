// The steady-gait snapshots a sweep needs: one per distinct value combination of the axes that
// change the model, dt, start or snapshot settings.
#pragma once

#include <atomic>
#include <vector>

#include "core/engine/walker.h"
#include "core/io/config_io.h"
#include "sweep/config/cell_combos.h"
#include "sweep/config/grid.h"
#include "sweep/store/survival_map.h"

namespace reinit {

struct SnapshotSet {
  CellCombos combos;            // of those axes' values
  std::vector<Snapshot> snaps;  // by combination
  std::vector<char> computed;   // combinations this run computed (a shard needs only some)
  size_t index_of(const SweepConfig&, size_t cell) const { return combos.of(cell); }
};

// only the combinations the shard's cells use; stops early (leaving unconverged slots) when
// *stop is set
SnapshotSet make_snapshots(const SweepConfig& cfg, int threads, const Shard& shard = Shard{},
                           const std::atomic<bool>* stop = nullptr);
Json snapshot_summary(const Snapshot& s);

// RK4 steps the computed snapshots walked from their start
long snapshot_steps(const SnapshotSet& set);

}  // namespace reinit
