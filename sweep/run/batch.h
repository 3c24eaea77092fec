// Many scenarios of one model from one start, run as a list: the one entry point through which
// `reinit mfpt`, the policy tuning and `reinit optimize` run their independent runs. The batch
// engine (core/engine/batch) steps them in SIMD lanes, a batch per thread, each lane refilled
// with the next scenario as its run ends; the scalar engine runs them one at a time per thread
// (OpenMP). The results are the same bits with either engine and on any number of threads.
#pragma once

#include <exception>
#include <functional>
#include <vector>

#include "core/engine/batch.h"
#include "core/engine/simulate.h"
#include "core/model/model.h"

namespace reinit {

// the engine and its lanes for a list of runs
struct RunEngine {
  Engine engine = Engine::batch;
  int width = 0;  // lanes of the batch engine (0: the instruction set's)
};

// the results in the order of `list`; the first failing scenario's error (by position) is
// rethrown after the others have run
std::vector<RunResult> run_scenarios(const Model& m, const std::vector<Scenario>& list, const Snapshot* start,
                                     int threads, RunEngine e = {});

// n runs as a stream: make(k) gives the k-th scenario (called once per k, serialised), done(k,
// result or null, error) receives each as it ends (serialised, in any order; it must not throw).
// Once stop() (may be empty) returns true no further run begins; the runs begun are finished
using ScenarioMaker = std::function<Scenario(size_t k)>;
using ScenarioDone = std::function<void(size_t k, const RunResult* r, std::exception_ptr error)>;
void stream_scenarios(const Model& m, size_t n, const ScenarioMaker& make, const Snapshot* start, int threads,
                      RunEngine e, const ScenarioDone& done, const std::function<bool()>& stop = {});

}  // namespace reinit
