// The minimal fatal shock (`reinit shock`, docs/perturbations.md): the smallest jump of the state,
// in a norm weighted per coordinate, after which the walker falls within the horizon. The survey
// is a critical search (sweep/boundary/critical.h): a group axis of unit directions in the chosen
// coordinates (evenly spaced angles in 2-D, Sobol points mapped to the sphere above) against the
// jump's size (perturb[0].size) as the critical axis, so it has everything critical searches have:
// batch lanes, journal and resume, shards, progress, dry run. The report reads the curve: the
// radius along every direction, the smallest and its direction; optimizer/shock_refine refines it.
#pragma once

#include <string>
#include <vector>

#include "core/io/config_io.h"

namespace reinit {

struct ShockSpec {
  std::vector<std::string> coordinates;  // state coordinates spanning the shock (core/model/state_names.h)
  std::vector<int> index;                // their indices in the state
  size_t directions = 32;                // directions surveyed [1]
  double radius_max = 1.0;               // the survey's largest size [1: in the scale's norm]
  double tolerance = 0.01;               // of the radius [1]
  int probes = 3;                        // interior sizes scanned before bisecting [1]
  int refine_best = 2;                   // directions refined by NLopt (0: none) [1]
  int refine_maxeval = 30;               // evaluations per refined direction [1]
  int seed = 0;                          // of the Sobol scramble (3 coordinates or more) [1]
};

struct ShockConfig {
  ShockSpec spec;
  std::vector<std::vector<double>> directions;  // unit vectors in the coordinates (Euclidean)
  Json critical;  // the survey as a critical config (reinit critical reads it as it is)
  Json echo;      // the shock config as parsed, defaults filled
  std::string hash;
};

// "directions": a count (made by shock_directions) or a list of vectors (normalised here).
// ConfigError naming the field: base.perturb[0] must exist (its onset and scale are the shock's),
// coordinates known and distinct, sizes positive, tolerance below radius.stop
ShockConfig shock_from_json(const Json& j);

// the directions: n = 1: +-1; n = 2: angles 2 pi k / K; n >= 3: scrambled Sobol points through
// the inverse normal CDF, normalised (uniform on the sphere as K grows)
std::vector<std::vector<double>> shock_directions(size_t n, size_t count, int seed);

// one direction's radius from a curve's point: survived (largest size that walked), fell
// (smallest that fell above it; NaN when every size walked), outcome at fell, status
struct ShockRadius {
  std::vector<double> direction;
  double survived = 0, fell = 0;
  std::string status, outcome;
  double radius() const;  // midpoint of the bracket; radius_max when nothing fell
};
std::vector<ShockRadius> shock_radii(const ShockConfig& cfg, const Json& curve);

// the report: the survey's radii, the minimum and its direction (as coordinates and as the
// jump in the state's units: size * scale_i * u_i), and what refinement adds (`refined`, may be null)
Json shock_report(const ShockConfig& cfg, const Json& curve, const Json& refined);

}  // namespace reinit
