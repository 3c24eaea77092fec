// Boundary-adaptive survival maps (docs/sweep.md, "Adaptive maps"): a sweep config with
// "adaptive": {"initial": [n_0, n_1, ...], "verify": fraction} runs the initial sub-grid, then
// level by level only the cells whose face corners differ in outcome (sweep/config/refinement.h), and
// fills the rest from their corners. The map is the full grid's, with results.simulated.
#pragma once

#include <vector>

#include "sweep/config/grid.h"

namespace reinit {

struct AdaptiveSpec {
  std::vector<size_t> initial;  // level-0 values per axis
  double verify = 0;            // fraction of the filled cells run again to measure the fill's error
};

struct AdaptiveSweep {
  SweepConfig cfg;  // the full grid; adaptive: its echo holds "adaptive", and so its hash
  bool adaptive = false;
  AdaptiveSpec spec;
};

// the "adaptive" block for a grid of this shape; ConfigError naming the field
AdaptiveSpec adaptive_spec_from_json(const Json& a, const std::vector<size_t>& shape);

// a sweep config with or without "adaptive" (ConfigError naming adaptive.initial[k] when
// (count_k - 1) is no multiple of (n_k - 1)); full (--no-adaptive): checked, then dropped, so
// that the full grid runs as the plain sweep
AdaptiveSweep adaptive_sweep_from_json(const Json& j, bool full = false);

}  // namespace reinit
