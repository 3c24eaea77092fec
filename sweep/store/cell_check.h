// What a finished cell read back from a journal or a shard map may hold: the values a run can
// give. Anything else (a negative time, a distance no walker covers, a fall time on a walking
// cell) is refused by the reader with the reason this gives.
#pragma once

#include <string>

#include "sweep/store/survival_map.h"

namespace reinit {

// the bound on |distance| and |min_hip_height|: fall.max_speed's and stop.duration's
// largest values (1e6 m/s, 1e6 s) [m]
constexpr double kMaxCellLength = 1e12;

// "" when a run can give these values, else why not
std::string cell_value_problem(const CellResult& c);

}  // namespace reinit
