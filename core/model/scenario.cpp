#include "core/model/scenario.h"

#include <string>

#include "core/io/config_io.h"
#include "core/io/error.h"
#include "core/model/model.h"

namespace reinit {

namespace {

void validate_onset(const Scenario& s, const Onset& o, const std::string& owner) {
  const std::string at = owner + ".onset.phase";
  if (o.phase > 0 && o.after == OnsetRef::time)
    throw ConfigError(at, "value " + format_number(o.phase) + ": a phase is counted after a BSP, not with after \"time\"");
  if (o.phase > 0 && s.start != StartKind::snapshot)
    throw ConfigError(at, "value " + format_number(o.phase) +
                              ": a phase needs the steady gait's step period, so start \"snapshot\"");
}

void validate_perturbation(const Scenario& s, size_t i) {
  const Perturbation& p = s.perturb[i];
  const std::string at = "perturb[" + std::to_string(i) + "]";
  validate_onset(s, p.onset, at);
  if (p.size != 0.0 && scaled_unit(p.direction, p.scale).isZero(0.0))
    throw ConfigError(at + ".size", "value " + format_number(p.size) +
                                        " needs a direction: every " + at + ".direction coordinate is 0");
}

}  // namespace

State perturbation_jump(const Perturbation& p) {
  State e = p.size * scaled_unit(p.direction, p.scale);
  for (int i = 0; i < kStateSize; ++i) e[i] += p.delta.v[i];
  return e;
}

std::string snapshot_file_checksum(const Json& doc) { return fnv1a_hex(doc.dump()); }

void pin_snapshot_file(Scenario& s, const std::string& where) {
  if (s.snapshot.file.empty() || !s.snapshot.file_checksum.empty()) return;  // a pin: checked where the file is read
  Json doc;
  try {
    doc = read_json_file(s.snapshot.file);
  } catch (const ConfigError& e) {
    throw ConfigError(where + "snapshot.file", "'" + s.snapshot.file + "' cannot be read: " + e.what());
  }
  s.snapshot.file_checksum = snapshot_file_checksum(doc);
}

void validate(const Scenario& s) {
  // step counts must fit the integration's counters
  if (s.stop.duration / s.dt > 4e12)
    throw ConfigError("stop.duration", "value " + format_number(s.stop.duration) + " is more than 4e12 steps of dt = " +
                                           format_number(s.dt));
  if (s.snapshot.min_strides > s.snapshot.max_strides)
    throw ConfigError("snapshot.min_strides", "value " + std::to_string(s.snapshot.min_strides) +
                                                  " exceeds snapshot.max_strides (" +
                                                  std::to_string(s.snapshot.max_strides) + ")");
  const auto& ph = s.phi_c_schedule;
  if (ph.reference == ScheduleRef::push && !ph.values.empty() &&
      ph.push >= static_cast<int>(s.pushes.size()))
    throw ConfigError("phi_c_schedule.push",
                      "value " + std::to_string(ph.push) + " names no push (scenario has " +
                          std::to_string(s.pushes.size()) + ")");
  for (size_t i = 0; i < s.pushes.size(); ++i) validate_onset(s, s.pushes[i].onset, "pushes[" + std::to_string(i) + "]");
  for (size_t i = 0; i < s.perturb.size(); ++i) validate_perturbation(s, i);
  for (size_t i = 0; i < s.pushes.size(); ++i)
    if (s.pushes[i].duration < s.dt)
      throw ConfigError("pushes[" + std::to_string(i) + "].duration",
                        "value " + format_number(s.pushes[i].duration) + " is shorter than dt (" +
                            format_number(s.dt) + ")");
  validate_push_process(s.push_process, s.dt, s.start == StartKind::snapshot);
  validate_phi_policy(s.phi_c_policy, !s.phi_c_schedule.values.empty(), s.start == StartKind::snapshot);
  make_model(s.model);  // weights name known neurons
}

}  // namespace reinit
