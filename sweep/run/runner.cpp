#include "sweep/run/runner.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>

#include <omp.h>
#include <sys/resource.h>

#include "core/physics/lanes.h"
#include "sweep/run/cell_loop.h"
#include "sweep/store/journal.h"

namespace reinit {

double peak_rss_mb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void validate_cells(const SweepConfig& cfg, const Shard& shard, int threads) {
  const size_t n = cfg.cells();
  size_t first = n;
  std::string msg;
  #pragma omp parallel for schedule(dynamic, 256) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long i = 0; i < static_cast<long>(n); ++i) {
    const size_t cell = static_cast<size_t>(i);
    if (!shard.owns(cell)) continue;
    try {
      cfg.cell_scenario(cell);
    } catch (const ConfigError& e) {
      #pragma omp critical(reinit_cell_error)
      if (cell < first) first = cell, msg = e.what();
    }
  }
  if (first < n) throw ConfigError("", msg);
}

bool cell_job(const SweepConfig& cfg, const SnapshotSet& snaps, size_t cell, PrefixCache* cache, BatchJob& job,
              CellResult& c) {
  job.id = cell;
  job.sc = cfg.cell_scenario(cell);
  job.m = make_model(job.sc.model);
  job.start = nullptr;
  job.prefix.reset();
  if (job.sc.start == StartKind::snapshot) {
    job.start = &snaps.snaps[snaps.index_of(cfg, cell)];
    if (!job.start->converged) {
      c = CellResult{};
      c.done = true;
      c.outcome = CellOutcome::no_gait;
      c.no_gait_reason = no_gait_reason_of(*job.start, job.sc.snapshot);
      return false;
    }
  }
  if (cache) job.prefix = cache->get(cell, job.sc, job.start);
  return true;
}

CellResult run_cell(const SweepConfig& cfg, const SnapshotSet& snaps, size_t cell, PrefixCache* cache,
                    long* steps) {
  BatchJob job;
  CellResult c;
  if (!cell_job(cfg, snaps, cell, cache, job, c)) return c;
  const RunResult r = job.prefix ? simulate_from(*job.prefix, job.m, job.sc) : simulate(job.m, job.sc, job.start);
  if (steps) *steps = r.rk4_steps - (job.prefix ? prefix_steps(*job.prefix) : 0);
  return cell_result_from(r, cfg.horizon);
}

namespace {

// the cells of the shard, and those of them the journal did not hold
struct Plan {
  size_t mine = 0;
  std::vector<size_t> todo;
};

Plan plan(const Shard& shard, const std::vector<CellResult>& cells) {
  Plan p;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (!shard.owns(i)) continue;
    ++p.mine;
    if (!cells[i].done) p.todo.push_back(i);
  }
  return p;
}

}  // namespace

SweepOutcome run_sweep(const SweepConfig& cfg, const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  SweepOutcome out;
  SurvivalMap& map = out.map;
  map.cells.assign(cfg.cells(), CellResult{});  // preallocated slots, one per cell
  map.shard = opt.shard;
  map.sharded = opt.sharded;

  validate_cells(cfg, opt.shard, threads);  // nothing is written for a config that cannot run
  std::unique_ptr<Journal> journal;
  size_t loaded = 0;
  if (!opt.journal_path.empty())
    journal = std::make_unique<Journal>(opt.journal_path, cfg, opt.shard, opt.sharded, map.cells, loaded);
  Plan p = plan(opt.shard, map.cells);
  const auto ts = std::chrono::steady_clock::now();
  const SnapshotSet snaps = make_snapshots(cfg, threads, opt.shard, opt.stop);
  map.run.snapshot_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
  for (size_t k = 0; k < snaps.snaps.size(); ++k)
    map.snapshots.push_back(snaps.computed[k] ? snapshot_summary(snaps.snaps[k]) : Json(nullptr));
  const std::unique_ptr<PrefixCache> prefixes = opt.share_prefixes ? plan_prefixes(cfg, p.todo) : nullptr;

  CellLoop loop(cfg, snaps, opt, map, journal.get(), prefixes.get(), p.mine);
  const size_t resumed = p.mine - p.todo.size();
  loop.done = resumed;
  loop.run(p.todo, threads);
  loop.finish();

  out.interrupted = loop.done < p.mine;
  map.run.threads = threads;
  map.run.engine = engine_name(opt.engine);
  map.run.simd = simd_target();
  map.run.cells_resumed = loaded;
  map.run.cells_run = loop.done - resumed;
  map.run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  map.run.peak_rss_mb = peak_rss_mb();
  map.run.cell_rk4_steps = loop.cell_steps + (prefixes ? prefixes->steps() : 0);
  map.run.rk4_steps = map.run.cell_rk4_steps + snapshot_steps(snaps);
  if (!out.interrupted && journal) journal.reset();
  return out;
}

}  // namespace reinit
