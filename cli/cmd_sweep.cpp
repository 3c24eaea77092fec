// reinit sweep / merge
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <omp.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/progress.h"
#include "sweep/critical_curve.h"
#include "sweep/estimate.h"
#include "sweep/runner.h"

namespace reinit::cli {

void add_sweep(CLI::App& app) {
  auto* sub = app.add_subcommand("sweep", "Run a sweep config and write a survival map (JSON)");
  static std::string config, out, csv, shard_s, cell_s;
  static int threads = 0;
  static bool dry_run = false, no_prefix = false;
  sub->add_option("config", config, "sweep JSON: {base, axes, horizon, early_exit} (docs/sweep.md)")->required();
  sub->add_option("-o,--output", out, "survival map path; its journal is OUTPUT.journal");
  sub->add_option("--csv", csv, "also write one CSV row per cell here");
  sub->add_option("--shard", shard_s, "run only shard I of N (cells with index % N == I), e.g. 0/4");
  sub->add_option("-j,--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)");
  sub->add_flag("--dry-run", dry_run, "print the cell count and an estimated wall time, run nothing");
  sub->add_flag("--no-prefix", no_prefix, "walk every cell from its start instead of resuming the run "
                                         "prefix cells share up to the first push (same results; for benchmarks)");
  sub->add_option("--cell", cell_s, "print the scenario JSON of cell K (replay it with 'reinit simulate')");
  register_command(sub, [] {
    const SweepConfig cfg = sweep_from_json(read_json_file(config));
    Shard shard;
    const bool sharded = !shard_s.empty();
    if (sharded) shard = parse_shard(shard_s);
    if (threads < 0 || threads > 1024)
      throw ConfigError("--threads", "expected 0 (all cores) to 1024, got " + std::to_string(threads));
    const int nthreads = threads > 0 ? threads : omp_get_max_threads();
    if (!cell_s.empty()) {
      size_t k = 0;
      const bool digits = !cell_s.empty() && cell_s.size() <= 18 &&
                          cell_s.find_first_not_of("0123456789") == std::string::npos;
      if (!digits) throw ConfigError("--cell", "expected a cell index (0, 1, ...), got '" + cell_s + "'");
      k = std::stoul(cell_s);
      if (k >= cfg.cells())
        throw ConfigError("--cell", "cell " + cell_s + " out of range (sweep has " + std::to_string(cfg.cells()) + " cells)");
      write_output("-", cfg.cell_json(k).dump(2) + "\n");
      return 0;
    }
    size_t mine = 0;
    for (size_t i = 0; i < cfg.cells(); ++i) mine += shard.owns(i) ? 1 : 0;
    if (dry_run) {
      const CostEstimate e = estimate_cost(cfg, nthreads);  // a few cells spread over the grid
      const double est = e.snapshot_s + e.per_cell_s * static_cast<double>(mine) / nthreads;
      std::printf("cells: %zu (this shard: %zu), axes: %zu, snapshots: %zu\n", cfg.cells(), mine,
                  cfg.axes.size(), e.snapshots);
      std::printf("calibration: %.1f ms per cell over %zu cells, snapshots %.2f s\n", e.per_cell_s * 1e3,
                  e.calibration_cells, e.snapshot_s);
      std::printf("estimated wall time with %d thread(s): %s\n", nthreads, fmt_duration(est).c_str());
      return 0;
    }
    if (out.empty()) throw ConfigError("--output", "a map path is required (or use --dry-run / --cell)");
    check_writable(out, "--output");
    check_writable(csv, "--csv");
    const StopSignals signals;
    SweepOptions opt;
    opt.journal_path = out + ".journal";
    opt.shard = shard;
    opt.sharded = sharded;
    opt.threads = nthreads;
    opt.share_prefixes = !no_prefix;
    opt.stop = signals.flag();
    Progress bar;
    opt.progress = [&bar](size_t d, size_t t) { bar(d, t); };
    const SweepOutcome r = run_sweep(cfg, opt);
    if (r.interrupted) {
      std::fprintf(stderr, "reinit: sweep stopped; %s keeps the finished cells: rerun the same command to resume\n",
                   opt.journal_path.c_str());
      return 130;
    }
    Json map = map_to_json(cfg, r.map);
    map["run"]["config_file"] = config;
    write_file_atomic(out, map.dump() + "\n");
    if (!csv.empty()) write_file_atomic(csv, map_json_to_csv(map));
    ::unlink(opt.journal_path.c_str());  // the map now holds every cell
    size_t walking = 0, total = 0;
    for (size_t i = 0; i < r.map.cells.size(); ++i)
      if (r.map.cells[i].done) ++total, walking += r.map.cells[i].outcome == CellOutcome::walking;
    std::fprintf(stderr, "reinit: %zu cells (%zu resumed) in %.1f s with %d thread(s): %zu walking, %zu not; map %s\n",
                 total, r.map.run.cells_resumed, r.map.run.wall_time_s, r.map.run.threads, walking,
                 total - walking, out.c_str());
    return 0;
  });
}

void add_merge(CLI::App& app) {
  auto* sub = app.add_subcommand("merge", "Merge the shard maps of one sweep (or the shard curves of one critical search) into the whole");
  static std::vector<std::string> inputs;
  static std::string out, csv;
  static bool mixed = false;
  sub->add_option("shards", inputs, "shard maps written by 'reinit sweep --shard I/N'")->required();
  sub->add_option("-o,--output", out, "merged map path")->required();
  sub->add_option("--csv", csv, "also write one CSV row per cell here");
  sub->add_flag("--allow-mixed-builds", mixed, "merge shards made by different reinit builds (git commits)");
  register_command(sub, [] {
    check_writable(out, "--output");
    check_writable(csv, "--csv");
    std::vector<Json> docs;
    for (const std::string& p : inputs) docs.push_back(read_json_file(p));
    const bool curves = !docs.empty() && is_curve(docs[0]);  // shards of `reinit critical`
    const Json map = curves ? merge_curves(docs, inputs, mixed) : merge_shards(docs, inputs, mixed);
    write_file_atomic(out, map.dump() + "\n");
    if (!csv.empty()) write_file_atomic(csv, curves ? curve_json_to_csv(map) : map_json_to_csv(map));
    std::fprintf(stderr, "reinit: merged %zu shards into %s\n", inputs.size(), out.c_str());
    return 0;
  });
}

}  // namespace reinit::cli
