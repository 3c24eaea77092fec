// Stability of the steady gait: the fixed point of the located stride map (core/stride_map.h)
// by Newton from a fixed-step snapshot's section, its Floquet multipliers (core/floquet.h), and
// the gait sensitivity norm of the stride time and speed for a backward push impulse at the
// left BSP (docs/stability.md).
#pragma once

#include <string>
#include <vector>

#include "core/file_io.h"
#include "core/floquet.h"
#include "core/stride_map.h"

namespace reinit {

struct StabilitySettings {
  FloquetSettings fd;
  double newton_h = 1e-6;     // FD step of the Newton Jacobians [coordinate units]
  double newton_tol = 1e-10;  // fixed point: max |P(y) - y| [coordinate units]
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
};

// the section map of a model's gait in section coordinates c (outputs: stride time, speed)
SectionMap located_section_map(const Model& m, const SectionCoords& c, double dt);

GaitStability gait_stability(const Model& m, const Snapshot& s, double dt, const StabilitySettings& set = {});

Json gait_stability_to_json(const GaitStability& g);

}  // namespace reinit
