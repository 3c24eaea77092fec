#include "sweep/run/cell_loop.h"

#include <algorithm>

#include <omp.h>

namespace reinit {

void CellLoop::run(const std::vector<size_t>& todo, int threads) {
  if (opt.progress) opt.progress(done, mine);
  if (opt.engine == Engine::batch) return run_batch(todo, threads);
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

void CellLoop::run_batch(const std::vector<size_t>& todo, int threads) {
  std::atomic<size_t> next_k{0};
  // a thread's next cell that needs a run; cells that need none (no gait) or fail to parse are
  // recorded on the way
  auto next = [&](BatchJob& job) {
    for (;;) {
      if ((opt.stop && opt.stop->load()) || failed.load()) return false;
      const size_t k = next_k++;
      if (k >= todo.size()) return false;
      const size_t cell = todo[k];
      CellResult c;
      try {
        if (cell_job(cfg, snaps, cell, prefixes, job, c)) return true;
        if (prefixes) prefixes->done(cell);
        record(cell, c, 0, "");
      } catch (const std::exception& e) {
        if (prefixes) prefixes->done(cell);
        record(cell, c, 0, e.what());
      }
    }
  };
  auto finished = [&](const BatchJob& job, const RunResult* r, std::exception_ptr e) {
    std::string err;
    CellResult c;
    long steps = 0;
    if (r) {
      c = cell_result_from(*r, cfg.horizon);
      steps = r->rk4_steps - (job.prefix ? prefix_steps(*job.prefix) : 0);
    } else {
      try {
        std::rethrow_exception(e);
      } catch (const std::exception& ex) {
        err = ex.what();
      }
    }
    if (prefixes) prefixes->done(job.id);
    record(job.id, c, steps, err);
  };
  #pragma omp parallel num_threads(threads)
  reinit::run_batch(opt.width, next, finished);
}

void CellLoop::record(size_t cell, const CellResult& c, long steps, const std::string& err) {
  std::lock_guard<std::mutex> lock(mu);
  if (!err.empty()) {
    if (cell < first_error_cell) first_error_cell = cell, first_error = err;
    return;
  }
  map.cells[cell] = c;
  cell_steps += steps;
  if (opt.cell_steps) (*opt.cell_steps)[cell] = steps;
  try {  // nothing may leave the parallel region
    if (journal) journal->append(cell, c);
    ++done;
    if (opt.progress) opt.progress(done, mine);
  } catch (const std::exception& e) {
    if (io_error.empty()) io_error = e.what();
    failed = true;
  }
}

void CellLoop::finish() const {
  if (!io_error.empty())
    throw std::runtime_error(io_error + " (the journal keeps the cells written before; free the space and rerun to resume)");
  if (journal) journal->sync();
  if (!first_error.empty()) throw ConfigError("cell " + std::to_string(first_error_cell), first_error);
}

std::unique_ptr<PrefixCache> plan_prefixes(const SweepConfig& cfg, std::vector<size_t>& todo) {
  auto prefixes = std::make_unique<PrefixCache>(cfg, todo);
  std::stable_sort(todo.begin(), todo.end(),
                   [&](size_t a, size_t b) { return prefixes->group_of(a) < prefixes->group_of(b); });
  return prefixes;
}

}  // namespace reinit
