// The right-hand side with every switch frozen: each step g(z), each kink f(z) = max(0, z), the
// ground's "ankle below the terrain", the u0 gate and the posture clip read a mode bit instead
// of the sign of z. With the bits the state itself gives (modes_of) it is rhs() bit for bit
// (tests/stride_map_test.cpp); with the bits held over a step it is the smooth extension of one
// piece of the piecewise-smooth field, which the located stride map (core/stride_map.h)
// integrates between located switch crossings. Not on the sweeps' hot path.
#pragma once

#include <cstdint>

#include "core/dynamics.h"

namespace reinit {

// switch indices: the bit is on while the switching function z_k(x) > 0
namespace sw {
constexpr int neuron = 0;        // 0..13: u_i > 0 (f(u_i), and g(u_1), g(u_7), g(u_p1), g(u_p2))
constexpr int below = 14;        // 14, 15: ankle below the terrain, z = -clearance (left, right)
constexpr int hip_limit = 16;    // 16, 17: hip spread error s - x_h, -s - x_h
constexpr int knee_limit = 18;   // 18, 19: knee flexion error k - x_k
constexpr int knee_stop = 20;    // 20, 21: hyperextension h = shank - thigh
constexpr int posture_err = 22;  // 22, 23: k - phi_c
constexpr int foot_down = 24;    // 24, 25: ankle moving down, z = -yd (the ground's f(-yd))
constexpr int tonic = 26;        // hip height above the terrain minus Gamma (u0 on)
constexpr int feedback = 27;     // 27, 28: -x3, -x5 (the feedback's f(-x3), f(-x5))
constexpr int clip_high = 29;    // 29, 30: T_l - A_l - delta (the posture torque clipped high)
constexpr int clip_low = 31;     // 31, 32: -delta - (T_l - A_l) (clipped low)
constexpr int count = 33;
}  // namespace sw

using Modes = std::uint64_t;  // bit k: switch k on
inline bool on(Modes m, int k) { return (m >> k) & 1u; }

// dx/dt with the switches as the bits say
void switched_rhs(const Model& m, const Discrete& d, Modes modes, const State& x, State& dxdt);

// the switching functions z_k(x) (the clip's with the other bits as given)
void switch_values(const Model& m, const Discrete& d, Modes modes, const State& x, double z[sw::count]);

// the bits the state gives: z_k > 0 (the clip's from the gates that state gives)
Modes modes_of(const Model& m, const Discrete& d, const State& x);

}  // namespace reinit
