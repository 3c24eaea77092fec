// Sampled sweeps (docs/sweep.md, "Sampled sweeps"): "sample": {"n", "seed", "method"} makes n
// cells, each an independent draw of every axis entry from its distribution. Cell i's values
// depend only on (seed, i) and the entry: a counter-based SplitMix64 draw (random) or point i
// of a scrambled Sobol sequence (sobol), mapped by the entry's inverse CDF. So a sample is the
// same whatever the thread count, shard or resume, and its first cells do not depend on n.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/io/config_io.h"
#include "sweep/sampling/distribution.h"

namespace reinit {

enum class SampleMethod { random, sobol };

struct SampleSpec {
  int n = 0;     // cells [1]
  int seed = 0;  // [1]
  SampleMethod method = SampleMethod::random;
  Json to_json() const;
};

// the config's "sample" block, read like a scenario's fields
template <class V> void visit_fields(SampleSpec& s, V& v) {
  v.integer("n", s.n, 1, 100000000);
  v.integer("seed", s.seed, 0, 2147483647);
  v.choice("method", s.method, {{"random", SampleMethod::random}, {"sobol", SampleMethod::sobol}});
}

// the uniform draw in (0, 1) of cell i for axis entry `entry` (a group's paths share one)
double sample_unit(const SampleSpec& s, size_t i, size_t entry);

// one axis of a sampled sweep as its echo gives it: its distribution, a group's column of
// points, and the entry (generator stream or Sobol dimension) it draws from
struct SampledAxis {
  AxisDistribution dist;
  std::vector<double> column;  // points: this path's value at each point
  size_t entry = 0;
};

// from a sampled sweep's echo (its "sample" and "axes"): the axes in order, entries numbered
// as in the config (an axis with "group" shares the entry of the first one of its group).
// ConfigError naming the field for a malformed echo
SampleSpec sample_spec_from_echo(const Json& echo);
std::vector<SampledAxis> sampled_axes_from_echo(const Json& echo);

// the n per-cell values of one axis
std::vector<double> draw_values(const SampleSpec& s, const SampledAxis& a);

// a map's "axes" for a sweep echo: a grid's as its echo has them; a sampled sweep's with each
// axis's per-cell "values" added (drawn here from the echo alone)
Json map_axes_of(const Json& echo);

// how a map's (or a config echo's) axes give each cell's values: the dimension each axis takes
// its value index from and the dimensions' sizes (a sampled map: one dimension, the cells; a
// grid: one per axis, one per group). ConfigError naming the field for a malformed axes list
struct MapLayout {
  bool sampled = false;
  std::vector<size_t> dim;  // per axis
  std::vector<size_t> shape;  // per dimension
  size_t cells() const;
  // axis k's value index in cell i (its dimension's coordinate)
  size_t index(size_t k, size_t i) const;
};
MapLayout map_layout(const Json& axes, bool sampled, const std::string& file);

// per outcome class the fraction of finished cells with its 95 % Wilson interval and count,
// and n, from a map's results.outcome (null: a cell not run)
Json basin_stability(const Json& outcomes);
// the same from the finished cells' count per outcome class (in the classes' order)
Json basin_stability_of(const std::vector<size_t>& count);

}  // namespace reinit
