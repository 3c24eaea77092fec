// reinit optimize: search a phi_c schedule that carries the gait through a series of pushes
// (optimizer/optimize.h, docs/optimizer.md). Ctrl-C (SIGINT) or SIGTERM (scancel, Slurm
// preemption) ends the search with the best so far and still writes the output (exit 130); a
// second signal kills the process.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <omp.h>

#include "cli/api.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "optimizer/optimize.h"
#include "optimizer/policy_tune.h"
#include "sweep/run/estimate.h"

namespace reinit::cli {

namespace {

struct OptimizeArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out = "-";
  std::string scenario;  // --scenario: the found schedule as a runnable scenario
  std::string engine = "batch", simd;
  bool quiet = false, dry_run = false;
  int threads = 0;
};

// the one-line result on stderr
void print_summary(const OptimizeConfig& c, const Json& j) {
  const bool recovered = j["recovered"].get<bool>(), survives = j["survives"].get<bool>();
  std::fprintf(stderr, "reinit: best schedule [");
  const Json& s = j["schedule"];
  for (size_t i = 0; i < s.size(); ++i) std::fprintf(stderr, "%s%.4f", i ? ", " : "", s[i].get<double>());
  std::fprintf(stderr, "] rad: %s (objective %s); re-simulated: %s; %.0f s run: %s\n",
               recovered ? "survives and recovers" : survives ? "survives, not recovered" : "falls",
               j["objective"].dump().c_str(), j["verified"]["outcome"].get<std::string>().c_str(), c.verify.duration,
               j["long_run"]["outcome"].get<std::string>().c_str());
  if (j.contains("constant_scan"))
    std::fprintf(stderr, "reinit: constant phi_c surviving ranges: %s\n",
                 j["constant_scan"]["surviving_ranges"].dump().c_str());
}

// runs besides the search, in units of one evaluation: the baseline, the verification, the
// long run, the pushes-stop re-runs and the constant scan (its grid and edge bisections)
double extra_evaluations(const OptimizeConfig& c) {
  double n = 2 + c.verify.duration / c.scenario.stop.duration;
  if (c.verify.pushes_stop) n += 2.0 * static_cast<double>(c.scenario.pushes.size() - 1) * c.verify.duration / c.scenario.stop.duration;
  if (c.optimize.mode == OptMode::constant) {
    const double range = c.optimize.upper - c.optimize.lower;
    const double bisect = std::ceil(std::log2(std::max(2.0, range / (c.optimize.scan_points - 1) / c.optimize.scan_tolerance)));
    n += c.optimize.scan_points + 2 * bisect;  // one range's two edges
  }
  return n;
}

// --dry-run: what the search would run, and its wall time bounded by one timed evaluation
// that walks the whole stop.duration (the scenario without its pushes, no horizon, no early
// stop: an evaluation that falls or stops early costs less), under a 1 s cap
int dry_run(const OptimizeConfig& c) {
  const opt::SearchSettings& s = c.optimize.search;
  const int threads = omp_get_max_threads();
  const size_t budget = evaluation_budget(c);
  std::printf("search: %s, %d start(s), %s stage %s (%d evaluations) then local %s (%d): at most %zu evaluations\n",
              c.optimize.mode == OptMode::constant ? "one constant phi_c" : "one phi_c per BSP", s.starts,
              "global", s.algorithm.empty() ? "none" : s.algorithm.c_str(), s.maxeval,
              s.local_algorithm.empty() ? "none" : s.local_algorithm.c_str(), s.local_maxeval, budget);
  const auto t0 = std::chrono::steady_clock::now();
  const WalkerObjective obj(c);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Model m = make_model(obj.scenario().model);
  Scenario sc = obj.scenario();
  sc.pushes.clear();
  sc.stop.horizon = -1;
  sc.stop.stop_on_recovery = false;
  const RunCost e = timed_run(m, sc, obj.snapshot(), 1.0);
  std::printf("calibration: one evaluation at most %.1f ms%s (a walk of stop.duration %g s); snapshot and reference run %.2f s\n",
              e.wall_s * 1e3, e.capped ? " (extrapolated from a run cut at the wall-time cap)" : "",
              c.scenario.stop.duration, setup);
  if (s.maxtime > 0) std::printf("the search stops after maxtime = %g s\n", s.maxtime);
  const double parallel = std::max(1, std::min(threads, s.starts));
  double search = e.wall_s * static_cast<double>(budget) / parallel;
  if (s.maxtime > 0) search = std::min(search, s.maxtime);
  const double est = 2 * setup + search + e.wall_s * extra_evaluations(c);
  std::printf("estimated wall time with %d thread(s): at most %s\n", threads, fmt_duration(est).c_str());
  return 0;
}

// a search's exit once its best so far is written: 1 when the objective threw, 130 when stopped
int search_exit(const std::string& error, bool interrupted) {
  if (!error.empty()) {
    std::fprintf(stderr, "reinit: failed: the objective threw: %s (best so far written)\n", error.c_str());
    return 1;
  }
  if (interrupted) {
    std::fprintf(stderr, "reinit: interrupted: best so far written\n");
    return 130;
  }
  return 0;
}

// before a search: the outputs are not the inputs, and can be written
void check_outputs(const OptimizeArgs& a, const Scenario& sc) {
  check_distinct(scenario_inputs(a.config, sc), {{"--output", a.out}, {"--scenario", a.scenario}});
  check_writable(a.out, "--output");
  check_writable(a.scenario, "--scenario");
}

// run(stop flag, progress) under the stop signals (SIGINT, SIGTERM) and a progress bar of
// evaluations (none with --quiet)
template <class Run> auto with_progress(const OptimizeArgs& a, const Run& run) {
  const StopSignals signals;
  Progress bar("evaluations", "optimize");
  EvaluationProgress show;
  if (!a.quiet) show = [&bar](size_t d, size_t t) { bar(d, t); };
  auto o = run(signals.flag(), show);
  bar.end();
  return o;
}

// a policy tuning's --dry-run: its budget, bounded by one timed evaluation (the starting policy)
int tune_dry_run(const PolicyTuneConfig& c, int threads) {
  const size_t budget = tune_evaluation_budget(c);
  std::string names;
  for (const TuneParameter& p : c.params) names += (names.empty() ? "" : ", ") + p.name;
  std::printf("search: %zu policy parameter(s) (%s) for %s over %d realisations (seed %d): at most %zu evaluations\n",
              c.params.size(), names.c_str(), c.objective == TuneObjective::mfpt ? "mfpt" : "survival",
              c.mfpt.realisations, c.mfpt.seed, budget);
  const auto t0 = std::chrono::steady_clock::now();
  const PolicyObjective obj(c);
  const auto t1 = std::chrono::steady_clock::now();
  obj.evaluate(obj.start(), threads);
  const double setup = std::chrono::duration<double>(t1 - t0).count();
  const double one = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("calibration: one evaluation (the starting policy's realisations) %.2f s on %d thread(s); snapshot %.2f s\n",
              one, threads, setup);
  std::printf("estimated wall time: at most %s\n", fmt_duration(setup + one * static_cast<double>(budget + 2)).c_str());
  return 0;
}

void print_tune_summary(const Json& j, int realisations) {
  const Json &b = j["baseline"], &t = j["tuned"];
  std::fprintf(stderr, "reinit: tuned policy: MFPT %.4g steps [%.4g, %.4g], %d of %d walking (start: %.4g steps, %d walking); "
               "paired: tuned longer in %d, start longer in %d\n",
               t["mfpt_steps"]["estimate"].get<double>(), t["mfpt_steps"]["ci95"][0].get<double>(),
               t["mfpt_steps"]["ci95"][1].get<double>(), t["walking"].get<int>(), realisations,
               b["mfpt_steps"]["estimate"].get<double>(), b["walking"].get<int>(), j["paired"]["tuned_longer"].get<int>(),
               j["paired"]["baseline_longer"].get<int>());
}

// the search of a schedule or of a policy's parameters, with its outputs
int search_command(const OptimizeArgs& a, const Json& doc, int threads, RunEngine engine,
                   const std::function<void(const Json&)>& summary) {
  Optimized o = with_progress(a, [&](const std::atomic<bool>* stop, const EvaluationProgress& show) {
    return optimize_document(doc, a.config, threads, engine, stop, !a.quiet, show);
  });
  if (!a.scenario.empty()) write_output(a.scenario, o.found.dump(2) + "\n");
  write_output(a.out, o.doc.dump(2) + "\n");
  if (!a.quiet) summary(o.doc);
  return search_exit(o.error, o.interrupted);
}

int optimize_command(const OptimizeArgs& a) {
  const Json doc = read_config(a.config, a.sets);
  const Engine engine = engine_from_options(a.engine, a.simd);
  if (is_policy_tune(doc)) {
    PolicyTuneConfig c = policy_tune_from_json(doc);
    c.engine = engine;
    const int threads = thread_count(a.threads);
    if (a.dry_run) return tune_dry_run(c, threads);
    check_outputs(a, c.mfpt.sc);
    return search_command(a, doc, threads, RunEngine{engine, 0},
                          [&c](const Json& j) { print_tune_summary(j, c.mfpt.realisations); });
  }
  if (a.threads > 0) omp_set_num_threads(a.threads);
  const OptimizeConfig c = optimize_config_from_json(doc);
  if (a.dry_run) return dry_run(c);
  check_outputs(a, c.scenario);
  return search_command(a, doc, a.threads, RunEngine{engine, 0}, [&c](const Json& j) { print_summary(c, j); });
}

}  // namespace

Subcommand add_optimize(CLI::App& app) {
  auto a = std::make_shared<OptimizeArgs>();
  auto* sub = app.add_subcommand(
      "optimize", "Search a phi_c schedule (one knee target per BSP) that survives a series of pushes, or tune a phi_c policy");
  sub->add_option("config", a->config, "optimize JSON: scenario, optimize, objective, verify; or with \"tune\": a "
                                       "phi_c policy tuned over seeded realisations (configs/optimize_*.json, "
                                       "docs/optimizer.md)")
      ->required();
  sub->add_option("-o,--output", a->out, "result JSON path ('-' = stdout)");
  sub->add_option("--scenario", a->scenario, "also write the found schedule as a scenario here "
                                             "('reinit simulate' of it gives the result's \"verified\" run)");
  sub->add_flag("--dry-run", a->dry_run, "print what the search would run and an estimated wall time, run nothing");
  sub->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  add_engine_options(sub, a->engine, a->simd);
  sub->add_option("-j,--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)");
  add_set_option(sub, a->sets);
  return {sub, [a] { return optimize_command(*a); }};
}

}  // namespace reinit::cli
