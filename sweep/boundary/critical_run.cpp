#include "sweep/boundary/critical_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <omp.h>

#include "core/physics/lanes.h"
#include "sweep/store/journal.h"

namespace reinit {

namespace {

struct Need {};  // a point's search reached a value not run yet: it waits for the next round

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

// what the rounds share: the lattice's cells, the errors of cells that failed, the journal and
// the counters (recording is under mu)
struct Shared {
  const CriticalConfig& cfg;
  const SnapshotSet& snaps;
  PrefixCache* prefixes;
  std::vector<CellResult> cells;
  std::unique_ptr<Journal> journal;
  std::mutex mu;
  std::map<size_t, std::string> errors;  // cell -> what its run threw
  std::string io_error;                  // the journal could not be written
  long cell_steps = 0;
  size_t cells_run = 0;
};

void record(Shared& sh, size_t cell, const CellResult* c, long steps, const std::string& err) {
  std::lock_guard<std::mutex> lock(sh.mu);
  if (!c) {
    sh.errors[cell] = err;
    return;
  }
  sh.cells[cell] = *c;
  sh.cell_steps += steps;
  ++sh.cells_run;
  try {  // nothing may leave the parallel region
    if (sh.journal) sh.journal->append(cell, *c);
  } catch (const std::exception& e) {
    if (sh.io_error.empty()) sh.io_error = e.what();
  }
}

// one round's cells, with the engine's lanes (a batch per thread) or one at a time per thread;
// a stop signal or a journal failure keeps further cells from starting
void run_cells(Shared& sh, const std::vector<size_t>& todo, const SweepOptions& opt, int threads) {
  const auto halted = [&] {
    if (opt.stop && opt.stop->load()) return true;
    std::lock_guard<std::mutex> lock(sh.mu);
    return !sh.io_error.empty();
  };
  std::atomic<size_t> next_k{0};
  if (opt.engine == Engine::scalar) {
    #pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < static_cast<long>(todo.size()); ++i) {
      if (halted()) continue;
      const size_t cell = todo[static_cast<size_t>(i)];
      long steps = 0;
      try {
        const CellResult c = run_cell(sh.cfg.lattice, sh.snaps, cell, sh.prefixes, &steps);
        record(sh, cell, &c, steps, "");
      } catch (const std::exception& e) {
        record(sh, cell, nullptr, 0, e.what());
      }
    }
    return;
  }
  const BatchNext next = [&](BatchJob& job) {
    for (;;) {
      const size_t k = next_k++;
      if (k >= todo.size() || halted()) return false;
      CellResult c;
      try {
        if (cell_job(sh.cfg.lattice, sh.snaps, todo[k], sh.prefixes, job, c)) return true;
        record(sh, todo[k], &c, 0, "");
      } catch (const std::exception& e) {
        record(sh, todo[k], nullptr, 0, e.what());
      }
    }
  };
  const BatchDone done = [&](const BatchJob& job, const RunResult* r, std::exception_ptr e) {
    if (r) {
      const CellResult c = cell_result_from(*r, sh.cfg.lattice.horizon);
      record(sh, job.id, &c, r->rk4_steps - (job.prefix ? prefix_steps(*job.prefix) : 0), "");
      return;
    }
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& ex) {
      record(sh, job.id, nullptr, 0, ex.what());
    }
  };
  const int width = width_for(todo.size(), threads, opt.width);
  #pragma omp parallel num_threads(threads)
  run_batch(width, next, done);
}

// the outcome at lattice index k of point p if its cell has run; else the cells the search
// needs next go to `need` (every scan value not run yet, since the search asks for them all
// first; past the scan the one value) and Need is thrown
CellOutcome known_value(Shared& sh, const std::vector<long>& scan, size_t p, long k, std::vector<size_t>& need) {
  const size_t cell = sh.cfg.cell(p, static_cast<size_t>(k));
  if (sh.cells[cell].done) return sh.cells[cell].outcome;
  const auto err = sh.errors.find(cell);
  if (err != sh.errors.end()) throw std::runtime_error(err->second);
  if (std::find(scan.begin(), scan.end(), k) == scan.end()) {
    need.push_back(cell);
  } else {
    for (long s : scan) {
      const size_t c = sh.cfg.cell(p, static_cast<size_t>(s));
      if (!sh.cells[c].done && !sh.errors.count(c)) need.push_back(c);
    }
  }
  throw Need{};
}

// what the rounds of a block of points leave: the points finished and the first error by point
struct BlockState {
  size_t done = 0, first_error_point = 0;
  std::string first_error;
};

// one block of points in rounds: each round replays every open point's search on the values
// run so far, collects the values each needs next and runs them all at once (lanes across
// points: a bisection level of every point in one round). A point's search is a pure
// function of its outcomes, so the results are those of searching each point alone
void search_block(Shared& sh, std::vector<size_t> open, const SweepOptions& opt, int threads,
                  std::vector<CriticalPoint>& out, BlockState& st, size_t total) {
  const CriticalConfig& cfg = sh.cfg;
  const std::vector<long> scan = scan_indices(cfg.spec);
  while (!open.empty() && !(opt.stop && opt.stop->load()) && sh.io_error.empty()) {
    std::vector<size_t> need, still;
    for (size_t p : open) {
      std::string err;
      try {
        CriticalPoint r = search_point(cfg.spec, [&](long k) { return known_value(sh, scan, p, k, need); });
        out[p] = std::move(r);
        ++st.done;
        if (opt.progress) opt.progress(st.done, total);
      } catch (const Need&) {
        still.push_back(p);
        continue;
      } catch (const std::exception& e) {
        if (p < st.first_error_point) st.first_error_point = p, st.first_error = e.what();
      }
      if (sh.prefixes)
        for (size_t k = 0; k <= cfg.spec.intervals; ++k) sh.prefixes->done(cfg.cell(p, k));
    }
    open.swap(still);
    // equal critical values side by side: when the critical axis is a model parameter, the
    // lanes of a batch share their model
    std::stable_sort(need.begin(), need.end(), [&](size_t a, size_t b) {
      return a % (cfg.spec.intervals + 1) < b % (cfg.spec.intervals + 1);
    });
    if (!need.empty()) run_cells(sh, need, opt, threads);
  }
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

// every point's search, in blocks of points (the prefixes of a block's points live together);
// the points finished
size_t search_points(Shared& sh, const std::vector<size_t>& mine, const SweepOptions& opt, int threads,
                     std::vector<CriticalPoint>& out) {
  const CriticalConfig& cfg = sh.cfg;
  BlockState st;
  st.first_error_point = cfg.points();
  if (opt.progress) opt.progress(0, mine.size());
  const size_t block = 128 * static_cast<size_t>(threads);
  for (size_t at = 0; at < mine.size(); at += block) {
    if ((opt.stop && opt.stop->load()) || !sh.io_error.empty()) break;
    const std::vector<size_t> open(mine.begin() + static_cast<long>(at),
                                   mine.begin() + static_cast<long>(std::min(mine.size(), at + block)));
    search_block(sh, open, opt, threads, out, st, mine.size());
  }
  if (!sh.io_error.empty())
    throw std::runtime_error(sh.io_error + " (the journal keeps the cells written before; free the space and rerun to resume)");
  if (sh.journal) sh.journal->sync();
  if (!st.first_error.empty()) throw ConfigError("point " + std::to_string(st.first_error_point), st.first_error);
  return st.done;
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
  Shared sh{cfg, snaps, prefixes.get(), std::vector<CellResult>(cfg.lattice.cells()), nullptr, {}, {}, {}, 0, 0};
  size_t loaded = 0;
  // cells are cells of the lattice whatever the shard, so the journal is not tied to one
  if (!opt.journal_path.empty())
    sh.journal = std::make_unique<Journal>(opt.journal_path, cfg.lattice, Shard{}, false, sh.cells, loaded);
  const size_t done = search_points(sh, mine, opt, threads, out.points);
  out.interrupted = done < mine.size();
  out.run.threads = threads;
  out.run.engine = engine_name(opt.engine);
  out.run.simd = simd_target();
  out.run.cells_resumed = loaded;
  out.run.cells_run = sh.cells_run;
  out.run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.run.peak_rss_mb = peak_rss_mb();
  out.run.rk4_steps = sh.cell_steps + (prefixes ? prefixes->steps() : 0) + snapshot_steps(snaps);
  return out;
}

}  // namespace reinit
