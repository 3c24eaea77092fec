#include "sweep/store/cell_check.h"

#include <cmath>
#include <utility>

#include "core/io/config_io.h"

namespace reinit {

std::string cell_value_problem(const CellResult& c) {
  const auto bad = [](const char* what, double v) { return std::string(what) + " " + format_number(v); };
  if (c.bsps_survived < 0) return bad("bsps_survived", c.bsps_survived);
  if (c.steps_to_recover < -1) return bad("steps_to_recover", c.steps_to_recover);
  const double t = c.time_to_fall;
  if (!std::isnan(t) && !(t >= 0 && t <= 1e6)) return bad("time_to_fall", t) + " outside [0, 1e6] s";
  for (const auto& [name, v] : {std::pair<const char*, double>{"distance", c.distance}, {"min_hip_height", c.min_hip_height}})
    if (!std::isnan(v) && !(std::fabs(v) <= kMaxCellLength))
      return bad(name, v) + " beyond " + format_number(kMaxCellLength) + " m";
  const bool fell = c.outcome == CellOutcome::fell_forward || c.outcome == CellOutcome::fell_backward ||
                    c.outcome == CellOutcome::diverged;
  if (!fell && !std::isnan(t)) return std::string("a time_to_fall on a ") + outcome_class_name(c.outcome) + " cell";
  if (c.outcome == CellOutcome::no_gait && (!std::isnan(c.distance) || c.bsps_survived != 0))
    return "a no_gait cell with a run's values";
  if ((c.outcome == CellOutcome::no_gait) != (c.no_gait_reason != NoGaitReason::none))
    return std::string("a no_gait reason on a ") + outcome_class_name(c.outcome) + " cell, or none on a no_gait cell";
  return "";
}

}  // namespace reinit
