// Subcommands of the reinit executable. Each add_* declares its subcommand with a struct of its
// options (filled by CLI11 when the command line is parsed) and returns what to run if it was
// the one given.
#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/engine/report.h"
#include "sweep/run/estimate.h"
#include "sweep/run/runner.h"
#include "sweep/store/map_netcdf.h"
#include "sweep/store/survival_map.h"

namespace reinit::cli {

struct Subcommand {
  CLI::App* app = nullptr;   // parsed() when given on the command line
  std::function<int()> run;  // runs it with its options; returns the exit code
};

// the exit code of the subcommand given (2 if none was)
int run_selected(const std::vector<Subcommand>& subs);

Subcommand add_simulate(CLI::App& app);  // cli/cmd_simulate.cpp
Subcommand add_snapshot(CLI::App& app);
Subcommand add_defaults(CLI::App& app);
Subcommand add_sweep(CLI::App& app);     // cli/cmd_sweep.cpp
Subcommand add_merge(CLI::App& app);
Subcommand add_convert(CLI::App& app);
Subcommand add_critical(CLI::App& app);  // cli/cmd_critical.cpp
Subcommand add_shock(CLI::App& app);     // cli/cmd_shock.cpp
Subcommand add_optimize(CLI::App& app);  // cli/cmd_optimize.cpp
Subcommand add_branch(CLI::App& app);    // cli/cmd_branch.cpp
Subcommand add_mfpt(CLI::App& app);      // cli/cmd_mfpt.cpp
Subcommand add_policy(CLI::App& app);    // cli/cmd_policy.cpp
Subcommand add_calibrate(CLI::App& app);  // cli/cmd_calibrate.cpp
Subcommand add_report(CLI::App& app);     // cli/cmd_report.cpp

// while alive, SIGINT and SIGTERM (Ctrl-C, scancel, Slurm preemption) set flag() so a long
// command can stop cleanly with what it has; a second signal ends the process. The previous
// handlers come back on destruction.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  const std::atomic<bool>* flag() const;
  // sets flag() as a signal would (the Python package: a progress callback that raised)
  static void request_stop();

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

// the options of the long batch commands (sweep, critical): the config, where results go, the
// shard, the threads, --dry-run and --no-prefix
struct BatchArgs {
  std::string config, out, csv, shard, engine = "batch", simd;
  std::vector<std::string> sets;  // --set
  int threads = 0;
  size_t probe_cells = 0;  // --probe-cells: the dry run's timed sub-grid (0: sized to ~2 s)
  bool dry_run = false, no_prefix = false;
};
// declares them on sub: `config` says what the config holds, `doc` names what -o writes
// ("survival map"), `unit` what a shard splits ("cells"), `dry` what --dry-run prints
void add_batch_options(CLI::App* sub, BatchArgs& a, const std::string& config, const std::string& doc,
                       const std::string& unit, const std::string& dry);
// reinit critical --dry-run of a critical config (reinit shock's survey prints it too)
int critical_dry_run(const Json& doc, const Shard& shard, int threads, const BatchArgs& a);
// --engine and --simd alone (add_batch_options declares them too)
void add_engine_options(CLI::App* sub, std::string& engine, std::string& simd);
// --engine and --simd checked (ConfigError naming the option) and applied: the engine, with the
// lanes' instruction set forced as --simd asks
Engine engine_from_options(const std::string& engine, const std::string& simd);
// --threads checked (ConfigError naming it, 0..1024) and resolved: 0 = all cores
int batch_threads(const BatchArgs& a);
// --shard parsed (the whole run when not given)
Shard batch_shard(const BatchArgs& a);
// before a run over scenarios like `base`: -o, its journal and --csv none of the files read
// (the config, its snapshot file), -o given (else ConfigError naming --output, with
// `alternatives`), -o and --csv writable; `doc` names what -o writes ("map")
void check_batch_outputs(const BatchArgs& a, const Scenario& base, const std::string& doc,
                         const std::string& alternatives);
// a batch run's options: the journal beside -o, the shard, threads, prefixes, the stop flag
SweepOptions batch_run_options(const BatchArgs& a, int threads, const StopSignals& signals);
// a batch run stopped by a signal: says that the journal keeps the `kept` and how to resume; 130
int stopped_exit(const std::string& what, const std::string& journal, const std::string& kept);

// shared helpers
// "I/N", or "auto" / "auto/N" from the array engine's environment (--shard); ConfigError naming --shard
Shard parse_shard(const std::string& s);
// the config file with its --set overrides (read_config), read as a scenario
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& sets = {});
// --set PATH=VALUE, repeatable: a field of the config overridden (core/model/overrides.h)
void add_set_option(CLI::App* sub, std::vector<std::string>& sets);
void write_output(const std::string& path, const std::string& text);  // "-" = stdout
// before a long run: a file can be created beside `path` (ConfigError naming the option if
// not), so that a bad output path fails at once instead of after the work; "" and "-" pass
void check_writable(const std::string& path, const std::string& option);
// the output of a run resumed from a journal beside it (sweep, critical, mfpt, branch, calibrate) is a
// file: "-" (standard output) is refused, ConfigError naming the option
void check_file_output(const std::string& path, const std::string& option);
Json metadata();
// what a run of this scenario reads: the config file and the snapshot file it names, if any
std::vector<NamedPath> scenario_inputs(const std::string& config, const Scenario& sc);
// --threads: 0 = OpenMP's default, else 1..1024 (ConfigError naming --threads)
int thread_count(int requested);
// a finished run's document (and its CSV when csv_path is given) written atomically, then its
// journal removed: the document holds every result
void write_finished(const Json& doc, const std::string& out, const std::string& csv_path, const std::string& csv,
                    const std::string& journal);
// a survival map's document to `out` in the format: JSON text, or NetCDF-4 (sweep/store/map_netcdf.h)
void write_map_file(const std::string& out, const Json& map, MapFormat format);
// the same as write_finished does, in the format
void write_finished_map(const Json& map, const std::string& out, MapFormat format, const std::string& csv_path,
                        const std::string& csv, const std::string& journal);

// --dry-run's central estimate for the sweep-shaped doc (a sweep, a critical lattice), from its
// probe d and calibration e: a sub-grid timed through the production path (estimate.h,
// production_probe) with the run's threads, engine and prefixes
struct CentralEstimate {
  bool timed = false;
  std::string why_not;    // when not timed
  ProductionProbe probe;  // the sub-grid's cells, run
  double groups = 0, prefix_steps = 0;
  bool share_prefixes = true;
  double seconds(double runs, double snaps) const;  // snaps + `runs` cell runs [s]
  // "12s (12.3 s; timed on 60 cells ...)" or "not timed (...)"
  std::string text(double runs, double snaps) const;
};
CentralEstimate central_estimate(const Json& doc, const SweepProbe& d, const CostEstimate& e, int threads,
                                 const BatchArgs& a);

// --dry-run's warnings (dry_run_warnings) on standard output: sweep, adaptive map, critical
void print_dry_run_warnings(const SweepConfig& probe, const CostEstimate& e);
// the end message of a run none of whose cells walks while `undecided` ended undecided
// (stop.duration ran out before the horizon); `command` is the one whose --dry-run says how long
void warn_if_all_undecided(size_t walking, size_t undecided, int horizon, const char* command);

}  // namespace reinit::cli
