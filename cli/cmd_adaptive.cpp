// reinit sweep, adaptive: the levels of a boundary-adaptive map
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli/adaptive_cli.h"
#include "cli/api.h"
#include "cli/commands.h"
#include "core/physics/lanes.h"
#include "sweep/config/refinement.h"
#include "sweep/run/estimate.h"

namespace reinit::cli {

namespace {

// the cells an adaptive run of the whole grid runs, level by level, on an oracle map: each
// cell's outcome is its nearest probe cell's (a map at the probe's resolution), the levels
// decided by the refinement's own rule (corners that differ). 0 when the grid is too large to
// walk here (the bound alone then)
std::vector<double> oracle_levels(const Refinement& ref, const ProductionProbe& p, const std::vector<std::vector<size_t>>& keep) {
  const size_t n = ref.cells();
  if (n > 20000000) return {};
  const Grid full{ref.shape()}, probe{p.shape};
  std::vector<signed char> out(n, -1);
  const auto oracle = [&](size_t cell) {
    std::vector<size_t> c = full.coords(cell);
    for (size_t k = 0; k < c.size(); ++k) {  // the nearest kept value
      const std::vector<size_t>& kk = keep[k];
      const auto it = std::lower_bound(kk.begin(), kk.end(), c[k]);
      size_t j = static_cast<size_t>(it - kk.begin());
      if (j == kk.size() || (j > 0 && c[k] - kk[j - 1] <= kk[j] - c[k])) --j;
      c[k] = j;
    }
    return static_cast<signed char>(p.results[probe.index(c)].outcome);
  };
  std::vector<double> runs;
  std::vector<size_t> corners;
  for (int level = 0; level <= ref.levels(); ++level) {
    double run = 0;
    for (size_t cell : ref.cells_at(level)) {
      bool differ = level == 0;
      if (!differ) {
        ref.corners(cell, corners);
        for (size_t c : corners) differ = differ || out[c] != out[corners[0]];
      }
      out[cell] = differ ? oracle(cell) : out[corners[0]];
      run += differ ? 1 : 0;
    }
    runs.push_back(run);
  }
  return runs;
}

}  // namespace

int adaptive_dry_run(const Json& doc, const Shard& shard, bool sharded, int threads, const BatchArgs& args) {
  Json plain = doc;
  plain.erase("adaptive");
  const SweepProbe d = sweep_probe(plain);
  const AdaptiveSpec spec = adaptive_spec_from_json(doc["adaptive"], d.shape);
  const Refinement ref(d.shape, spec.initial);
  size_t first = 1, covered = d.cells;
  for (size_t n : spec.initial) first *= n;
  if (sharded) {  // the cells in (the closure of) the shard's boxes, counted by class
    const std::function<bool(size_t)> owns = [shard](size_t box) { return shard.owns(box); };
    first = ref.count_covered(owns, true);
    covered = ref.count_covered(owns, false);
  }
  std::printf("cells: %zu in the full grid (this shard covers %zu), axes: %zu; adaptive: levels 0-%d\n", d.cells, covered,
              d.shape.size(), ref.levels());
  std::printf("level 0 runs %zu cells; each later level only those whose face corners differ: at most %zu cells in all "
              "(every covered cell)%s\n",
              first, covered, spec.verify > 0 ? ", verification included" : "");
  CostEstimate e = estimate_cost(d);
  e.snapshot_s /= threads;
  std::printf("calibration: %.1f ms per cell over %zu cells, snapshots %.2f s\n", e.per_cell_s * 1e3, e.calibration_cells,
              e.snapshot_s);
  const auto wall = [&](size_t n) { return fmt_duration(e.snapshot_s + e.per_cell_s * static_cast<double>(n) / threads); };
  // central: the levels run on an oracle map at the probe's resolution (whole grid, scaled to
  // the shard's share), each level a batch of runs priced by the probe
  const CentralEstimate central = central_estimate(plain, d, e, threads, args);
  std::printf("estimated wall time with %d thread(s): ", threads);
  const std::vector<double> levels = central.timed ? oracle_levels(ref, central.probe, central.probe.keep) : std::vector<double>{};
  if (!levels.empty()) {
    const double share = static_cast<double>(covered) / static_cast<double>(d.cells);
    // each level (and the verification) a run of its own: whole batches of the lanes
    const bool batch = engine_from_options(args.engine, args.simd) == Engine::batch;
    const double slots = static_cast<double>(threads) * (batch ? std::max(1, simd_lanes()) : 1);
    const auto stage_s = [&](double n) { return n > 0 ? central.seconds(std::ceil(n / slots) * slots, 0) : 0.0; };
    double run = 0, seconds = e.snapshot_s;
    for (size_t l = 0; l < levels.size(); ++l) {
      run += levels[l] * share;
      seconds += stage_s(levels[l] * share);
    }
    const double verify = std::ceil(spec.verify * (static_cast<double>(covered) - run));
    seconds += stage_s(verify);
    std::printf("in all %s (%.3g s; about %.0f cells run over %zu levels and %.0f verified, on a map at the resolution of "
                "%zu probe cells run as the sweep runs them)",
                fmt_duration(seconds).c_str(), seconds, run, levels.size(), verify, central.probe.cells);
  } else {
    std::printf("in all %s", central.timed ? "not estimated (a grid too large to walk here)" : central.text(0, 0).c_str());
  }
  std::printf("; at most: level 0 %s, %s in all (every covered cell, alone, scalar)\n", wall(first).c_str(),
              wall(covered).c_str());
  print_dry_run_warnings(d.probe, e);
  return 0;
}

namespace {

void print_summary(const Json& map, const std::string& out, int horizon) {
  const Json& a = map["adaptive"];
  const Json& v = a["verify"];
  size_t walking = 0, total = 0, undecided = 0;
  for (const Json& o : map["results"]["outcome"])
    if (!o.is_null()) ++total, walking += o == "walking", undecided += o == "undecided";
  const double run = a["simulated"].get<double>();
  std::fprintf(stderr, "reinit: adaptive map of %zu cells in %.1f s: %.0f run over %d levels, %zu filled (%.1fx fewer runs than the grid)",
               total, map["run"]["wall_time_s"].get<double>(), run, a["levels"].get<int>(), a["filled"].get<size_t>(),
               run > 0 ? static_cast<double>(total) / run : 0.0);
  if (v["cells"].get<size_t>() > 0)
    std::fprintf(stderr, "; verify: %zu of %zu filled cells wrong (95 %% interval %.4f-%.4f)", v["wrong"].get<size_t>(),
                 v["cells"].get<size_t>(), v["ci95"][0].get<double>(), v["ci95"][1].get<double>());
  std::fprintf(stderr, "; %zu walking; map %s\n", walking, out.c_str());
  warn_if_all_undecided(walking, undecided, horizon, "sweep");
}

}  // namespace

int run_adaptive_map(const AdaptiveSweep& s, const MapPaths& paths, const SweepOptions& opt, Progress& bar) {
  const Documented r = sweep_document(s, paths.config, opt, [&bar](const std::string& stage) { bar.stage(stage); });
  if (r.interrupted) return stopped_exit("sweep", opt.journal_path, "cells run");
  const Json& map = r.doc;
  write_finished_map(map, paths.out, paths.format, paths.csv, paths.csv.empty() ? "" : map_json_to_csv(map), opt.journal_path);
  print_summary(map, paths.out, s.cfg.horizon);
  return 0;
}

}  // namespace reinit::cli
