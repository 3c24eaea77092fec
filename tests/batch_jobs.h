// Support shared by tests and benchmarks (no test framework): the runs the batch engine is
// checked and timed on (tests/batch_test.cpp, bench/bench_rhs.cpp).
#pragma once

#include <vector>

#include "core/engine/batch.h"

namespace reinit::test {

// `n` jobs of one model from one start: job k is `sc` with one more push, at `onset_time` [s]
// and of force k * force_step [N]
inline std::vector<BatchJob> timed_push_jobs(const Model& m, const Scenario& sc, const Snapshot& start, int n,
                                             double force_step, double onset_time) {
  std::vector<BatchJob> jobs;
  for (int k = 0; k < n; ++k) {
    BatchJob j;
    j.sc = sc;
    Push p;
    p.force = force_step * k;
    p.onset.after = OnsetRef::time;
    p.onset.time = onset_time;
    j.sc.pushes.push_back(p);
    j.m = m;
    j.start = &start;
    jobs.push_back(j);
  }
  return jobs;
}

}  // namespace reinit::test
