#include "cli/commands.h"

#include <cerrno>
#include <cstdlib>
#include <csignal>
#include <cstring>
#include <limits>
#include <cstdio>

#include <fcntl.h>
#include <omp.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/api.h"
#include "core/physics/lanes.h"
#include "cli/progress.h"
#include "sweep/run/prefix_cache.h"

namespace reinit::cli {

namespace {
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal flag must be lock-free");

extern "C" void on_stop_signal(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second signal ends the process
  std::signal(SIGTERM, SIG_DFL);
}
}  // namespace

StopSignals::StopSignals() {
  g_stop = false;
  previous_int_ = std::signal(SIGINT, on_stop_signal);
  previous_term_ = std::signal(SIGTERM, on_stop_signal);
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

const std::atomic<bool>* StopSignals::flag() const { return &g_stop; }

void StopSignals::request_stop() { g_stop.store(true); }

int run_selected(const std::vector<Subcommand>& subs) {
  for (const Subcommand& s : subs)
    if (s.app->parsed()) return s.run();
  return 2;
}

namespace {

// true when s is exactly "I/N" (i and n set); false for anything else
bool index_over_count(const std::string& s, int& i, int& n) {
  const size_t slash = s.find('/');
  i = n = -1;
  try {
    if (slash == std::string::npos) return false;
    size_t p1 = 0, p2 = 0;
    i = std::stoi(s.substr(0, slash), &p1);
    n = std::stoi(s.substr(slash + 1), &p2);
    return p1 == slash && p2 == s.size() - slash - 1;
  } catch (const std::exception&) {
    return false;
  }
}

// a whole non-negative number from the environment variable `name`; false when it is unset
bool env_count(const char* name, long& v) {
  const char* e = std::getenv(name);
  if (!e) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtol(e, &end, 10);
  if (*e == '\0' || *end != '\0' || errno != 0 || v < 0 || v > 1000000000)
    throw ConfigError("--shard", std::string("auto: ") + name + " is '" + e + "', not a whole number >= 0");
  return true;
}

// --shard auto[/N]: the index (and, without /N, the count) from the array engine's variables
Shard shard_from_environment(long given_count) {
  long index = 0, count = given_count;
  const char* from = nullptr;
  if (env_count("SLURM_ARRAY_TASK_ID", index)) {
    from = "SLURM_ARRAY_TASK_ID";
    long first = 0, step = 1, n = 0;
    if (given_count < 0) {
      // the whole array 0..N-1: the index is the task id, the count the array's
      if (!env_count("SLURM_ARRAY_TASK_COUNT", n))
        throw ConfigError("--shard", "auto: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; give the count: --shard auto/N");
      if ((env_count("SLURM_ARRAY_TASK_MIN", first) && first != 0) || (env_count("SLURM_ARRAY_TASK_STEP", step) && step != 1))
        throw ConfigError("--shard", "auto: the Slurm array is not 0-" + std::to_string(n - 1) +
                                         " in steps of 1 (a rerun of some shards?): give the count: --shard auto/N");
      count = n;
    }
  } else if (env_count("JOB_COMPLETION_INDEX", index)) {
    from = "JOB_COMPLETION_INDEX";
    if (given_count < 0)
      throw ConfigError("--shard", "auto: a Kubernetes Indexed Job gives its index only (JOB_COMPLETION_INDEX); give the count of completions: --shard auto/N");
  } else if (env_count("AWS_BATCH_JOB_ARRAY_INDEX", index)) {
    from = "AWS_BATCH_JOB_ARRAY_INDEX";
    long n = 0;
    if (given_count < 0) {
      if (!env_count("AWS_BATCH_JOB_ARRAY_SIZE", n))
        throw ConfigError("--shard", "auto: AWS_BATCH_JOB_ARRAY_INDEX is set but AWS_BATCH_JOB_ARRAY_SIZE is not; give the count: --shard auto/N");
      count = n;
    }
  } else {
    throw ConfigError("--shard", "auto: none of SLURM_ARRAY_TASK_ID (Slurm job arrays), JOB_COMPLETION_INDEX "
                                 "(Kubernetes Indexed Jobs) or AWS_BATCH_JOB_ARRAY_INDEX (AWS Batch array jobs) is set");
  }
  if (count < 1 || index >= count)
    throw ConfigError("--shard", std::string("auto: ") + from + " = " + std::to_string(index) + " is not a shard of " +
                                     std::to_string(count) + " (0 <= index < count)");
  std::fprintf(stderr, "reinit: --shard auto: shard %ld/%ld (%s)\n", index, count, from);
  return Shard{static_cast<int>(index), static_cast<int>(count)};
}

}  // namespace

Shard parse_shard(const std::string& s) {
  int i = -1, n = -1;
  if (s == "auto") return shard_from_environment(-1);
  if (s.rfind("auto/", 0) == 0) {
    const std::string count = s.substr(5);
    if (!index_over_count("0/" + count, i, n) || n < 1)
      throw ConfigError("--shard", "expected auto/N with a count N >= 1, got '" + s + "'");
    return shard_from_environment(n);
  }
  if (!index_over_count(s, i, n) || i < 0 || n < 1 || i >= n)
    throw ConfigError("--shard", "expected I/N with 0 <= I < N, or auto (auto/N), got '" + s + "'");
  return Shard{i, n};
}

void add_batch_options(CLI::App* sub, BatchArgs& a, const std::string& config, const std::string& doc,
                       const std::string& unit, const std::string& dry) {
  sub->add_option("config", a.config, config)->required();
  sub->add_option("-o,--output", a.out, doc + " path (JSON); its journal is OUTPUT.journal");
  sub->add_option("--csv", a.csv, "also write the " + doc + " as CSV here");
  sub->add_option("--shard", a.shard, "run only shard I of N (" + unit + " with index % N == I), e.g. 0/4; auto (auto/N): I and N from "
                  "the array engine (Slurm, Kubernetes Indexed Jobs, AWS Batch; docs/cluster.md)");
  sub->add_option("-j,--threads", a.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)");
  sub->add_flag("--dry-run", a.dry_run, dry + ", run nothing");
  sub->add_option("--probe-cells", a.probe_cells,
                  "--dry-run: time the estimate on this many cells spread over the grid, however long they take "
                  "(default: as many as fit about 2 s, stopped past 10 s)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--no-prefix", a.no_prefix,
                "walk every run from its start instead of resuming the run prefix runs share up to the first "
                "push (same results; for benchmarks)");
  add_engine_options(sub, a.engine, a.simd);
  add_set_option(sub, a.sets);
}

void add_engine_options(CLI::App* sub, std::string& engine, std::string& simd) {
  sub->add_option("--engine", engine, "batch (default: walkers in SIMD lanes) or scalar (one walker at a "
                                      "time); the same results bit for bit");
  sub->add_option("--simd", simd, "instruction set of the lanes (AVX3, AVX2, SSE4, SCALAR; default the best "
                                  "this machine has), for comparisons");
}

Engine engine_from_options(const std::string& engine, const std::string& simd) {
  if (engine != "batch" && engine != "scalar")
    throw ConfigError("--engine", "expected batch or scalar, got '" + engine + "'");
  if (!force_simd_target(simd)) throw ConfigError("--simd", "not an instruction set of this machine: '" + simd + "'");
  return engine == "scalar" ? Engine::scalar : Engine::batch;
}

int batch_threads(const BatchArgs& a) { return thread_count(a.threads); }

Shard batch_shard(const BatchArgs& a) { return a.shard.empty() ? Shard{} : parse_shard(a.shard); }

void check_batch_outputs(const BatchArgs& a, const Scenario& base, const std::string& doc,
                         const std::string& alternatives) {
  check_distinct(scenario_inputs(a.config, base),
                 {{"--output", a.out}, {"the " + doc + "'s journal", a.out + ".journal"}, {"--csv", a.csv}});
  if (a.out.empty()) throw ConfigError("--output", "a " + doc + " path is required (or use " + alternatives + ")");
  check_file_output(a.out, "--output");
  check_writable(a.out, "--output");
  check_writable(a.csv, "--csv");
}

SweepOptions batch_run_options(const BatchArgs& a, int threads, const StopSignals& signals) {
  SweepOptions opt;
  opt.journal_path = a.out + ".journal";
  opt.shard = batch_shard(a);
  opt.sharded = !a.shard.empty();
  opt.threads = threads;
  opt.share_prefixes = !a.no_prefix;
  opt.stop = signals.flag();
  opt.engine = engine_from_options(a.engine, a.simd);
  return opt;
}

int stopped_exit(const std::string& what, const std::string& journal, const std::string& kept) {
  std::fprintf(stderr, "reinit: %s stopped; %s keeps the %s: rerun the same command to resume\n", what.c_str(),
               journal.c_str(), kept.c_str());
  return 130;
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& sets) {
  return scenario_from_json(read_config(path, sets));
}

void add_set_option(CLI::App* sub, std::vector<std::string>& sets) {
  sub->add_option("--set", sets, "override a field of the config: PATH=VALUE (repeatable), e.g. --set pushes[0].force=120 "
                                 "--set stop.duration=8; VALUE is JSON or a bare word; in a sweep config a scenario field "
                                 "may omit \"base.\" (docs/cli.md)")
      ->allow_extra_args(false);
}

void write_output(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    const bool ok = std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
    if (std::fflush(stdout) != 0 || !ok) throw IoError("standard output", std::string("write failed: ") + std::strerror(errno));
  } else {
    write_file_atomic(path, text);
  }
}

void check_file_output(const std::string& path, const std::string& option) {
  if (path == "-")
    throw ConfigError(option, "'-' (standard output) cannot hold a result that is resumed from its journal (written beside "
                              "it): give a file path");
}

void check_writable(const std::string& path, const std::string& option) {
  if (path.empty() || path == "-") return;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw ConfigError(option, "'" + path + "' is a directory; give a file path");
  if (output_kind(path, option) == OutputKind::stream) {  // written in place: no file is made beside it
    if (::access(path.c_str(), W_OK) != 0) throw ConfigError(option, "cannot write '" + path + "': " + std::strerror(errno));
    return;
  }
  const std::string probe = path + ".probe." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) throw ConfigError(option, "cannot write '" + path + "': " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

void write_finished(const Json& doc, const std::string& out, const std::string& csv_path, const std::string& csv,
                    const std::string& journal) {
  write_file_atomic(out, doc.dump() + "\n");
  if (!csv_path.empty()) write_output(csv_path, csv);  // "-": standard output
  ::unlink(journal.c_str());
}

void write_map_file(const std::string& out, const Json& map, MapFormat format) {
  if (format == MapFormat::netcdf) write_map_netcdf(out, map);
  else write_output(out, map.dump() + "\n");
}

void write_finished_map(const Json& map, const std::string& out, MapFormat format, const std::string& csv_path,
                        const std::string& csv, const std::string& journal) {
  if (format == MapFormat::json) return write_finished(map, out, csv_path, csv, journal);
  write_map_netcdf(out, map);
  if (!csv_path.empty()) write_output(csv_path, csv);
  ::unlink(journal.c_str());
}

std::vector<NamedPath> scenario_inputs(const std::string& config, const Scenario& sc) {
  std::vector<NamedPath> in{{"the config", config}};
  if (!sc.snapshot.file.empty()) in.push_back({"the config's snapshot.file", sc.snapshot.file});
  return in;
}

int thread_count(int requested) {
  if (requested < 0 || requested > 1024)
    throw ConfigError("--threads", "expected 0 (all cores) to 1024, got " + std::to_string(requested));
  return requested > 0 ? requested : omp_get_max_threads();
}

Json metadata() {
  return Json{{"reinit_version", version()}, {"git_commit", git_commit()}, {"simd", simd_target()}};
}

CentralEstimate central_estimate(const Json& doc, const SweepProbe& d, const CostEstimate& e, int threads,
                                 const BatchArgs& a) {
  CentralEstimate c;
  // calibration cells cut at their cap say the probe may run long; a probe the user sized runs anyway
  if (e.capped > 0 && a.probe_cells == 0) {
    c.why_not = "calibration cells ran past the cap";
    return c;
  }
  const Engine engine = engine_from_options(a.engine, a.simd);
  // --probe-cells: the user's size, run to its end; else sized to the calibration, watched
  const bool asked = a.probe_cells > 0;
  const size_t target = asked ? std::min(a.probe_cells, d.cells) : probe_target(e, d.cells, threads);
  c.probe = production_probe(doc, target, threads, engine, asked ? std::numeric_limits<double>::infinity() : 10.0);
  if (c.probe.cells == 0) {
    c.why_not = "the probe ran past its budget";
    return c;
  }
  c.groups = static_cast<double>(SubGrid(Grid{d.shape}, d.probe.dims_of(prefix_axes(d.probe))).grid.cells());
  c.prefix_steps = mean_prefix_steps(e, d.probe.base.dt);
  c.share_prefixes = !a.no_prefix;
  c.timed = true;
  return c;
}

double CentralEstimate::seconds(double runs, double snaps) const {
  return snaps + production_cells_s(probe, runs, groups, prefix_steps, share_prefixes);
}

std::string CentralEstimate::text(double runs, double snaps) const {
  if (!timed) return "not timed (" + why_not + ": the bound alone)";
  const double s = seconds(runs, snaps);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s (%.3g s; timed on %zu cells run as the sweep runs them, %.3g s, %.0f RK4 steps each)",
                fmt_duration(s).c_str(), s, probe.cells, probe.wall_s, probe.mean_steps);
  return buf;
}

void print_dry_run_warnings(const SweepConfig& probe, const CostEstimate& e) {
  for (const std::string& w : dry_run_warnings(probe, e)) std::printf("warning: %s\n", w.c_str());
}

void warn_if_all_undecided(size_t walking, size_t undecided, int horizon, const char* command) {
  if (walking == 0 && undecided > 0)
    std::fprintf(stderr, "reinit: warning: all %zu cells that kept walking ended undecided: stop.duration ran out before "
                 "the horizon (%d BSPs after the last push); give a longer stop.duration ('reinit %s --dry-run' "
                 "says how long)\n", undecided, horizon, command);
}

}  // namespace reinit::cli
