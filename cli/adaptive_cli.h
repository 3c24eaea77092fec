// reinit sweep of a config with "adaptive" (docs/sweep.md, "Adaptive maps"): its --dry-run and
// its run (cli/cmd_adaptive.cpp)
#pragma once

#include <string>

#include "cli/commands.h"
#include "cli/progress.h"
#include "sweep/config/adaptive.h"
#include "sweep/run/runner.h"

namespace reinit::cli {

struct MapPaths {
  std::string config, out, csv;
  MapFormat format = MapFormat::json;  // of out
};

// the level-0 cells and an upper bound on the cells run (every cell of the grid), with times;
// counted from the axes' sizes, only the calibration cells' values made
int adaptive_dry_run(const Json& doc, const Shard& shard, bool sharded, int threads, const BatchArgs& args);
// output paths checked by the caller; exit 130 when stopped (the journal keeps the cells run)
int run_adaptive_map(const AdaptiveSweep& s, const MapPaths& paths, const SweepOptions& opt, Progress& bar);

}  // namespace reinit::cli
