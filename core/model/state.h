// State layout of the walker: 40 continuous numbers plus the discrete state that events set.
#pragma once

#include <Eigen/Core>

namespace reinit {

constexpr int kStateSize = 40;
constexpr int kNeurons = 14;  // CPG 1..12, posture p1, p2
using State = Eigen::Matrix<double, kStateSize, 1>;

// index helpers; layout [x1..x6, xd1..xd6, u1, v1, ..., u12, v12, u_p1, v_p1, u_p2, v_p2]
namespace ix {
constexpr int x1 = 0, x2 = 1, x3 = 2, x4 = 3, x5 = 4, x6 = 5;
constexpr int xd1 = 6, xd2 = 7, xd3 = 8, xd4 = 9, xd5 = 10, xd6 = 11;
constexpr int neuron_base = 12;  // offset of u1 in the state
constexpr int u(int i) { return neuron_base + 2 * i; }      // i = 0..13 (12 = p1, 13 = p2)
constexpr int v(int i) { return neuron_base + 2 * i + 1; }
constexpr int up1 = u(12), up2 = u(13);
}  // namespace ix

enum Leg { kLeft = 0, kRight = 1 };

// knee flexion k = thigh - shank [rad]
inline double knee_angle(const State& x, Leg leg) {
  return leg == kLeft ? x[ix::x3] - x[ix::x4] : x[ix::x5] - x[ix::x6];
}

// set only between integration steps (events), read by the right-hand side
struct Discrete {
  bool contact[2] = {false, false};  // foot anchored to the ground
  double anchor[2] = {0.0, 0.0};     // touchdown x of each ankle [m]
  double phi_c = -0.1;               // knee target of the posture controller [rad]
  double push = 0.0;                 // horizontal force on the hip, signed (+x forward) [N]
};

}  // namespace reinit
