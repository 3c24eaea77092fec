#include "sweep/runner.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>

#include <omp.h>
#include <sys/resource.h>

#include "sweep/journal.h"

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

CellResult run_cell(const SweepConfig& cfg, const SnapshotSet& snaps, size_t cell, PrefixCache* cache,
                    long* steps) {
  const Scenario sc = cfg.cell_scenario(cell);
  const Model m = make_model(sc.model);
  const Snapshot* start = nullptr;
  if (sc.start == StartKind::snapshot) {
    start = &snaps.snaps[snaps.index_of(cfg, cell)];
    if (!start->converged) {
      CellResult c;
      c.done = true;
      c.outcome = CellOutcome::no_gait;
      c.no_gait_reason = no_gait_reason_of(*start, sc.snapshot);
      return c;
    }
  }
  if (cache) {
    const std::shared_ptr<const RunPrefix> p = cache->get(cell, sc, start);
    if (p) {
      const RunResult r = simulate_from(*p, m, sc);
      if (steps) *steps = r.rk4_steps - prefix_steps(*p);
      return cell_result_from(r, cfg.horizon);
    }
  }
  const RunResult r = simulate(m, sc, start);
  if (steps) *steps = r.rk4_steps;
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

// the parallel loop over the cells to run: results into their slots, journal lines, progress
struct CellLoop {
  CellLoop(const SweepConfig& c, const SnapshotSet& s, const SweepOptions& o, SurvivalMap& m, Journal* j,
           PrefixCache* p, size_t n)
      : cfg(c), snaps(s), opt(o), map(m), journal(j), prefixes(p), mine(n) {}

  const SweepConfig& cfg;
  const SnapshotSet& snaps;
  const SweepOptions& opt;
  SurvivalMap& map;
  Journal* journal;
  PrefixCache* prefixes;
  size_t mine;

  std::mutex mu;          // serialises the rest
  size_t done = 0;        // cells of the shard finished, resumed ones included
  long cell_steps = 0;
  size_t first_error_cell = std::numeric_limits<size_t>::max();
  std::string first_error, io_error;
  std::atomic<bool> failed{false};  // the journal cannot be written: stop taking cells

  void run(const std::vector<size_t>& todo, int threads) {
    if (opt.progress) opt.progress(done, mine);
    // dynamic schedule: cells end early when the walker falls or recovers, so their costs
    // differ by 10x; each cell builds its own walker (the per-thread Data) from the const Model
    #pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long k = 0; k < static_cast<long>(todo.size()); ++k) {
      if ((opt.stop && opt.stop->load()) || failed.load()) continue;
      const size_t cell = todo[static_cast<size_t>(k)];
      CellResult c;
      std::string err;
      long steps = 0;
      try {
        c = run_cell(cfg, snaps, cell, prefixes, &steps);
      } catch (const std::exception& e) {
        err = e.what();
      }
      if (prefixes) prefixes->done(cell);
      record(cell, c, steps, err);
    }
  }

  void record(size_t cell, const CellResult& c, long steps, const std::string& err) {
    std::lock_guard<std::mutex> lock(mu);
    if (!err.empty()) {
      if (cell < first_error_cell) first_error_cell = cell, first_error = err;
      return;
    }
    map.cells[cell] = c;
    cell_steps += steps;
    try {  // nothing may leave the parallel region
      if (journal) journal->append(cell, c);
      ++done;
      if (opt.progress) opt.progress(done, mine);
    } catch (const std::exception& e) {
      if (io_error.empty()) io_error = e.what();
      failed = true;
    }
  }

  void finish() const {
    if (!io_error.empty())
      throw std::runtime_error(io_error + " (the journal keeps the cells written before; free the space and rerun to resume)");
    if (journal) journal->sync();
    if (!first_error.empty()) throw ConfigError("cell " + std::to_string(first_error_cell), first_error);
  }
};

// a group's cells one after another, so that few prefixes are kept at a time
std::unique_ptr<PrefixCache> plan_prefixes(const SweepConfig& cfg, std::vector<size_t>& todo) {
  auto prefixes = std::make_unique<PrefixCache>(cfg, todo);
  std::stable_sort(todo.begin(), todo.end(),
                   [&](size_t a, size_t b) { return prefixes->group_of(a) < prefixes->group_of(b); });
  return prefixes;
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
  const SnapshotSet snaps = make_snapshots(cfg, threads, opt.shard, opt.stop);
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
  map.run.cells_resumed = loaded;
  map.run.cells_run = loop.done - resumed;
  map.run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  map.run.peak_rss_mb = peak_rss_mb();
  map.run.rk4_steps = loop.cell_steps + (prefixes ? prefixes->steps() : 0) + snapshot_steps(snaps);
  if (!out.interrupted && journal) journal.reset();
  return out;
}

}  // namespace reinit
