// reinit sweep, adaptive: the levels of a boundary-adaptive map
#include <cstdio>

#include "cli/adaptive_cli.h"
#include "cli/api.h"
#include "cli/commands.h"
#include "sweep/config/refinement.h"
#include "sweep/run/estimate.h"

namespace reinit::cli {

int adaptive_dry_run(const Json& doc, const Shard& shard, bool sharded, int threads) {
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
  std::printf("estimated wall time with %d thread(s): level 0 %s, at most %s in all\n", threads, wall(first).c_str(),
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
  write_finished(map, paths.out, paths.csv, paths.csv.empty() ? "" : map_json_to_csv(map), opt.journal_path);
  print_summary(map, paths.out, s.cfg.horizon);
  return 0;
}

}  // namespace reinit::cli
