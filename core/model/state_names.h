// The state's 40 coordinates by name, in the layout of core/model/state.h: the names a config
// uses for a state perturbation (scenario field "perturb"), the trajectory's and the policy's.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "core/io/range.h"
#include "core/model/state.h"

namespace reinit {

struct StateCoordinate {
  const char* name;
  const char* unit;
  const char* meaning;
};

inline constexpr std::array<StateCoordinate, kStateSize> kStateCoordinates = {{
    {"x1", "m", "hip horizontal position"},
    {"x2", "m", "hip height"},
    {"x3", "rad", "left thigh angle"},
    {"x4", "rad", "left shank angle"},
    {"x5", "rad", "right thigh angle"},
    {"x6", "rad", "right shank angle"},
    {"xd1", "m/s", "hip horizontal speed"},
    {"xd2", "m/s", "hip vertical speed"},
    {"xd3", "rad/s", "left thigh rate"},
    {"xd4", "rad/s", "left shank rate"},
    {"xd5", "rad/s", "right thigh rate"},
    {"xd6", "rad/s", "right shank rate"},
    {"u1", "1", "CPG neuron 1's membrane state u"},
    {"v1", "1", "CPG neuron 1's recovery state v"},
    {"u2", "1", "CPG neuron 2's membrane state u"},
    {"v2", "1", "CPG neuron 2's recovery state v"},
    {"u3", "1", "CPG neuron 3's membrane state u"},
    {"v3", "1", "CPG neuron 3's recovery state v"},
    {"u4", "1", "CPG neuron 4's membrane state u"},
    {"v4", "1", "CPG neuron 4's recovery state v"},
    {"u5", "1", "CPG neuron 5's membrane state u"},
    {"v5", "1", "CPG neuron 5's recovery state v"},
    {"u6", "1", "CPG neuron 6's membrane state u"},
    {"v6", "1", "CPG neuron 6's recovery state v"},
    {"u7", "1", "CPG neuron 7's membrane state u"},
    {"v7", "1", "CPG neuron 7's recovery state v"},
    {"u8", "1", "CPG neuron 8's membrane state u"},
    {"v8", "1", "CPG neuron 8's recovery state v"},
    {"u9", "1", "CPG neuron 9's membrane state u"},
    {"v9", "1", "CPG neuron 9's recovery state v"},
    {"u10", "1", "CPG neuron 10's membrane state u"},
    {"v10", "1", "CPG neuron 10's recovery state v"},
    {"u11", "1", "CPG neuron 11's membrane state u"},
    {"v11", "1", "CPG neuron 11's recovery state v"},
    {"u12", "1", "CPG neuron 12's membrane state u"},
    {"v12", "1", "CPG neuron 12's recovery state v"},
    {"u_p1", "1", "posture neuron p1's membrane state u"},
    {"v_p1", "1", "posture neuron p1's recovery state v"},
    {"u_p2", "1", "posture neuron p2's membrane state u"},
    {"v_p2", "1", "posture neuron p2's recovery state v"},
}};

// the index of a coordinate's name in the state, -1 if none has it
inline int state_index(const std::string& name) {
  for (int i = 0; i < kStateSize; ++i)
    if (name == kStateCoordinates[static_cast<size_t>(i)].name) return i;
  return -1;
}

// a vector of the state by coordinate name, as config fields (a perturbation's delta and
// direction; scale: the weights of a norm)
struct StateVector {
  double v[kStateSize] = {};  // by coordinate, in the state's units (core/model/state_names.h)
};
struct StateScale {
  double v[kStateSize];  // the norm's unit per coordinate, in the coordinate's unit
  StateScale() {
    for (double& x : v) x = 1.0;
  }
};
template <class V> void visit_fields(StateVector& s, V& v) {
  for (size_t i = 0; i < kStateCoordinates.size(); ++i)
    v.num(kStateCoordinates[i].name, s.v[i], kStateCoordinates[i].unit, Range{-1e3, 1e3});
}

template <class V> void visit_fields(StateScale& s, V& v) {
  for (size_t i = 0; i < kStateCoordinates.size(); ++i)
    v.num(kStateCoordinates[i].name, s.v[i], kStateCoordinates[i].unit, Range{0.0, 1e6, true, false});
}


// the direction d as a jump of length 1 in the norm sqrt(sum_i (e_i / scale_i)^2):
// u_i = scale_i d_i / |d| (|d| Euclidean); zero when d is
inline State scaled_unit(const StateVector& d, const StateScale& scale) {
  double d2 = 0;
  for (double x : d.v) d2 += x * x;
  State u = State::Zero();
  if (!(d2 > 0)) return u;
  const double k = 1.0 / std::sqrt(d2);
  for (int i = 0; i < kStateSize; ++i) u[i] = k * scale.v[i] * d.v[i];
  return u;
}

}  // namespace reinit
