// The batch engine: walkers integrated in lockstep, one per SIMD lane (core/physics/lanes.h), each lane
// with its own run (drive, events, stop rules: the scalar engine's Run, core/engine/run.h). After
// each step the lanes' clearances and finiteness come back as vectors; only lanes where an
// event can fire run the scalar event code (touchdown, BSP, section, fall, divergence), and a
// lane whose run ends is refilled with the next job at once. A run's result is bit for bit the
// scalar engine's (tests/batch_test.cpp).
#pragma once

#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/engine/simulate.h"

namespace reinit {

enum class Engine { scalar, batch };
const char* engine_name(Engine e);

// one run for a lane: its scenario and model (owned: the lane keeps them while it runs), its
// start snapshot (start "snapshot") or a paused prefix to resume (core/engine/simulate.h)
struct BatchJob {
  size_t id = 0;
  Scenario sc;
  Model m;
  const Snapshot* start = nullptr;
  std::shared_ptr<const RunPrefix> prefix;
};

// the next job into `job` (false: none is left); called between steps, never concurrently
using BatchNext = std::function<bool(BatchJob& job)>;
// a finished job: its result, or (result null) the exception its run threw
using BatchDone = std::function<void(const BatchJob& job, const RunResult* result, std::exception_ptr error)>;

// run jobs `width` lanes at a time (width 0: the instruction set's, core/physics/lanes.h simd_lanes)
// until next() has none left. Lanes share one model: a job whose model differs from the
// running lanes' waits until they have finished
void run_batch(int width, const BatchNext& next, const BatchDone& done);

// the lanes for `jobs` runs over `threads` batches: `width` (0: the instruction set's), halved
// while half of it still holds each thread's share (a short list runs no idle lanes)
int width_for(size_t jobs, int threads, int width);

// the entry point for lists of runs (mfpt, critical, optimize): every job run, the results in
// the jobs' order; the first error is thrown (as ConfigError or runtime_error) after all ran
std::vector<RunResult> run_jobs(std::vector<BatchJob> jobs, Engine engine = Engine::batch, int width = 0);

}  // namespace reinit
