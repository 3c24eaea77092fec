// The located stride map: from a left BSP to the next, integrated by RK4 with every switch of
// the right-hand side frozen over a step (core/stability/switched_rhs.h) and every crossing located
// inside the step (Illinois regula falsi on re-integrated partial steps), the step split there
// and the reset applied at the crossing: touchdown (contact, anchor at the ankle's x there),
// release, and the left BSP that ends the stride (a left touchdown with the thigh forward, eq
// 1.3). The steps keep the grid n dt from the section, so the map is a smooth function of the
// section state between changes of the switching sequence, unlike the fixed-step walker's
// (first-order events: docs/stability.md). An analysis integrator: sweeps keep the walker.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "core/engine/walker.h"
#include "core/stability/switched_rhs.h"

namespace reinit {

struct Stride {
  bool ok = false;
  std::string failure;  // why not: "fell", "diverged", "no left BSP within t_max", "chatter"
  State x = State::Zero();  // at the next left BSP (the left ankle on the terrain)
  Discrete disc;            // contacts and anchors there
  double period = 0;        // time from section to section [s]
  int events = 0;           // located switch crossings [1]
  std::array<int, sw::count> crossings{};  // per switch (sw:: indices) [1]
  long rk4_steps = 0;       // full and partial steps, root finding included [1]
};

// from x0 at a left BSP (the left ankle on the terrain, in contact), with the discrete state d0
// (right contact and anchor, phi_c, push 0)
Stride located_stride(const Model& m, const State& x0, const Discrete& d0, double dt, double t_max = 5.0);

// coordinates on the left-BSP section: the state without x1 (translation) and x2 (the left
// ankle on the terrain fixes it), then, if the right foot is in contact, its anchor relative
// to the hip; 38 or 39 numbers
struct SectionCoords {
  bool right_contact = true;
  int size() const { return right_contact ? 39 : 38; }
  Eigen::VectorXd reduce(const State& x, const Discrete& d) const;
  // the section state (x1 = x1_ref) and its discrete state (phi_c as given)
  void expand(const Model& m, const Eigen::VectorXd& y, double x1_ref, double phi_c, State& x, Discrete& d) const;
};

// the change of the section coordinates per unit backward impulse on the hip (1 N s): the rates
// jump by -P(x)^-1 e_1 [(m/s, rad/s) per N s]
Eigen::VectorXd push_impulse_direction(const Model& m, const SectionCoords& c, const State& x);

}  // namespace reinit
