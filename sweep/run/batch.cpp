#include "sweep/run/batch.h"

#include <mutex>

#include <omp.h>

namespace reinit {

void stream_scenarios(const Model& m, size_t n, const ScenarioMaker& make, const Snapshot* start, int threads,
                      RunEngine e, const ScenarioDone& done, const std::function<bool()>& stop) {
  std::mutex mu;
  size_t next_k = 0;
  // the next run's index and scenario; false once none is left or a stop is asked for
  // (a scenario make() refuses is reported as that run's error)
  const auto take = [&](size_t& k, Scenario& sc) {
    std::lock_guard<std::mutex> lock(mu);
    for (;;) {
      if (next_k >= n || (stop && stop())) return false;
      k = next_k++;
      try {
        sc = make(k);
        return true;
      } catch (...) {
        done(k, nullptr, std::current_exception());
      }
    }
  };
  const auto finished = [&](size_t k, const RunResult* r, std::exception_ptr err) {
    std::lock_guard<std::mutex> lock(mu);
    done(k, r, err);
  };
  if (e.engine == Engine::batch) {
    const BatchNext next = [&](BatchJob& job) {
      if (!take(job.id, job.sc)) return false;
      job.m = m;
      job.start = start;
      job.prefix.reset();
      return true;
    };
    const BatchDone on_done = [&](const BatchJob& job, const RunResult* r, std::exception_ptr err) {
      finished(job.id, r, err);
    };
    const int width = width_for(n, threads, e.width);
    #pragma omp parallel num_threads(threads)
    run_batch(width, next, on_done);
    return;
  }
  // dynamic: a run ends at its fall, so costs differ by 10x and more
  #pragma omp parallel num_threads(threads)
  {
    size_t k = 0;
    Scenario sc;
    while (take(k, sc)) {
      try {
        const RunResult r = simulate(m, sc, start);
        finished(k, &r, nullptr);
      } catch (...) {
        finished(k, nullptr, std::current_exception());
      }
    }
  }
}

std::vector<RunResult> run_scenarios(const Model& m, const std::vector<Scenario>& list, const Snapshot* start,
                                     int threads, RunEngine e) {
  std::vector<RunResult> out(list.size());
  std::vector<std::exception_ptr> errors(list.size());
  stream_scenarios(
      m, list.size(), [&](size_t k) { return list[k]; }, start, threads, e,
      [&](size_t k, const RunResult* r, std::exception_ptr err) {
        if (r) out[k] = *r;
        errors[k] = err;
      });
  for (const std::exception_ptr& err : errors)
    if (err) std::rethrow_exception(err);
  return out;
}

}  // namespace reinit
