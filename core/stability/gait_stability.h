// Stability of the steady gait: the fixed point of the located stride map (core/stability/stride_map.h)
// by Newton from a fixed-step snapshot's section, its Floquet multipliers (core/stability/floquet.h), and
// the gait sensitivity norm of the stride time and speed for a backward push impulse at the
// left BSP (docs/stability.md).
#pragma once

#include <string>
#include <vector>

#include "core/io/file_io.h"
#include "core/stability/floquet.h"
#include "core/stability/stride_map.h"

namespace reinit {

struct StabilitySettings {
  FloquetSettings fd;
  double newton_h = 1e-6;     // FD step of the Newton Jacobians [coordinate units]
  double newton_tol = 1e-10;  // fixed point: max |P(y) - y| [coordinate units]
  int mean_strides = 36;      // when Newton fails from the snapshot: it starts again from the
                              // mean of this many located sections, then from each [1]
};

struct GaitStability {
  bool ok = false;
  std::string failure;
  double dt = 0;                // the located integrator's grid step [s]
  FixedPoint fixed;             // in section coordinates
  Floquet floquet;
  State section = State::Zero();  // the located fixed point (x1 = the snapshot's)
  double period = NAN, speed = NAN;  // of the located gait [s], [m/s]
  double start_residual = NAN;  // max |P(y0) - y0| at the fixed-step snapshot's section
  double distance_to_snapshot = NAN;  // section_distance(located fixed point, snapshot section)
  double gsn = NAN;             // gait sensitivity norm, stride time and speed per N s
  std::vector<double> gsn_parts;  // its stride-time [s/(N s)] and speed [(m/s)/(N s)] parts
  int events_per_stride = 0;    // located crossings on the fixed point's stride [1]
  int busiest_switch = -1, busiest_crossings = 0;  // the switch crossed most on it (sw::) [1]
  std::string newton_start = "the snapshot's section";  // where the Newton that is reported started
};

// the section map of a model's gait in section coordinates c (outputs: stride time, speed)
SectionMap located_section_map(const Model& m, const SectionCoords& c, double dt);

// Newton from the orbit of y0 under f, for when it fails from y0 itself: an unstable fixed point
// is surrounded by the sections the gait visits, so it starts from the mean of the first
// set.mean_strides of them, then from each in turn, and keeps the first that converges (the
// mean's failure otherwise). tried: false when f fails at y0.
struct OrbitNewton {
  bool tried = false;
  FixedPoint fixed;
  std::string start;  // "mean of the located sections" or "located section k" (k from 1)
};
OrbitNewton newton_from_orbit(const SectionMap& f, const Eigen::VectorXd& y0, const StabilitySettings& set);

GaitStability gait_stability(const Model& m, const Snapshot& s, double dt, const StabilitySettings& set = {});

Json gait_stability_to_json(const GaitStability& g);

}  // namespace reinit
