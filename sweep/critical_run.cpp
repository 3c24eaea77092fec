#include "sweep/critical_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>

#include <omp.h>

#include "sweep/journal.h"

namespace reinit {

namespace {

struct Stopped {};  // a stop signal reached a point's search: leave the point unfinished
struct JournalFailed {  // the journal could not be written (disk full): end the run cleanly
  std::string what;
};

// both ends of every point's interval parse (cross-field checks are monotone in one field)
void validate_points(const CriticalConfig& cfg, const std::vector<size_t>& points, int threads) {
  size_t first = cfg.points();
  std::string msg;
  #pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
  for (long i = 0; i < static_cast<long>(points.size()); ++i) {
    const size_t p = points[static_cast<size_t>(i)];
    try {
      cfg.lattice.cell_scenario(cfg.cell(p, 0));
      cfg.lattice.cell_scenario(cfg.cell(p, cfg.spec.intervals));
    } catch (const ConfigError& e) {
      #pragma omp critical(reinit_point_error)
      if (p < first) first = p, msg = e.what();
    }
  }
  if (first < cfg.points()) throw ConfigError("", msg);
}

// what the search threads share: the lattice's cells (each belongs to one point, so one
// thread), the journal and the counters (under mu)
struct Shared {
  const CriticalConfig& cfg;
  const SnapshotSet& snaps;
  PrefixCache* prefixes;
  std::vector<CellResult> cells;
  std::unique_ptr<Journal> journal;
  const std::atomic<bool>* stop;
  std::mutex mu;
  long cell_steps = 0;
  size_t cells_run = 0;
};

CellOutcome run_value(Shared& sh, size_t point, long k) {
  const size_t cell = sh.cfg.cell(point, static_cast<size_t>(k));
  if (sh.cells[cell].done) return sh.cells[cell].outcome;  // from the journal
  if (sh.stop && sh.stop->load()) throw Stopped{};
  long steps = 0;
  const CellResult c = run_cell(sh.cfg.lattice, sh.snaps, cell, sh.prefixes, &steps);
  std::lock_guard<std::mutex> lock(sh.mu);
  sh.cells[cell] = c;
  sh.cell_steps += steps;
  ++sh.cells_run;
  try {
    if (sh.journal) sh.journal->append(cell, c);
  } catch (const std::exception& e) {
    throw JournalFailed{e.what()};
  }
  return c.outcome;
}


// points of one prefix group one after another, so that few prefixes are kept at a time
std::unique_ptr<PrefixCache> plan_prefixes(const CriticalConfig& cfg, std::vector<size_t>& mine) {
  std::vector<size_t> planned;  // every lattice cell of this run's points
  for (size_t p : mine)
    for (size_t k = 0; k <= cfg.spec.intervals; ++k) planned.push_back(cfg.cell(p, k));
  auto prefixes = std::make_unique<PrefixCache>(cfg.lattice, planned);
  std::stable_sort(mine.begin(), mine.end(), [&](size_t a, size_t b) {
    return prefixes->group_of(cfg.cell(a, 0)) < prefixes->group_of(cfg.cell(b, 0));
  });
  return prefixes;
}

// every point's search, OpenMP over points; the points finished
size_t search_points(Shared& sh, const std::vector<size_t>& mine, const SweepOptions& opt, int threads,
                     std::vector<CriticalPoint>& out) {
  const CriticalConfig& cfg = sh.cfg;
  size_t done = 0, first_error_point = cfg.points();
  std::string first_error, io_error;
  std::atomic<bool> failed{false};
  if (opt.progress) opt.progress(0, mine.size());
  #pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < static_cast<long>(mine.size()); ++i) {
    if ((opt.stop && opt.stop->load()) || failed.load()) continue;
    const size_t p = mine[static_cast<size_t>(i)];
    CriticalPoint r;
    std::string err;
    bool io = false;
    try {
      r = search_point(cfg.spec, [&](long k) { return run_value(sh, p, k); });
    } catch (const Stopped&) {
    } catch (const JournalFailed& e) {
      err = e.what;
      io = true;
    } catch (const std::exception& e) {
      err = e.what();
    }
    if (sh.prefixes)
      for (size_t k = 0; k <= cfg.spec.intervals; ++k) sh.prefixes->done(cfg.cell(p, k));
    std::lock_guard<std::mutex> lock(sh.mu);
    if (io) {
      if (io_error.empty()) io_error = err;
      failed = true;
    } else if (!err.empty()) {
      if (p < first_error_point) first_error_point = p, first_error = err;
    } else if (r.done) {
      out[p] = std::move(r);
      ++done;
      if (opt.progress) opt.progress(done, mine.size());
    }
  }
  if (!io_error.empty())
    throw std::runtime_error(io_error + " (the journal keeps the cells written before; free the space and rerun to resume)");
  if (sh.journal) sh.journal->sync();
  if (!first_error.empty()) throw ConfigError("point " + std::to_string(first_error_point), first_error);
  return done;
}

}  // namespace

CriticalRun run_critical(const CriticalConfig& cfg, const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  CriticalRun out;
  out.points.assign(cfg.points(), CriticalPoint{});
  out.shard = opt.shard;
  out.sharded = opt.sharded;
  std::vector<size_t> mine;
  for (size_t p = 0; p < cfg.points(); ++p)
    if (opt.shard.owns(p)) mine.push_back(p);
  validate_points(cfg, mine, threads);  // nothing is written for a config that cannot run

  const SnapshotSet snaps = make_snapshots(cfg.lattice, threads, Shard{}, opt.stop);
  for (size_t k = 0; k < snaps.snaps.size(); ++k)
    out.snapshots.push_back(snaps.computed[k] ? snapshot_summary(snaps.snaps[k]) : Json(nullptr));
  const std::unique_ptr<PrefixCache> prefixes = opt.share_prefixes ? plan_prefixes(cfg, mine) : nullptr;
  Shared sh{cfg, snaps, prefixes.get(), std::vector<CellResult>(cfg.lattice.cells()), nullptr, opt.stop, {}, 0, 0};
  size_t loaded = 0;
  // cells are cells of the lattice whatever the shard, so the journal is not tied to one
  if (!opt.journal_path.empty())
    sh.journal = std::make_unique<Journal>(opt.journal_path, cfg.lattice, Shard{}, false, sh.cells, loaded);
  const size_t done = search_points(sh, mine, opt, threads, out.points);
  out.interrupted = done < mine.size();
  out.run.threads = threads;
  out.run.cells_resumed = loaded;
  out.run.cells_run = sh.cells_run;
  out.run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.run.peak_rss_mb = peak_rss_mb();
  out.run.rk4_steps = sh.cell_steps + (prefixes ? prefixes->steps() : 0) + snapshot_steps(snaps);
  return out;
}

}  // namespace reinit
