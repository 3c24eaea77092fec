// reinit mfpt: mean first-passage time under a random push process (docs/random_pushes.md)
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/api.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "core/engine/drive.h"
#include "core/engine/snapshot.h"
#include "core/model/model.h"
#include "core/physics/lanes.h"
#include "sweep/random/mfpt.h"
#include "sweep/run/batch.h"

namespace reinit::cli {

namespace {

struct MfptArgs {
  std::string config, out, csv, shard, engine = "batch", simd;
  std::vector<std::string> sets;
  int threads = 0;
  bool dry_run = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// the snapshot, then realisations timed on all threads as the run runs them (the batch engine's
// lanes full: 4 batches per thread, when a first small batch says they fit in a few seconds): an
// estimate of the whole run
int dry_run(const MfptConfig& cfg, size_t mine, int threads, RunEngine e) {
  const auto t0 = std::chrono::steady_clock::now();
  const Model m = make_model(cfg.sc.model);
  const Snapshot snap = make_snapshot(m, cfg.sc);
  const double snap_s = seconds_since(t0);
  if (!snap.converged) throw std::runtime_error("no steady gait: the walk to the snapshot did not converge");
  Scenario prepared = cfg.sc;
  prepare_policy(prepared.phi_c_policy, m, snap, prepared.dt);
  double simulated = 0;  // seconds the calibration's realisations walked
  const auto timed = [&](int n, double& wall) {
    std::vector<Scenario> list;
    for (int i = 0; i < n; ++i) list.push_back(realisation_scenario(cfg, i));
    for (Scenario& s : list) s.phi_c_policy = prepared.phi_c_policy;
    const auto t1 = std::chrono::steady_clock::now();
    const std::vector<RunResult> runs = run_scenarios(m, list, &snap, threads, e);
    wall = seconds_since(t1);
    simulated = 0;
    for (const RunResult& r : runs) simulated += r.t_end;
    return n;
  };
  double wall = 0;
  int n = timed(std::min(cfg.realisations, 2 * threads), wall);
  const int full = std::min(cfg.realisations, 4 * threads * (e.engine == Engine::batch ? std::max(1, simd_lanes()) : 1));
  if (full > n && wall / n * full / 4 < 3.0) n = timed(full, wall);  // the lanes several times faster than alone
  const double rate = static_cast<double>(n) / wall;
  const double est = snap_s + static_cast<double>(mine) / rate;
  // the bound: every realisation walking its longest (max_steps steps of the steady gait, or
  // stop.duration), at the calibration's wall time per simulated second
  const double longest = std::min(cfg.sc.stop.duration, (cfg.sc.push_process.max_steps + 1) * snap.period / 2);
  const double bound = snap_s + static_cast<double>(mine) * longest * (simulated > 0 ? wall / simulated : 0.0);
  std::printf("realisations: %d (this shard: %zu), up to %d steps each, seed %d\n", cfg.realisations, mine,
              cfg.sc.push_process.max_steps, cfg.seed);
  std::printf("calibration: %d realisations in %.2f s on %d thread(s) (%.1f per s), snapshot %.2f s\n", n, wall, threads,
              rate, snap_s);
  std::printf("estimated wall time: %s (%.3g s); at most %s (%.3g s: every realisation walking %.3g s)\n",
              fmt_duration(est).c_str(), est, fmt_duration(bound).c_str(), bound, longest);
  const double to_max = (cfg.sc.push_process.max_steps + 1) * snap.period / 2;  // max_steps steps of the steady gait
  if (cfg.sc.stop.duration < to_max)
    std::printf("warning: stop.duration %s s ends a walking run before max_steps %d (about %s s of steady walking): the "
                "MFPT is then restricted to the steps observed; give stop.duration %s s or more\n",
                format_number(cfg.sc.stop.duration).c_str(), cfg.sc.push_process.max_steps, format_number(std::ceil(to_max)).c_str(),
                format_number(std::ceil(to_max)).c_str());
  return 0;
}

void print_summary(const Json& doc, const std::string& out) {
  const Json& ms = doc["mfpt_steps"];
  if (ms.contains("short_follow_up"))
    std::fprintf(stderr, "reinit: warning: %s; give a longer stop.duration to follow runs to max_steps\n",
                 ms["short_follow_up"].get<std::string>().c_str());
  std::fprintf(stderr, "reinit: %zu realisations (%zu resumed) in %.1f s with %d thread(s): MFPT %.3g steps [%.3g, %.3g]%s; %s\n",
               doc["realisations_done"].get<size_t>(), doc["run"]["cells_resumed"].get<size_t>(),
               doc["run"]["wall_time_s"].get<double>(), doc["run"]["threads"].get<int>(), ms["estimate"].get<double>(),
               ms["ci95"][0].get<double>(), ms["ci95"][1].get<double>(),
               ms["restricted"].get<bool>() ? " (restricted mean: some runs censored)" : "", out.c_str());
}

int run(const MfptArgs& a) {
  const MfptConfig cfg = mfpt_from_json(read_config(a.config, a.sets));
  const bool sharded = !a.shard.empty();
  const Shard shard = sharded ? parse_shard(a.shard) : Shard{};
  const int threads = thread_count(a.threads);
  size_t mine = 0;
  for (int i = 0; i < cfg.realisations; ++i) mine += shard.owns(static_cast<size_t>(i)) ? 1 : 0;
  const Engine engine = engine_from_options(a.engine, a.simd);
  if (a.dry_run) return dry_run(cfg, mine, threads, RunEngine{engine, 0});
  if (a.out.empty()) throw ConfigError("--output", "a report path is required (or use --dry-run)");
  check_file_output(a.out, "--output");
  check_distinct(scenario_inputs(a.config, cfg.sc),
                 {{"--output", a.out}, {"--output (its journal)", a.out + ".journal"}, {"--csv", a.csv}});
  check_writable(a.out, "--output");
  check_writable(a.csv, "--csv");
  const StopSignals signals;
  SweepOptions opt;
  opt.journal_path = a.out + ".journal";
  opt.shard = shard;
  opt.sharded = sharded;
  opt.threads = threads;
  opt.stop = signals.flag();
  opt.engine = engine;
  Progress bar("realisations", "mfpt");
  opt.progress = [&bar](size_t d, size_t t) { bar(d, t); };
  const Documented r = mfpt_document(cfg, a.config, opt);
  if (r.interrupted) return stopped_exit("mfpt", opt.journal_path, "finished realisations");
  write_finished(r.doc, a.out, a.csv, a.csv.empty() ? "" : mfpt_csv(r.doc), opt.journal_path);
  print_summary(r.doc, a.out);
  return 0;
}

}  // namespace

Subcommand add_mfpt(CLI::App& app) {
  auto a = std::make_shared<MfptArgs>();
  auto* sub = app.add_subcommand("mfpt", "Mean first-passage time (steps and seconds to a fall) under a random push process");
  sub->add_option("config", a->config, "scenario JSON with a push_process, \"realisations\": R and \"seed\": S (docs/random_pushes.md)")
      ->required();
  sub->add_option("-o,--output", a->out, "report path (JSON); its journal is OUTPUT.journal");
  sub->add_option("--csv", a->csv, "also write one CSV row per realisation here");
  sub->add_option("--shard", a->shard, "run only shard I of N (realisations with index % N == I), e.g. 0/4, or auto (auto/N) from "
                  "the array engine (docs/cluster.md); join with reinit merge");
  sub->add_option("-j,--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)");
  sub->add_flag("--dry-run", a->dry_run, "print the realisations and an estimated wall time from a few timed runs, write nothing");
  add_engine_options(sub, a->engine, a->simd);
  add_set_option(sub, a->sets);
  return {sub, [a] { return run(*a); }};
}

}  // namespace reinit::cli
