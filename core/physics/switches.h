// The switches of the walker's right-hand side: each step g(z), each kink f(z) = max(0, z), the
// ground's "ankle below the terrain", the u0 gate and the posture clip is switch k, on while its
// switching function z_k(x) > 0. core/physics/physics-inl.h takes every one of these decisions through a
// switch policy: by the sign of z_k (the walker's field) or by mode bit k (the switched field of
// core/stability/switched_rhs.h), so the equations exist once.
#pragma once

#include <cstdint>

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

}  // namespace reinit
