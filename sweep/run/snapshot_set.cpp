#include "sweep/run/snapshot_set.h"

#include <cmath>
#include <string>

#include <omp.h>

#include "core/engine/report.h"
#include "core/engine/simulate.h"

namespace reinit {

Json snapshot_summary(const Snapshot& s) {
  return Json{{"converged", s.converged}, {"strides", s.strides}, {"residual", num_or_null(s.residual)},
              {"period", num_or_null(s.period)}, {"time", s.time}};
}

SnapshotSet make_snapshots(const SweepConfig& cfg, int threads, const Shard& shard,
                           const std::atomic<bool>* stop) {
  SnapshotSet set;
  if (cfg.base.start != StartKind::snapshot) return set;
  set.combos = CellCombos(cfg, cfg.snapshot_axes());
  const size_t n = set.combos.count();
  set.snaps.resize(n);
  set.computed.assign(n, 0);
  // the combinations this shard's cells use
  std::vector<char> used(n, 0);
  const size_t cells = cfg.cells();
  for (size_t cell = 0; cell < cells; ++cell)
    if (shard.owns(cell)) used[set.index_of(cfg, cell)] = 1;
  std::vector<size_t> todo;
  for (size_t k = 0; k < n; ++k)
    if (used[k]) todo.push_back(k);
  std::string error;
  size_t error_k = n;  // the first failing combination's message, whatever the timing
  // each combination: the base with those axes set (other axes do not touch the snapshot)
  #pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long i = 0; i < static_cast<long>(todo.size()); ++i) {
    if (stop && stop->load()) continue;
    const size_t k = todo[static_cast<size_t>(i)];
    try {
      const Scenario sc = cfg.scenario_at(set.combos.axes(), set.combos.first_cell(k));
      validate(sc);
      set.snaps[k] = make_snapshot(make_model(sc.model), sc);
      set.computed[k] = 1;
    } catch (const std::exception& e) {
      #pragma omp critical(reinit_snapshot_error)
      if (k < error_k) error_k = k, error = e.what();
    }
  }
  if (!error.empty()) throw ConfigError("snapshot", error);
  return set;
}

long snapshot_steps(const SnapshotSet& set) {
  long steps = 0;
  for (size_t k = 0; k < set.snaps.size(); ++k)  // a snapshot's time is its walk from the start
    if (set.computed[k] && std::isfinite(set.snaps[k].time) && set.snaps[k].dt > 0)
      steps += std::lround(set.snaps[k].time / set.snaps[k].dt);
  return steps;
}

}  // namespace reinit
