// Shared helpers of the tests of sweeps and the searches built on them (sweep, sample, critical,
// batch): comparing maps cell by cell, and one run made on 1 and 2 threads.
#pragma once

#include <cstddef>

#include "sweep/run/runner.h"
#include "sweep/store/survival_map.h"

namespace reinit::test {

// how many cells of the two maps differ in any bit (same_bits); maps of different sizes
// differ in every cell of the larger
inline size_t differing_cells(const SurvivalMap& a, const SurvivalMap& b) {
  if (a.cells.size() != b.cells.size()) return a.cells.size() > b.cells.size() ? a.cells.size() : b.cells.size();
  size_t n = 0;
  for (size_t i = 0; i < a.cells.size(); ++i) n += !same_bits(a.cells[i], b.cells[i]);
  return n;
}

// one run made three ways: on 1 thread, on 2, and on 2 without shared prefixes
template <class Out>
struct ThreeWays {
  Out one, two, plain;
};
// run(cfg, options) three ways: run_sweep, run_critical
template <class Config, class Run>
auto run_three_ways(const Config& cfg, Run run) -> ThreeWays<decltype(run(cfg, SweepOptions{}))> {
  SweepOptions one, two, plain;
  one.threads = 1;
  two.threads = 2;
  plain.threads = 2;
  plain.share_prefixes = false;
  return {run(cfg, one), run(cfg, two), run(cfg, plain)};
}

}  // namespace reinit::test
