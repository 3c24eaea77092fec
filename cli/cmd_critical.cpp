// reinit critical: the boundary along one axis at every point of the others (docs/critical.md)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <unistd.h>

#include "cli/api.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "sweep/boundary/critical_curve.h"
#include "core/physics/lanes.h"
#include "sweep/run/estimate.h"

namespace reinit::cli {

namespace {

struct CriticalArgs : BatchArgs {
  bool dt_check = false;  // --dt-check
};

int ceil_log2(size_t n) {
  int k = 0;
  while ((size_t{1} << k) < n) ++k;
  return k;
}

// a bands search's brackets per point: the probe's changes between walking and not along the
// critical axis (at the probe's spacing, so a lower count), one at least
double probe_brackets(const ProductionProbe& p, size_t axis) {
  const Grid g{p.shape};
  double changes = 0, lines = 0;
  for (size_t cell = 0; cell < p.results.size(); ++cell) {
    const std::vector<size_t> c = g.coords(cell);
    if (c[axis] != 0) continue;
    ++lines;
    std::vector<size_t> at = c;
    for (size_t i = 1; i < p.shape[axis]; ++i) {
      const size_t prev = g.index(at);
      at[axis] = i;
      const size_t next = g.index(at);
      changes += (p.results[prev].outcome == CellOutcome::walking) != (p.results[next].outcome == CellOutcome::walking);
    }
  }
  return lines > 0 ? std::max(1.0, changes / lines) : 1.0;
}

// the search in rounds (the scan, then one bisection level of every bracket per round), each
// round's runs at once in the lanes: a round of fewer runs than lanes takes a full batch's time.
// Each point's runs share one prefix (walked once); the probe prices a run's own steps: a scan
// run as the probe's mean cell, a bisection run, next to the boundary, as its walking cells
// (which run to the horizon; the falls next to the boundary fall late)
double rounds_estimate(const CentralEstimate& c, double points, double scan, double brackets, int per_bracket, int threads,
                       const BatchArgs& a) {
  const bool batch = engine_from_options(a.engine, a.simd) == Engine::batch;
  const double slots = static_cast<double>(threads) * (batch ? std::max(1, simd_lanes()) : 1);
  const double prefix = c.share_prefixes ? c.prefix_steps : 0.0;
  const double scan_s = std::max(0.0, c.probe.mean_steps - prefix) * c.probe.step_s;
  const double bisect_s = std::max(0.0, c.probe.walking_steps - prefix) * c.probe.step_s;
  double s = std::min(c.groups, points) * prefix * c.probe.step_s;
  const auto batches = [slots](double runs) { return std::ceil(runs / slots) * slots; };  // whole batches of lanes
  s += batches(points * scan) * scan_s;
  s += per_bracket * batches(points * brackets) * bisect_s;
  return s;
}

}  // namespace

// the scan and the bisections bound a point's runs; the cost per run is measured. The lattice is
// counted from the axes' sizes; only the calibration cells' values are made
int critical_dry_run(const Json& doc, const Shard& shard, int threads, const BatchArgs& a) {
  CriticalSpec s;
  const Json lattice = critical_lattice_doc(doc, s);
  const SweepProbe d = sweep_probe(lattice);
  check_lattice(d.probe, s, d.cells);
  const size_t points = d.cells / (s.intervals + 1), mine = shard_share(points, shard);
  const Axis& ca = d.probe.axes[s.axis];
  const std::vector<long> scan = scan_indices(s);
  long widest = 1;
  for (size_t i = 0; i + 1 < scan.size(); ++i) widest = std::max(widest, scan[i + 1] - scan[i]);
  const int per_bracket = ceil_log2(static_cast<size_t>(widest));
  const size_t brackets = s.bands ? scan.size() - 1 : 1;
  const size_t most = scan.size() + brackets * static_cast<size_t>(per_bracket);
  std::printf("points: %zu (this shard: %zu); %s searched on [%g, %g] %s: %zu values, step %g (tolerance %g)\n", points,
              mine, ca.path.c_str(), s.start, s.stop, ca.unit.c_str(), s.intervals + 1,
              (s.stop - s.start) / static_cast<double>(s.intervals), s.tolerance);
  std::printf("runs per point: %zu scan values (%d probes) + at most %d per bisected bracket (%s): at most %zu\n", scan.size(),
              s.probes, per_bracket, s.bands ? "bands: every scan interval may hold one" : "one bracket", most);
  CostEstimate e = estimate_cost(d);
  e.snapshot_s /= threads;
  std::printf("calibration: %.1f ms per run over %zu runs, snapshots (%zu) %.2f s\n", e.per_cell_s * 1e3, e.calibration_cells,
              e.snapshots, e.snapshot_s);
  const double bound = e.snapshot_s + e.per_cell_s * static_cast<double>(mine * most) / threads;
  // central: the runs a point's search makes, its brackets counted from the probe's outcomes
  const CentralEstimate central = central_estimate(lattice, d, e, threads, a);
  const double brackets_central = s.bands && central.timed ? probe_brackets(central.probe, s.axis) : 1.0;
  std::printf("estimated wall time with %d thread(s): ", threads);
  if (central.timed) {
    const double est = rounds_estimate(central, static_cast<double>(mine), static_cast<double>(scan.size()),
                                       brackets_central, per_bracket, threads, a) + e.snapshot_s;
    std::printf("%s (%.3g s; %.1f runs per point in %d rounds, priced by %zu cells run as the sweep runs them, %.3g s)",
                fmt_duration(est).c_str(), est, static_cast<double>(scan.size()) + brackets_central * per_bracket,
                1 + per_bracket, central.probe.cells, central.probe.wall_s);
  } else {
    std::printf("%s", central.text(0, 0).c_str());
  }
  std::printf("; at most %s (%.3g s: every bracket bisected, each run alone, scalar, from its start)\n",
              fmt_duration(bound).c_str(), bound);
  print_dry_run_warnings(d.probe, e);
  return 0;
}

namespace {

void print_summary(const CriticalRun& r, const std::string& out, int horizon) {
  size_t counts[4] = {0, 0, 0, 0}, points = 0, islands = 0, bands = 0, walking = 0, undecided = 0;
  long runs = 0;
  for (const CriticalPoint& p : r.points) {
    if (!p.done) continue;
    ++points;
    ++counts[static_cast<int>(p.status)];
    islands += p.islands.empty() ? 0 : 1;
    bands += p.bands.size();
    runs += p.runs;
    walking += p.survived >= 0 || !p.bands.empty() ? 1 : 0;
    undecided += p.undecided_runs > 0 ? 1 : 0;  // in bands mode too, where no run is "fell"
  }
  std::fprintf(stderr, "reinit: %zu points in %.1f s with %d thread(s), %.1f runs per point: ", points, r.run.wall_time_s,
               r.run.threads, points ? static_cast<double>(runs) / static_cast<double>(points) : 0.0);
  if (counts[static_cast<int>(PointStatus::bands)])
    std::fprintf(stderr, "%zu walking bands", bands);
  else
    std::fprintf(stderr, "%zu with a boundary, %zu walk throughout, %zu fail at the start, %zu with islands above it",
                 counts[static_cast<int>(PointStatus::boundary)], counts[static_cast<int>(PointStatus::all_walk)],
                 counts[static_cast<int>(PointStatus::fails_at_start)], islands);
  std::fprintf(stderr, "; curve %s\n", out.c_str());
  warn_if_all_undecided(walking, undecided, horizon, "critical");
}

int run(const CriticalArgs& a) {
  const Json doc = read_config(a.config, a.sets);
  const Shard shard = batch_shard(a);
  const int threads = batch_threads(a);
  if (a.dry_run) return critical_dry_run(doc, shard, threads, a);
  const CriticalConfig cfg = critical_from_json(doc);
  if (a.dt_check && !a.shard.empty())
    throw ConfigError("--dt-check", "checks a whole curve: run it without --shard (or on the merged shards' config)");
  check_batch_outputs(a, cfg.lattice.base, "curve", "--dry-run");
  const StopSignals signals;
  SweepOptions opt = batch_run_options(a, threads, signals);
  Progress bar("points", "critical");
  opt.progress = [&bar](size_t d, size_t t) { bar(d, t); };
  CriticalRun run;
  Documented r = critical_document(cfg, a.config, opt, &run);
  if (r.interrupted) return stopped_exit("search", opt.journal_path, "finished runs");
  if (a.dt_check) {
    SweepOptions o = opt;
    Progress check_bar("points at dt/2", "critical");
    o.progress = [&check_bar](size_t d, size_t t) { check_bar(d, t); };
    const Documented checked = critical_dt_check(doc, r.doc, o);
    if (checked.interrupted) return stopped_exit("search", opt.journal_path, "finished runs");
    r.doc = checked.doc;
    std::fprintf(stderr, "reinit: dt check: %s\n", r.doc["numerical"]["verdict"].get<std::string>().c_str());
  }
  write_finished(r.doc, a.out, a.csv, a.csv.empty() ? "" : curve_json_to_csv(r.doc), opt.journal_path);
  print_summary(run, a.out, cfg.lattice.horizon);
  return 0;
}

}  // namespace

Subcommand add_critical(CLI::App& app) {
  auto a = std::make_shared<CriticalArgs>();
  auto* sub = app.add_subcommand("critical", "Find the boundary of walking along one axis at every point of the others");
  add_batch_options(sub, *a, "sweep JSON with one axis marked \"critical\": true (docs/critical.md)", "curve", "points",
                    "print the points, the runs per point and an estimated wall time");
  sub->add_flag("--dt-check", a->dt_check,
                "search every point again at dt/2 and report each boundary's shift (output block \"numerical\", CSV "
                "column shift_dt2; docs/model.md)");
  return {sub, [a] { return run(*a); }};
}

}  // namespace reinit::cli
