// The compiled, immutable model: parameters with every constant the right-hand side needs
// precomputed (mass-matrix coefficients, per-neuron time constants, a flat connection list).
// Built once from ModelParams; shared read-only by all threads.
#pragma once

#include <array>

#include "core/model/params.h"
#include "core/model/state.h"

namespace reinit {

struct Connection {
  int from = 0;  // source neuron index 0..13 (12 = p1, 13 = p2)
  int to = 0;    // target neuron index 0..13
  double w = 0;  // weight [1]
};

struct Model {
  ModelParams params;

  // body
  double M = 0;                // total mass [kg]
  double A1 = 0, A2 = 0, A3 = 0, A4 = 0;  // (m2/2+m3) l1, m3 l2/2, (m4/2+m5) l3, m5 l4/2 [kg m]
  double B34 = 0, B56 = 0;     // m3 l1 l2 / 2, m5 l3 l4 / 2 [kg m^2]
  double P33 = 0, P44 = 0, P55 = 0, P66 = 0;  // constant diagonal entries of P [kg m^2]
  double G3 = 0, G4 = 0, G5 = 0, G6 = 0;      // gravity moment coefficients g*A [N m]

  // neurons (14: CPG 1..12, then p1, p2)
  std::array<double, kNeurons> inv_tau{};  // 1/tau_i after time scaling [1/s]
  std::array<double, kNeurons> rate{};     // slow-variable rate after time scaling [1/s]
  static constexpr int kMaxConnections = 64;
  std::array<Connection, kMaxConnections> conn{};
  int n_conn = 0;

  // readings compiled to numbers, so that the right-hand side takes no branch on them
  int tr2_neuron = 2;             // neuron driving the knee flexor T_r2: 2 = u3, 1 = u2 as printed
  double hip_limit_e = 0;         // hip limiter stiffness, signed: -p_e1 restoring, +p_e1 printed [N m/rad]
  double knee_limit_v = 0;        // knee limiter damping, signed: +p_v2 restoring, -p_v2 printed [N m s/rad]
  double knee_stop_k = 0;         // knee stop stiffness: k_r (damped), k_r - b_r (printed) [N m/rad]
  double knee_stop_b = 0;         // knee stop damping: b_r (damped), 0 (printed) [N m s/rad]
  double posture_b2 = 0;          // posture damping, signed: +p_b2 damping, -p_b2 printed [N m s/rad]
  double antagonist_always = 0;   // 1: antagonist always on (printed), 0: gated [1]

  double body_weight() const { return M * params.body.g; }
};

// compile parameters; throws ConfigError for weights naming unknown neurons
Model make_model(const ModelParams& p);

// parse "1".."12", "p1", "p2" to an index 0..13, or -1
int neuron_index(const std::string& name);

}  // namespace reinit
