#include "core/engine/report.h"

#include "core/engine/version.h"

namespace reinit {

const char* version() { return REINIT_VERSION; }
const char* git_commit() { return REINIT_GIT_COMMIT; }

namespace {

// fields that once let a config choose where a file is written: refused by name, with the way
// to do it now
void refuse_output_paths(const Json& j, const std::string& path) {
  if (!j.is_object() || !j.contains("output") || !j["output"].is_object()) return;
  const std::string at = path.empty() ? "output." : path + ".output.";
  for (const char* key : {"trajectory", "format"})
    if (j["output"].contains(key))
      throw ConfigError(at + key, "a config does not choose where files are written: give the trajectory's path "
                                  "(.csv or .json) on the command line, reinit simulate -t FILE");
}

}  // namespace

Scenario scenario_from_json(const Json& j, const std::string& path) {
  refuse_output_paths(j, path);
  Json k = j;  // short forms: a number for a distribution, phi_c rows
  try {
    normalise_push_process(k);
    normalise_phi_policy(k);
  } catch (const ConfigError& e) {
    throw ConfigError(path.empty() ? e.path() : path + "." + e.path(), e.message());
  }
  Scenario s = from_json<Scenario>(k, path);
  try {
    validate(s);
    pin_snapshot_file(s);
  } catch (const ConfigError& e) {
    if (path.empty()) throw;
    throw ConfigError(e.path().empty() ? path : path + "." + e.path(), e.message());
  }
  return s;
}

Json num_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json result_to_json(const RunResult& r, bool with_bsps) {
  Json j;
  j["outcome"] = outcome_name(r.outcome);
  j["t_end"] = r.t_end;
  j["fall_time"] = num_or_null(r.fall_time);
  j["fall_step"] = r.fall_step >= 0 ? Json(r.fall_step) : Json(nullptr);
  j["steps"] = r.n_bsps;  // BSPs
  j["bsps_after_push"] = r.bsps_after_push;
  j["distance"] = num_or_null(r.distance);
  j["mean_speed"] = num_or_null(r.mean_speed);
  j["min_hip_height"] = num_or_null(r.min_hip_height);
  j["step_period"] = num_or_null(r.step_period);
  j["step_length"] = num_or_null(r.step_length);
  j["knee_at_bsp"] = num_or_null(r.knee_at_bsp);
  j["peak_torque_per_weight"] = {{"hip", r.peak_torque.hip}, {"knee", r.peak_torque.knee},
                                 {"ankle", r.peak_torque.ankle}};
  j["peak_torque_stance_per_weight"] = {{"hip", r.peak_torque_stance.hip},
                                        {"knee", r.peak_torque_stance.knee},
                                        {"ankle", r.peak_torque_stance.ankle}};
  j["steps_to_recover"] = r.steps_to_recover >= 0 ? Json(r.steps_to_recover) : Json(nullptr);
  j["last_section_distance"] = num_or_null(r.last_section_distance);
  j["section_distances"] = r.section_distances;
  j["first_push_time"] = num_or_null(r.first_push_time);
  j["last_push_end"] = num_or_null(r.last_push_end);
  j["stopped_early"] = r.stopped_early;
  j["rk4_steps"] = r.rk4_steps;
  if (with_bsps) {
    Json b = Json::array();
    for (const BspRecord& e : r.bsps)
      b.push_back({{"index", e.index},
                   {"leg", e.leg == kLeft ? "left" : "right"},
                   {"t2", e.t},
                   {"phi2", e.phi},
                   {"t1", num_or_null(e.t1)},
                   {"phi1", num_or_null(e.phi1)},
                   {"hip_speed", e.hip_speed},
                   {"step_length", num_or_null(e.step_length)},
                   {"phi_c", e.phi_c}});
    j["bsps"] = std::move(b);
  }
  return j;
}

}  // namespace reinit
