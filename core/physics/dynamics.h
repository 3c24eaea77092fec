// The continuous equations of the walker: body (Appendix A), ground, joint torques, CPG and
// posture neurons (eqs 2.1-2.4). Stateless: everything discrete comes in through Discrete.
// The hot path (rhs) allocates nothing, dispatches nothing virtually, and reads no JSON.
#pragma once

#include <Eigen/Core>

#include "core/model/model.h"
#include "core/model/state.h"

namespace reinit {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// intermediate quantities of one right-hand-side evaluation (for tests, trajectories, torques)
struct Terms {
  double T_r[6] = {};    // active joint torques incl. limiters, T_r1..T_r6 [N m]
  double T_p[4] = {};    // passive joint torques T_rp1..T_rp4 [N m]
  double T_bsp[2] = {};  // posture controller torques, left/right [N m]
  double F_g[4] = {};    // ground forces F_g1..F_g4 [N]
  double u0 = 0;         // tonic neural input [1]
};

struct Ankle {
  double x, y, xd, yd;  // position [m] and velocity [m/s]
};

inline double relu(double z) { return z > 0.0 ? z : 0.0; }
inline double step(double z) { return z > 0.0 ? 1.0 : 0.0; }

// terrain height y_g(x) [m]
inline double terrain_height(const GroundParams& g, double x) {
  return g.terrain == TerrainKind::slope ? g.slope * x : 0.0;
}

Ankle ankle(const Model& m, const State& x, Leg leg);
// ankle height above the terrain [m]
double clearance(const Model& m, const State& x, Leg leg);

// dx/dt; if terms is non-null it also receives the intermediate torques and forces
void rhs(const Model& m, const Discrete& d, const State& x, State& dxdt, Terms* terms = nullptr);

// the body part, for tests: mass matrix P(x) and the generalized force vector Q
Mat6 mass_matrix(const Model& m, const State& x);
Vec6 generalized_forces(const Model& m, const Discrete& d, const State& x, Terms* terms = nullptr);

// kinetic, potential and total mechanical energy of the body [J]
double kinetic_energy(const Model& m, const State& x);
double potential_energy(const Model& m, const State& x);
inline double mechanical_energy(const Model& m, const State& x) {
  return kinetic_energy(m, x) + potential_energy(m, x);
}

}  // namespace reinit
