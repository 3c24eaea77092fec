// The switched field at width 1: core/physics/physics-inl.h with the ByModes / NoteModes policies
// (core/physics/lanes.cpp), and the bits a state gives.
#include "core/stability/switched_rhs.h"

#include "core/physics/lanes.h"

namespace reinit {

void switched_rhs(const Model& m, const Discrete& d, Modes md, const State& x, State& dxdt) {
  LaneDiscrete ld;
  ld.set(0, d);
  switched_rhs_lanes(1, m, ld, md, x.data(), dxdt.data());
}

void switch_values(const Model& m, const Discrete& d, Modes md, const State& x, double z[sw::count]) {
  LaneDiscrete ld;
  ld.set(0, d);
  switch_values_lanes(1, m, ld, md, x.data(), z);
}

Modes modes_of(const Model& m, const Discrete& d, const State& x) {
  double z[sw::count];
  switch_values(m, d, 0, x, z);  // every z but the clip's is independent of the bits
  Modes md = 0;
  for (int k = 0; k < sw::clip_high; ++k)
    if (z[k] > 0.0) md |= Modes{1} << k;
  switch_values(m, d, md, x, z);
  for (int k = sw::clip_high; k < sw::count; ++k)
    if (z[k] > 0.0) md |= Modes{1} << k;
  return md;
}

}  // namespace reinit
