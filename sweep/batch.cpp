#include "sweep/batch.h"

#include <exception>
#include <limits>
#include <string>

#include <omp.h>

namespace reinit {

std::vector<RunResult> run_scenarios(const Model& m, const std::vector<Scenario>& list, const Snapshot* start,
                                     int threads) {
  std::vector<RunResult> out(list.size());
  std::vector<std::exception_ptr> errors(list.size());
  // dynamic schedule: a run ends at its fall, so costs differ by 10x and more
  #pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < static_cast<long>(list.size()); ++i) {
    const size_t k = static_cast<size_t>(i);
    try {
      out[k] = simulate(m, list[k], start);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace reinit
