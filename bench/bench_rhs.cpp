// Cost of the hot path: one right-hand side, one RK4 step, one walker step with events, and
// one simulated second, for the default model on its steady gait at dt = 5e-4. Beside it the
// baseline: the body's part done densely, P(x) and Q formed and P xdd = Q solved by an Eigen
// LLT (no neurons, no rest of the derivative: a lower bound of a dense right-hand side, which
// would do that and everything else rhs() does). The RK4 step is timed twice: the generic
// core/physics/rk4.h over rhs() (which no production path calls) and the lanes' kernel at
// width 1 (the walker's own, rk4_step_ns_w1 below). Then the
// lanes: an RK4 step of widths 1, 2, 4 and 8 per walker, and the batch engine's cost per
// walker-step over whole runs (events included) beside the scalar engine's, on the best
// instruction set of the machine and on AVX2.
//
//   build/release/bench_rhs [seconds_per_measurement]
//
// Prints one JSON object (docs/performance.md quotes it).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/engine/batch.h"
#include "core/engine/simulate.h"
#include "core/physics/dynamics.h"
#include "core/physics/lanes.h"
#include "core/physics/rk4.h"
#include "tests/batch_jobs.h"

using namespace reinit;
using Clock = std::chrono::steady_clock;

namespace {

volatile double sink;

template <class F>
double ns_per_call(F f, double budget_s) {
  long reps = 1000;
  for (;;) {
    const auto t0 = Clock::now();
    for (long i = 0; i < reps; ++i) f();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (s > budget_s) return s * 1e9 / static_cast<double>(reps);
    reps *= 2;
  }
}

// the engine's cost per walker-step over whole runs: `runs` runs of `seconds` from the snapshot
// with a push each (events, drive and stop rules included)
double engine_step_ns(const Model& m, const Scenario& sc, const Snapshot& snap, Engine e, int width, double budget_s) {
  Scenario run = sc;
  run.stop.duration = 2.0;
  const std::vector<BatchJob> jobs = test::timed_push_jobs(m, run, snap, 32, 2.0, 0.4);
  long steps = 0;
  const auto t0 = Clock::now();
  do {
    for (const RunResult& r : run_jobs(jobs, e, width)) steps += r.rk4_steps;
  } while (std::chrono::duration<double>(Clock::now() - t0).count() < budget_s);
  return std::chrono::duration<double>(Clock::now() - t0).count() * 1e9 / static_cast<double>(steps);
}

// one RK4 step of `width` walkers in lanes, per walker
double lanes_rk4_ns(const Model& m, const std::vector<State>& xs, const std::vector<Discrete>& ds, double dt,
                    int width, double budget_s) {
  std::vector<double> x(kStateSize * width), work(rk4_work_size(width)), terms(kTermsSize * width), dts(width, dt);
  LaneDiscrete ld;
  for (int j = 0; j < width; ++j) {
    for (int i = 0; i < kStateSize; ++i) x[i * width + j] = xs[static_cast<size_t>(j)][i];
    ld.set(j, ds[static_cast<size_t>(j)]);
  }
  const std::vector<double> x0 = x;
  long n = 0;
  const double ns = ns_per_call([&] {
    if (++n % 1024 == 0) x = x0;  // stay on the gait
    rk4_lanes(width, m, ld, x.data(), dts.data(), work.data(), terms.data());
  }, budget_s);
  sink = x[7];
  return ns / width;
}

// the batch figures on the instruction set in use, as JSON members
std::string batch_figures(const Model& m, const Scenario& sc, const Snapshot& snap, const std::vector<State>& xs,
                          const std::vector<Discrete>& ds, double budget) {
  std::string out;
  char buf[160];
  for (int w : {1, 2, 4, 8}) {
    std::snprintf(buf, sizeof buf, "    \"rk4_step_ns_w%d\": %.1f,\n", w, lanes_rk4_ns(m, xs, ds, sc.dt, w, budget));
    out += buf;
  }
  for (int w : {1, 2, 4, 8}) {
    std::snprintf(buf, sizeof buf, "    \"batch_walker_step_ns_w%d\": %.1f,\n", w,
                  engine_step_ns(m, sc, snap, Engine::batch, w, budget * 2));
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "    \"batch_walker_step_ns\": %.1f\n", engine_step_ns(m, sc, snap, Engine::batch, 0, budget * 2));
  return out + buf;
}

}  // namespace

int main(int argc, char** argv) {
  const double budget = argc > 1 ? std::atof(argv[1]) : 0.5;
  Scenario sc;
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  // gait states spread over one stride
  Walker w(m, sc.dt);
  w.start_from(snap);
  std::vector<State> xs;
  std::vector<Discrete> ds;
  for (int i = 0; i < 2064; ++i) {
    w.advance();
    if (i % 16 == 0) xs.push_back(w.state()), ds.push_back(w.disc());
  }
  size_t k = 0;
  State dx;
  const double rhs_ns = ns_per_call([&] {
    rhs(m, ds[k], xs[k], dx);
    sink = dx[7];
    k = (k + 1) % xs.size();
  }, budget);
  const double llt_ns = ns_per_call([&] {  // the body alone, densely: P, Q and the LLT solve
    const Mat6 P = mass_matrix(m, xs[k]);
    const Vec6 q = generalized_forces(m, ds[k], xs[k]);
    const Vec6 xdd = P.llt().solve(q);
    sink = xdd[1];
    k = (k + 1) % xs.size();
  }, budget);
  Rk4<State> rk;
  const double rk4_ns = ns_per_call([&] {
    State x = xs[k];
    auto sys = [&](const State& y, State& dy) { rhs(m, ds[k], y, dy); };
    rk.step(sys, x, sc.dt);
    sink = x[7];
    k = (k + 1) % xs.size();
  }, budget);
  // the walker's own step: RK4 plus the events between steps
  Walker v(m, sc.dt);
  v.start_from(snap);
  const double walker_ns = ns_per_call([&] {
    const StepEvents e = v.advance();
    if (e.fell || e.diverged) v.start_from(snap);
  }, budget);
  // a whole run: 20 simulated seconds from the snapshot
  sc.stop.duration = 20.0;
  const auto t0 = Clock::now();
  int runs = 0;
  do {
    const RunResult r = simulate(m, sc, &snap);
    sink = r.distance;
    ++runs;
  } while (std::chrono::duration<double>(Clock::now() - t0).count() < budget * 4);
  const double run_s = std::chrono::duration<double>(Clock::now() - t0).count() / runs;
  const double scalar_engine_ns = engine_step_ns(m, sc, snap, Engine::scalar, 1, budget * 2);
  std::string per_target;
  for (const std::string& t : simd_targets_available()) {
    if (t != simd_targets_available().front() && t != "AVX2") continue;  // the best, and AVX2
    force_simd_target(t);
    per_target += (per_target.empty() ? "" : ",\n") + std::string("  \"") + t + "\": {\n    \"lanes\": " +
                  std::to_string(simd_lanes()) + ",\n" + batch_figures(m, sc, snap, xs, ds, budget) + "  }";
  }
  force_simd_target("");
  std::printf("{\n  \"dt\": %g,\n  \"simd\": \"%s\",\n  \"rhs_ns\": %.1f,\n  \"dense_body_solve_ns\": %.1f,\n"
              "  \"generic_rk4_step_ns\": %.1f,\n  \"walker_step_ns\": %.1f,\n"
              "  \"scalar_engine_walker_step_ns\": %.1f,\n"
              "  \"ms_per_simulated_second\": %.3f,\n%s\n}\n",
              sc.dt, simd_target(), rhs_ns, llt_ns, rk4_ns, walker_ns, scalar_engine_ns, run_s / 20.0 * 1e3,
              per_target.c_str());
  return 0;
}
