// Cost of the hot path: one right-hand side, one RK4 step, one walker step with events, and
// one simulated second, for the default model on its steady gait at dt = 5e-4. Beside it the
// baseline: the same right-hand side with a dense Eigen LLT solve of P(x) xdd = Q.
//
//   build/release/bench_rhs [seconds_per_measurement]
//
// Prints one JSON object (docs/performance.md quotes it).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Dense>

#include "core/dynamics.h"
#include "core/rk4.h"
#include "core/simulate.h"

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
  const double llt_ns = ns_per_call([&] {
    const Mat6 P = mass_matrix(m, xs[k]);
    const Vec6 q = generalized_forces(m, ds[k], xs[k]);
    State d2;
    rhs(m, ds[k], xs[k], d2);  // neurons and the rest of the derivative
    d2.segment<6>(6) = P.llt().solve(q);
    sink = d2[7];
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
  std::printf("{\n  \"dt\": %g,\n  \"rhs_ns\": %.1f,\n  \"rhs_dense_llt_ns\": %.1f,\n"
              "  \"rk4_step_ns\": %.1f,\n  \"walker_step_ns\": %.1f,\n"
              "  \"ms_per_simulated_second\": %.3f\n}\n",
              sc.dt, rhs_ns, llt_ns, rk4_ns, walker_ns, run_s / 20.0 * 1e3);
  return 0;
}
