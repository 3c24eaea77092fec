// A decimated trajectory of one run, for plots: one row per kept step, the columns named by a
// single table of {name, getter} (trajectory.cpp).
#pragma once

#include <string>
#include <vector>

#include "core/engine/walker.h"
#include "core/physics/dynamics.h"

namespace reinit {

struct Trajectory {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  // empty table with this project's columns
  void reset();
  // one row: the walker's state at time t, the force terms of that state and the discrete
  // state; horizontal positions (x1, ankle x) count from the run's own start, x1 = 0
  void record(const Walker& w, double t, const Terms& tm, const Discrete& d);

  std::string to_csv() const;
  std::string to_json() const;
};

}  // namespace reinit
