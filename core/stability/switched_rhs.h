// The switched field: the right-hand side with every switch frozen, each step g(z), each kink
// f(z) = max(0, z), the ground's "ankle below the terrain", the u0 gate and the posture clip
// reading a mode bit instead of the sign of z (the switches of core/physics/switches.h). It is not a
// second copy of the physics: core/physics/physics-inl.h takes every switch decision through a policy,
// by sign for rhs(), by bit here, and the switching functions z_k are the values the physics
// tests. With the bits the state itself gives (modes_of) it is rhs() bit for bit
// (tests/stride_map_test.cpp); with the bits held over a step it is the smooth extension of one
// piece of the piecewise-smooth field, which the located stride map (core/stability/stride_map.h)
// integrates between located switch crossings. Not on the sweeps' hot path.
#pragma once

#include "core/physics/dynamics.h"
#include "core/physics/switches.h"

namespace reinit {

// dx/dt with the switches as the bits say
void switched_rhs(const Model& m, const Discrete& d, Modes modes, const State& x, State& dxdt);

// the switching functions z_k(x) (the clip's with the other bits as given)
void switch_values(const Model& m, const Discrete& d, Modes modes, const State& x, double z[sw::count]);

// the bits the state gives: z_k > 0 (the clip's from the gates that state gives)
Modes modes_of(const Model& m, const Discrete& d, const State& x);

}  // namespace reinit
