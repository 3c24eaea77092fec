// reinit sweep / merge
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <omp.h>
#include <unistd.h>

#include "cli/adaptive_cli.h"
#include "cli/commands.h"
#include "core/lanes.h"
#include "cli/progress.h"
#include "sweep/critical_curve.h"
#include "sweep/estimate.h"
#include "sweep/runner.h"

namespace reinit::cli {

namespace {

struct SweepArgs {
  std::string config, out, csv, shard, cell, engine = "batch", simd;
  int threads = 0;
  bool dry_run = false, no_prefix = false, no_adaptive = false;
};

// --cell K: the cell's scenario JSON on stdout
int print_cell(const SweepConfig& cfg, const std::string& cell) {
  const bool digits = !cell.empty() && cell.size() <= 18 && cell.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) throw ConfigError("--cell", "expected a cell index (0, 1, ...), got '" + cell + "'");
  const size_t k = std::stoul(cell);
  if (k >= cfg.cells())
    throw ConfigError("--cell", "cell " + cell + " out of range (sweep has " + std::to_string(cfg.cells()) + " cells)");
  write_output("-", cfg.cell_json(k).dump(2) + "\n");
  return 0;
}

// --dry-run: counts and an estimated wall time, calibrated on a few cells spread over the
// grid, one thread
int dry_run(const SweepConfig& cfg, const Shard& shard, int nthreads) {
  size_t mine = 0;
  for (size_t i = 0; i < cfg.cells(); ++i) mine += shard.owns(i) ? 1 : 0;
  const CostEstimate e = estimate_cost(cfg, nthreads);
  const double est = e.snapshot_s + e.per_cell_s * static_cast<double>(mine) / nthreads;
  std::printf("cells: %zu (this shard: %zu), axes: %zu, snapshots: %zu\n", cfg.cells(), mine, cfg.axes.size(),
              e.snapshots);
  std::printf("calibration: %.1f ms per cell over %zu cells, snapshots %.2f s\n", e.per_cell_s * 1e3,
              e.calibration_cells, e.snapshot_s);
  std::printf("estimated wall time with %d thread(s): %s\n", nthreads, fmt_duration(est).c_str());
  return 0;
}

// the map (and CSV) of a finished sweep; the journal is removed once the map holds every cell
void write_map(const SweepConfig& cfg, const SweepArgs& a, const SweepOutcome& r, const std::string& journal) {
  Json map = map_to_json(cfg, r.map);
  map["run"]["config_file"] = a.config;
  write_finished(map, a.out, a.csv, a.csv.empty() ? "" : map_json_to_csv(map), journal);
  size_t walking = 0, total = 0;
  for (const CellResult& c : r.map.cells)
    if (c.done) ++total, walking += c.outcome == CellOutcome::walking;
  std::fprintf(stderr, "reinit: %zu cells (%zu resumed) in %.1f s with %d thread(s): %zu walking, %zu not; map %s\n",
               total, r.map.run.cells_resumed, r.map.run.wall_time_s, r.map.run.threads, walking, total - walking,
               a.out.c_str());
}

// the sweep itself, resumable from OUTPUT.journal; exit 130 when stopped by a signal
int run_map(const AdaptiveSweep& s, const SweepArgs& a, const Shard& shard, int nthreads) {
  const SweepConfig& cfg = s.cfg;
  if (a.out.empty()) throw ConfigError("--output", "a map path is required (or use --dry-run / --cell)");
  check_writable(a.out, "--output");
  check_writable(a.csv, "--csv");
  const StopSignals signals;
  SweepOptions opt;
  opt.journal_path = a.out + ".journal";
  opt.shard = shard;
  opt.sharded = !a.shard.empty();
  opt.threads = nthreads;
  opt.share_prefixes = !a.no_prefix;
  opt.engine = a.engine == "scalar" ? Engine::scalar : Engine::batch;
  opt.stop = signals.flag();
  Progress bar;
  opt.progress = [&bar](size_t d, size_t t) { bar(d, t); };
  if (s.adaptive) return run_adaptive_map(s, MapPaths{a.config, a.out, a.csv}, opt, bar);
  const SweepOutcome r = run_sweep(cfg, opt);
  if (r.interrupted) {
    std::fprintf(stderr, "reinit: sweep stopped; %s keeps the finished cells: rerun the same command to resume\n",
                 opt.journal_path.c_str());
    return 130;
  }
  write_map(cfg, a, r, opt.journal_path);
  return 0;
}

int sweep_command(const SweepArgs& a) {
  const AdaptiveSweep s = adaptive_sweep_from_json(read_json_file(a.config), a.no_adaptive);
  const SweepConfig& cfg = s.cfg;
  const Shard shard = a.shard.empty() ? Shard{} : parse_shard(a.shard);
  if (a.threads < 0 || a.threads > 1024)
    throw ConfigError("--threads", "expected 0 (all cores) to 1024, got " + std::to_string(a.threads));
  const int nthreads = a.threads > 0 ? a.threads : omp_get_max_threads();
  if (a.engine != "batch" && a.engine != "scalar")
    throw ConfigError("--engine", "expected batch or scalar, got '" + a.engine + "'");
  if (!force_simd_target(a.simd)) throw ConfigError("--simd", "not an instruction set of this machine: '" + a.simd + "'");
  if (!a.cell.empty()) return print_cell(cfg, a.cell);
  if (a.dry_run) return s.adaptive ? adaptive_dry_run(s, shard, !a.shard.empty(), nthreads) : dry_run(cfg, shard, nthreads);
  return run_map(s, a, shard, nthreads);
}

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out, csv;
  bool mixed = false;
};

int merge_command(const MergeArgs& a) {
  check_writable(a.out, "--output");
  check_writable(a.csv, "--csv");
  std::vector<Json> docs;
  for (const std::string& p : a.inputs) docs.push_back(read_json_file(p));
  const bool curves = !docs.empty() && is_curve(docs[0]);  // shards of `reinit critical`
  const Json map = curves ? merge_curves(docs, a.inputs, a.mixed) : merge_shards(docs, a.inputs, a.mixed);
  write_file_atomic(a.out, map.dump() + "\n");
  if (!a.csv.empty()) write_file_atomic(a.csv, curves ? curve_json_to_csv(map) : map_json_to_csv(map));
  std::fprintf(stderr, "reinit: merged %zu shards into %s\n", a.inputs.size(), a.out.c_str());
  return 0;
}

}  // namespace

Subcommand add_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* sub = app.add_subcommand("sweep", "Run a sweep config and write a survival map (JSON)");
  sub->add_option("config", a->config, "sweep JSON: {base, axes, horizon, early_exit} (docs/sweep.md)")->required();
  sub->add_option("-o,--output", a->out, "survival map path; its journal is OUTPUT.journal");
  sub->add_option("--csv", a->csv, "also write one CSV row per cell here");
  sub->add_option("--shard", a->shard, "run only shard I of N (cells with index % N == I), e.g. 0/4");
  sub->add_option("-j,--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)");
  sub->add_flag("--dry-run", a->dry_run, "print the cell count and an estimated wall time, run nothing");
  sub->add_flag("--no-prefix", a->no_prefix, "walk every cell from its start instead of resuming the run "
                                             "prefix cells share up to the first push (same results; for benchmarks)");
  sub->add_flag("--no-adaptive", a->no_adaptive, "run every cell of a config with \"adaptive\" (the full grid, as a plain sweep)");
  sub->add_option("--engine", a->engine, "batch (default: walkers in SIMD lanes) or scalar (one walker at a "
                                         "time); the same results bit for bit");
  sub->add_option("--simd", a->simd, "instruction set for the lanes (AVX3, AVX2, SSE4, SCALAR; default the best "
                                     "this machine has), for comparisons");
  sub->add_option("--cell", a->cell, "print the scenario JSON of cell K (replay it with 'reinit simulate')");
  return {sub, [a] { return sweep_command(*a); }};
}

Subcommand add_merge(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  auto* sub = app.add_subcommand("merge", "Merge the shard maps of one sweep (or the shard curves of one critical search) into the whole");
  sub->add_option("shards", a->inputs, "shard maps written by 'reinit sweep --shard I/N' (or curves by 'reinit critical --shard I/N')")->required();
  sub->add_option("-o,--output", a->out, "merged map path")->required();
  sub->add_option("--csv", a->csv, "also write one CSV row per cell here");
  sub->add_flag("--allow-mixed-builds", a->mixed, "merge shards made by different reinit builds (git commits)");
  return {sub, [a] { return merge_command(*a); }};
}

}  // namespace reinit::cli
