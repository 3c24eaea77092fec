// The evidence behind the sweep's early exit on recovery (docs/sweep.md quotes it). For every
// cell of each sweep config, run the cell WITHOUT early exit on recovery, to `--strides` left
// BSPs after the last push (or a fall), and keep the distance of each left-BSP Poincare section
// to the snapshot. Then, for recovery rules "k successive sections within tol":
//   - false recoveries: cells that met the rule and still fell: within the sweep's own horizon
//     (early exit would change the cell's outcome) and at any time up to --strides;
//   - unconfirmed: walking cells that never met it (they cost the full horizon);
//   - strides to decide: mean left-BSP sections until a walking cell met it (the cost).
// Also the two sides of the gap a tolerance must sit in: the section floor of walking cells
// (largest distance over their last 10 sections) and, for falling cells, the smallest value of
// "largest of k successive sections" (how close a falling run ever came to looking recovered).
//
// --check tests each config's own rule (base.stop.recovery_strides and recovery_tolerance, per
// cell if an axis sets them; --rule K,TOL checks that rule instead): it passes when no cell met the rule and fell within --strides and
// every falling cell's closest window of k sections stayed at least --margin (default 2) times
// the tolerance away; otherwise the exit status is 1. A sweep that sets a looser tolerance than
// the default for speed is checked this way (CTest demo_early_exit_check runs it on the demo).
// --dump FILE writes one JSON line per cell (outcome, fall time, sections, BSPs) for study.
//
//   build/release/bench_recovery [--strides N] [-j THREADS] [--check [--margin M] [--rule K,TOL]] [--dump FILE] CONFIG.json...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <omp.h>

#include "core/engine/simulate.h"
#include "core/io/config_io.h"
#include "core/physics/dynamics.h"
#include "sweep/config/grid.h"
#include "sweep/run/runner.h"

using namespace reinit;

namespace {

struct Cell {
  bool fell = false;
  bool fell_in_horizon = false;  // before the sweep's horizon: the outcome early exit must keep
  std::vector<double> d;  // left-BSP section distances after the pushes
  bool usable = false;    // its snapshot converged (else the sweep calls it no_gait)
  int k = 2;              // the cell's own rule: recovery_strides and recovery_tolerance
  double tol = 0.15;
  RunResult r;            // kept for --dump
};

// index of the section at which "k successive within tol" is first met (-1: never)
int decided_at(const std::vector<double>& d, int k, double tol) {
  int streak = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    streak = d[i] < tol ? streak + 1 : 0;
    if (streak >= k) return static_cast<int>(i);
  }
  return -1;
}

// smallest over windows of k successive sections of the window's largest distance
double closest_window(const std::vector<double>& d, int k) {
  double best = INFINITY;
  for (size_t i = 0; i + static_cast<size_t>(k) <= d.size(); ++i)
    best = std::min(best, *std::max_element(d.begin() + static_cast<long>(i), d.begin() + static_cast<long>(i) + k));
  return best;
}

std::string state_name(int i) {
  static const char* body[] = {"x1", "x2", "x3", "x4", "x5", "x6", "xd1", "xd2", "xd3", "xd4", "xd5", "xd6"};
  if (i < ix::neuron_base) return body[i];
  const int n = (i - ix::neuron_base) / 2;
  const char uv = (i - ix::neuron_base) % 2 ? 'v' : 'u';
  return n < 12 ? std::string(1, uv) + std::to_string(n + 1) : std::string(1, uv) + "_p" + std::to_string(n - 11);
}

// a JSON number, or null when not finite
std::string num(double v, const char* fmt = "%.4f") {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

long to_long(const char* s, const char* opt, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno || end == s || *end || v < lo || v > hi)
    throw UsageError(std::string(opt) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], got '" + s + "'");
  return v;
}

double to_double(const char* s, const char* opt) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno || end == s || *end || !std::isfinite(v) || !(v > 0))
    throw UsageError(std::string(opt) + ": expected a finite number > 0, got '" + s + "'");
  return v;
}

struct Options {
  int strides = 30;
  int threads = omp_get_max_threads();
  bool check = false;
  double margin = 2.0;
  bool margin_given = false;
  int rule_k = 0;  // --rule K,TOL: check this rule instead of each cell's own
  double rule_tol = 0;
  std::string dump_path;  // --dump FILE: one JSON line per cell (outcome, sections, BSPs)
  std::vector<std::string> configs;
};

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    const auto value = [&]() -> const char* {
      if (!has_value) throw UsageError(a + ": expected a value");
      return argv[++i];
    };
    if (a == "--strides") o.strides = static_cast<int>(to_long(value(), "--strides", 1, 10000));
    else if (a == "-j") o.threads = static_cast<int>(to_long(value(), "-j", 1, 1024));
    else if (a == "--check") o.check = true;
    else if (a == "--margin") o.margin = to_double(value(), "--margin"), o.margin_given = true;
    else if (a == "--rule") {
      const std::string r = value();
      const size_t comma = r.find(',');
      if (comma == std::string::npos) throw UsageError("--rule: expected K,TOL (e.g. 2,0.5), got '" + r + "'");
      o.rule_k = static_cast<int>(to_long(r.substr(0, comma).c_str(), "--rule K", 1, 1000));
      o.rule_tol = to_double(r.substr(comma + 1).c_str(), "--rule TOL");
    } else if (a == "--dump") o.dump_path = value();
    else if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    else o.configs.push_back(a);
  }
  if (o.configs.empty()) throw UsageError("no sweep config given");
  if (!o.check && (o.rule_k || o.margin_given)) throw UsageError("--rule and --margin go with --check");
  return o;
}

// every cell run without early exit to --strides left BSPs after the last push (or a fall)
std::vector<Cell> run_cells(const SweepConfig& cfg, const SnapshotSet& snaps, const Options& o, bool keep_runs,
                            const std::string& name) {
  std::vector<Cell> cells(cfg.cells());
  std::string error;
  size_t error_cell = cfg.cells();
  #pragma omp parallel for schedule(dynamic, 1) num_threads(o.threads)
  for (long i = 0; i < static_cast<long>(cfg.cells()); ++i) {
    const size_t cell = static_cast<size_t>(i);
    Scenario sc = cfg.cell_scenario(cell);
    cells[cell].k = o.rule_k ? o.rule_k : sc.stop.recovery_strides;
    cells[cell].tol = o.rule_k ? o.rule_tol : sc.stop.recovery_tolerance;
    const Snapshot& start = snaps.snaps[snaps.index_of(cfg, cell)];
    if (!start.converged) continue;  // no steady gait: no_gait, neither walking nor falling
    cells[cell].usable = true;
    sc.stop.stop_on_recovery = false;
    sc.stop.stop_on_fall = true;
    sc.stop.horizon = 2 * o.strides;  // BSPs of both legs
    sc.stop.duration = 1e4;           // the horizon ends the run
    RunResult r;
    try {
      r = simulate(make_model(sc.model), sc, &start);
    } catch (const std::exception& e) {  // nothing may leave the parallel region
      #pragma omp critical(bench_recovery_error)
      if (cell < error_cell) error_cell = cell, error = e.what();
      continue;
    }
    cells[cell].fell = r.outcome != Outcome::walking;
    cells[cell].fell_in_horizon = cells[cell].fell && (cfg.horizon < 0 || r.bsps_after_push < cfg.horizon);
    cells[cell].d = r.section_distances;
    if (keep_runs) cells[cell].r = r;
  }
  if (!error.empty()) throw std::runtime_error(name + ": cell " + std::to_string(error_cell) + ": " + error);
  return cells;
}

// --dump: one JSON line per cell of config c
void dump_cells(FILE* dump, size_t c, const std::vector<Cell>& cells) {
  for (size_t i = 0; i < cells.size(); ++i) {
    const RunResult& r = cells[i].r;
    std::fprintf(dump, "{\"config\": %zu, \"cell\": %zu, \"outcome\": \"%s\", \"fall_time\": %s, \"push_end\": %s, \"d\": [",
                 c, i, cells[i].usable ? outcome_name(r.outcome) : "no_gait", num(r.fall_time, "%.6f").c_str(),
                 num(r.last_push_end, "%.6f").c_str());
    for (size_t k = 0; k < r.section_distances.size(); ++k) std::fprintf(dump, "%s%.5f", k ? "," : "", r.section_distances[k]);
    std::fprintf(dump, "], \"bsps\": [");
    for (size_t k = 0; k < r.bsps.size(); ++k)
      std::fprintf(dump, "%s[%.5f,%d,%.5f,%.5f]", k ? "," : "", r.bsps[k].t, static_cast<int>(r.bsps[k].leg),
                   r.bsps[k].hip_speed, r.bsps[k].phi);
    std::fprintf(dump, "]}\n");
  }
}

// cell counts and the section floor of walking cells (largest distance over their last 10 sections)
struct Counts {
  size_t walking = 0, falling = 0, no_gait = 0;
  double floor_max = 0, floor_p99 = NAN;
};

Counts count(const std::vector<Cell>& cells) {
  Counts n;
  std::vector<double> late;
  for (const Cell& x : cells) {
    if (!x.usable) {
      ++n.no_gait;
      continue;
    }
    if (x.fell) {
      ++n.falling;
      continue;
    }
    ++n.walking;
    for (size_t i = x.d.size() > 10 ? x.d.size() - 10 : 0; i < x.d.size(); ++i) {
      n.floor_max = std::max(n.floor_max, x.d[i]);
      late.push_back(x.d[i]);
    }
  }
  std::sort(late.begin(), late.end());
  if (!late.empty()) n.floor_p99 = late[static_cast<size_t>(0.99 * static_cast<double>(late.size() - 1))];
  return n;
}

// the fastest-moving components at cell 0's snapshot section: a timing offset of dt seconds
// shows in them as |dx/dt| dt
void print_fastest_components(const SweepConfig& cfg, const Snapshot& s0) {
  const Model m0 = make_model(cfg.cell_scenario(0).model);
  State dx;
  Discrete d = s0.disc;
  rhs(m0, d, s0.section, dx);
  std::vector<int> order(kStateSize - 1);
  for (int i = 1; i < kStateSize; ++i) order[static_cast<size_t>(i - 1)] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::fabs(dx[a]) > std::fabs(dx[b]); });
  std::printf("   \"fastest_section_components\": {");
  for (int k = 0; k < 3; ++k)
    std::printf("%s\"%s\": %.1f", k ? ", " : "", state_name(order[static_cast<size_t>(k)]).c_str(),
                dx[order[static_cast<size_t>(k)]]);
  std::printf("},\n");
}

// for rules "k successive sections within tol": false recoveries, unconfirmed walking cells
// and the mean strides to decide
void print_rules(const std::vector<Cell>& cells, size_t walking) {
  const double tols[] = {0.15, 0.3, 0.5, 1.0, 2.0};
  std::printf("   \"falling_closest_window\": {");
  for (int k = 1; k <= 3; ++k) {
    double best = INFINITY;
    for (const Cell& x : cells)
      if (x.usable && x.fell) best = std::min(best, closest_window(x.d, k));
    std::printf("%s\"k%d\": %s", k > 1 ? ", " : "", k, num(best).c_str());
  }
  std::printf("},\n   \"rules\": [\n");
  bool first = true;
  for (int k = 1; k <= 3; ++k) {
    for (double tol : tols) {
      size_t false_rec = 0, false_in_horizon = 0, unconfirmed = 0;
      double sum = 0;
      for (const Cell& x : cells) {
        if (!x.usable) continue;
        const int at = decided_at(x.d, k, tol);
        if (x.fell) {
          false_rec += at >= 0;
          false_in_horizon += at >= 0 && x.fell_in_horizon;
        } else if (at < 0) {
          ++unconfirmed;
        } else {
          sum += at + 1;
        }
      }
      const size_t confirmed = walking - unconfirmed;
      std::printf("%s    {\"k\": %d, \"tol\": %.2f, \"false_in_horizon\": %zu, \"false_any_time\": %zu, \"unconfirmed\": %zu, "
                  "\"strides_to_decide\": %s}",
                  first ? "" : ",\n", k, tol, false_in_horizon, false_rec, unconfirmed,
                  num(confirmed ? sum / static_cast<double>(confirmed) : NAN, "%.2f").c_str());
      first = false;
    }
  }
  std::printf("\n   ]");
}

// --check: the config's own rule, cell by cell; true when it passes
bool print_check(const std::vector<Cell>& cells, const Counts& n, double margin, const std::string& name) {
  size_t false_rec = 0, unconfirmed = 0, fell_no_section = 0;
  double ratio = INFINITY;
  for (const Cell& x : cells) {
    if (!x.usable) continue;
    const int at = decided_at(x.d, x.k, x.tol);
    if (!x.fell) {
      unconfirmed += at < 0;
      continue;
    }
    false_rec += at >= 0;
    if (static_cast<int>(x.d.size()) < x.k) ++fell_no_section;  // fell before k sections
    else ratio = std::min(ratio, closest_window(x.d, x.k) / x.tol);
  }
  // a grid without a single gait has no evidence at all
  const bool pass = n.walking + n.falling > 0 && false_rec == 0 && !(ratio < margin);
  std::printf(",\n   \"check\": {\"false_any_time\": %zu, \"closest_falling_over_tol\": %s, \"margin\": %.2f, "
              "\"unconfirmed\": %zu, \"falling_before_k_sections\": %zu, \"pass\": %s}",
              false_rec, num(ratio, "%.3f").c_str(), margin, unconfirmed, fell_no_section, pass ? "true" : "false");
  if (n.walking + n.falling == 0)
    std::fprintf(stderr, "%s: the check fails: no cell reached a steady gait\n", name.c_str());
  else if (!pass)
    std::fprintf(stderr, "%s: the recovery rule fails the check: %zu false recoveries, closest falling window %.3f x the tolerance (margin %.2f)\n",
                 name.c_str(), false_rec, ratio, margin);
  return pass;
}

// one config's JSON object; false if its check failed
bool report(const SweepConfig& cfg, size_t c, const Options& o, FILE* dump) {
  const std::string& name = o.configs[c];
  const SnapshotSet snaps = make_snapshots(cfg, o.threads);
  const std::vector<Cell> cells = run_cells(cfg, snaps, o, dump != nullptr, name);
  if (dump) dump_cells(dump, c, cells);
  const Counts n = count(cells);
  std::printf("  {\"config\": \"%s\", \"cells\": %zu, \"walking\": %zu, \"falling\": %zu, \"no_gait\": %zu, "
              "\"strides_after_push\": %d,\n", name.c_str(), cells.size(), n.walking, n.falling, n.no_gait, o.strides);
  std::printf("   \"walking_floor\": {\"max\": %s, \"p99\": %s},\n", n.walking ? num(n.floor_max).c_str() : "null",
              num(n.floor_p99).c_str());
  const Snapshot& s0 = snaps.snaps[snaps.index_of(cfg, 0)];  // cell 0's
  if (s0.converged) print_fastest_components(cfg, s0);
  print_rules(cells, n.walking);
  const bool pass = !o.check || print_check(cells, n, o.margin, name);
  std::printf("}%s\n", c + 1 < o.configs.size() ? "," : "");
  std::fflush(stdout);
  return pass;
}

int run(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  // every config and every cell is parsed before anything runs or is written
  std::vector<SweepConfig> parsed;
  for (const std::string& path : o.configs) {
    parsed.push_back(sweep_from_json(read_json_file(path)));
    validate_cells(parsed.back(), Shard{}, o.threads);
    if (parsed.back().cell_scenario(0).start != StartKind::snapshot)
      throw ConfigError(path, "base.start must be \"snapshot\" (distances are to the snapshot)");
  }
  FILE* dump = nullptr;
  if (!o.dump_path.empty() && !(dump = std::fopen(o.dump_path.c_str(), "w")))
    throw ConfigError("--dump", "cannot write '" + o.dump_path + "': " + std::strerror(errno));
  bool failed = false;
  std::printf("[\n");
  for (size_t c = 0; c < o.configs.size(); ++c) failed = !report(parsed[c], c, o, dump) || failed;
  std::printf("]\n");
  if (dump) std::fclose(dump);
  return failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "bench_recovery: %s\nusage: %s [--strides N] [-j THREADS] [--check [--margin M] [--rule K,TOL]] "
                         "[--dump FILE] CONFIG.json...\n", e.what(), argv[0]);
    return 2;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "bench_recovery: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_recovery: failed: %s\n", e.what());
    return 1;
  }
}
