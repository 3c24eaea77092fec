// reinit sweep / merge
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <omp.h>
#include <unistd.h>

#include "cli/commands.h"
#include "sweep/runner.h"

namespace reinit::cli {

namespace {

Shard parse_shard(const std::string& s) {
  const size_t slash = s.find('/');
  int i = -1, n = -1;
  try {
    if (slash != std::string::npos) {
      size_t p1 = 0, p2 = 0;
      i = std::stoi(s.substr(0, slash), &p1);
      n = std::stoi(s.substr(slash + 1), &p2);
      if (p1 != slash || p2 != s.size() - slash - 1) i = -1;
    }
  } catch (const std::exception&) {
    i = -1;
  }
  if (i < 0 || n < 1 || i >= n)
    throw ConfigError("--shard", "expected I/N with 0 <= I < N, got '" + s + "'");
  return Shard{i, n};
}

std::string fmt_duration(double s) {
  char b[32];
  if (!(s >= 0) || s > 1e7) return "?";
  if (s < 90) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 5400) std::snprintf(b, sizeof b, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(b, sizeof b, "%.0fh%02.0fm", std::floor(s / 3600), std::floor(std::fmod(s, 3600) / 60));
  return b;
}

// a bar on a terminal, a plain line every 10 s otherwise
class Progress {
 public:
  Progress() : tty_(::isatty(2) != 0), t0_(now()) {}
  void operator()(size_t done, size_t total) {
    const double t = now() - t0_;
    if (first_) {
      first_ = false;
      start_done_ = done;
    }
    const bool end = done == total;
    if (!end && t - last_ < (tty_ ? 0.2 : 10.0)) return;
    last_ = t;
    const double rate = t > 0 ? static_cast<double>(done - start_done_) / t : 0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : -1;
    if (tty_) {
      const int width = 30;
      const int fill = total ? static_cast<int>(width * done / total) : width;
      std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu cells  %.1f cells/s  ETA %s   ", fill,
                   "##############################", width - fill, "", done, total, rate,
                   fmt_duration(eta).c_str());
      if (end) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "sweep: %zu/%zu cells, %.1f cells/s, ETA %s\n", done, total, rate,
                   fmt_duration(eta).c_str());
    }
  }

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  bool tty_, first_ = true;
  double t0_, last_ = -1e9;
  size_t start_done_ = 0;
};

}  // namespace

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
      // calibrate on a few cells spread over the grid, one thread
      const auto t0 = std::chrono::steady_clock::now();
      const SnapshotSet snaps = make_snapshots(cfg, nthreads);
      const double t_snap = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const size_t probes = std::min<size_t>(8, cfg.cells());
      const auto t1 = std::chrono::steady_clock::now();
      for (size_t p = 0; p < probes; ++p) run_cell(cfg, snaps, (p * cfg.cells()) / probes);
      const double per = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / static_cast<double>(probes);
      const double est = t_snap + per * static_cast<double>(mine) / nthreads;
      std::printf("cells: %zu (this shard: %zu), axes: %zu, snapshots: %zu\n", cfg.cells(), mine,
                  cfg.axes.size(), snaps.snaps.size());
      std::printf("calibration: %.1f ms per cell over %zu cells, snapshots %.2f s\n", per * 1e3, probes, t_snap);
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
  auto* sub = app.add_subcommand("merge", "Merge the shard maps of one sweep into its full map");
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
    const Json map = merge_shards(docs, inputs, mixed);
    write_file_atomic(out, map.dump() + "\n");
    if (!csv.empty()) write_file_atomic(csv, map_json_to_csv(map));
    std::fprintf(stderr, "reinit: merged %zu shards into %s\n", inputs.size(), out.c_str());
    return 0;
  });
}

}  // namespace reinit::cli
