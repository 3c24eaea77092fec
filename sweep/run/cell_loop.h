// The parallel loop over a list of cells to run (a sweep's, or one level of an adaptive map):
// OpenMP with a dynamic schedule, results into their slots of a map, a journal line per cell,
// progress, and errors kept until the loop ends (nothing may leave the parallel region).
#pragma once

#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sweep/run/runner.h"
#include "sweep/store/journal.h"

namespace reinit {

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
  size_t mine;  // the progress total

  std::mutex mu;          // serialises the rest
  size_t done = 0;        // cells finished, resumed ones included
  long cell_steps = 0;
  size_t first_error_cell = std::numeric_limits<size_t>::max();
  std::string first_error, io_error;
  std::atomic<bool> failed{false};  // the journal cannot be written: stop taking cells

  void run(const std::vector<size_t>& todo, int threads);
  // the same with the batch engine: on each thread a batch whose lanes take the next cells
  void run_batch(const std::vector<size_t>& todo, int threads);
  void record(size_t cell, const CellResult& c, long steps, const std::string& err);
  // throws the first error: the journal's (runtime_error), else the first cell's (ConfigError)
  void finish() const;
};

// a prefix cache planned for these cells, and the cells reordered so that a group's cells run
// one after another (few prefixes are kept at a time)
std::unique_ptr<PrefixCache> plan_prefixes(const SweepConfig& cfg, std::vector<size_t>& todo);

}  // namespace reinit
