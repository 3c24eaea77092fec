#include "core/engine/snapshot_io.h"

#include <cmath>
#include <vector>

#include "core/engine/report.h"
#include "core/io/error.h"

namespace reinit {

namespace {

constexpr const char* kField = "snapshot.file";

State state_from(const Json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != static_cast<size_t>(kStateSize))
    throw ConfigError(kField, std::string("'") + key + "' is not a state of " + std::to_string(kStateSize) + " numbers");
  State x;
  for (int i = 0; i < kStateSize; ++i) {
    const Json& e = j[key][static_cast<size_t>(i)];
    if (!e.is_number()) throw ConfigError(kField, std::string("'") + key + "[" + std::to_string(i) + "]' is not a number");
    x[i] = e.get<double>();
  }
  return x;
}

// a number, or NaN for null (JSON has no NaN)
double num_at(const Json& j, const char* key, size_t i) {
  const Json& e = j.at(key).at(i);
  if (e.is_null()) return NAN;
  if (!e.is_number()) throw ConfigError(kField, std::string("'") + key + "' holds a non-number");
  return e.get<double>();
}

// the first path at which two JSON documents differ ("" if none)
std::string first_difference(const Json& a, const Json& b, const std::string& path) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) return path + "." + it.key();
      const std::string d = first_difference(it.value(), b[it.key()], path + "." + it.key());
      if (!d.empty()) return d;
    }
    return a.size() == b.size() ? "" : path;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string d = first_difference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : path;
}

}  // namespace

Json snapshot_to_json(const Snapshot& s, const ModelParams& model) {
  Json j;
  j["converged"] = s.converged;
  j["strides"] = s.strides;
  j["residual"] = num_or_null(s.residual);
  j["period"] = num_or_null(s.period);
  j["time"] = s.time;
  j["dt"] = s.dt;
  j["state"] = std::vector<double>(s.x.data(), s.x.data() + kStateSize);
  j["section"] = std::vector<double>(s.section.data(), s.section.data() + kStateSize);
  j["contact"] = {s.disc.contact[0], s.disc.contact[1]};
  j["anchor"] = {s.disc.anchor[0], s.disc.anchor[1]};
  j["phi_c"] = s.disc.phi_c;
  j["last_touchdown"] = {num_or_null(s.last_touchdown[0]), num_or_null(s.last_touchdown[1])};
  j["pending_t1"] = {num_or_null(s.pending_t1[0]), num_or_null(s.pending_t1[1])};
  j["pending_phi1"] = {num_or_null(s.pending_phi1[0]), num_or_null(s.pending_phi1[1])};
  j["model"] = to_json(model);
  return j;
}

Snapshot snapshot_from_json(const Json& j, double dt) {
  Snapshot s;
  s.x = state_from(j, "state");
  s.section = state_from(j, "section");
  for (size_t leg = 0; leg < 2; ++leg) {
    s.disc.contact[leg] = j.at("contact").at(leg).get<bool>();
    s.disc.anchor[leg] = num_at(j, "anchor", leg);
    s.last_touchdown[leg] = num_at(j, "last_touchdown", leg);
    s.pending_t1[leg] = num_at(j, "pending_t1", leg);
    s.pending_phi1[leg] = num_at(j, "pending_phi1", leg);
  }
  s.disc.phi_c = j.at("phi_c").get<double>();
  s.dt = dt;
  s.strides = j.at("strides").get<int>();
  s.residual = j.at("residual").is_null() ? NAN : j["residual"].get<double>();
  s.period = j.at("period").get<double>();
  s.time = j.at("time").get<double>();
  s.converged = true;
  return s;
}

Snapshot load_snapshot_file(const std::string& path, const Model& m, double dt, const std::string& checksum) {
  const Json doc = read_json_file(path);
  if (!checksum.empty() && snapshot_file_checksum(doc) != checksum)
    throw ConfigError("snapshot.file_checksum", "'" + path + "' has checksum " + snapshot_file_checksum(doc) + ", not " + checksum +
                                                    ": the file changed after the config was read");
  if (!doc.is_object() || !doc.contains("snapshot") || !doc["snapshot"].is_object())
    throw ConfigError(kField, "'" + path + "' is not a snapshot file (no \"snapshot\" object; write one with reinit snapshot -o)");
  const Json& j = doc["snapshot"];
  try {
    if (!j.contains("model")) throw ConfigError(kField, "'" + path + "' names no model (written by an older reinit)");
    const std::string diff = first_difference(to_json(m.params), j["model"], "model");
    if (!diff.empty())
      throw ConfigError(kField, "'" + path + "' was made with another model: " + diff + " differs");
    if (!j.at("dt").is_number() || j["dt"].get<double>() != dt)
      throw ConfigError(kField, "'" + path + "' was made with dt = " + j["dt"].dump() + ", the scenario has dt = " +
                                    format_number(dt));
    if (!j.at("converged").is_boolean() || !j["converged"].get<bool>())
      throw ConfigError(kField, "'" + path + "' holds a snapshot that did not converge");
    return snapshot_from_json(j, dt);
  } catch (const Json::exception& e) {
    throw ConfigError(kField, "'" + path + "' is not a complete snapshot file: " + e.what());
  }
}

}  // namespace reinit
