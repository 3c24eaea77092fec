// A sweep: a base scenario and N axes, each naming a numeric scenario field by path
// ("pushes[0].force", "phi_c_schedule.values[1]", "model.neural.gamma") and giving its values.
// Cells are the Cartesian product in row-major order (the last axis varies fastest).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/config_io.h"
#include "core/scenario.h"

namespace reinit {

struct Axis {
  std::string name;  // label (defaults to the path)
  std::string path;  // scenario field, e.g. "pushes[0].force"
  std::string unit;  // from the field list
  std::vector<double> values;
};

struct SweepConfig {
  Json base;   // the base scenario with every default filled in
  std::vector<Axis> axes;
  int horizon = 10;        // BSPs after the last push a run must survive to count as walking [1]
  bool early_exit = true;  // stop a walking cell once its gait is back at the snapshot
  Json echo;               // the whole sweep config as parsed (defaults filled)
  std::string hash;        // of echo: identifies the config in journals, shards and maps

  size_t cells() const;
  std::vector<size_t> shape() const;
  std::vector<size_t> coords(size_t cell) const;  // per-axis value index of a cell
  // the scenario of one cell, as JSON (what `reinit simulate` would replay) and parsed
  Json cell_json(size_t cell) const;
  Scenario cell_scenario(size_t cell) const;
  // axes that change the snapshot (model, dt, initial, snapshot fields)
  std::vector<int> snapshot_axes() const;
};

// parse, validate every axis value against the field it sets, and hash; ConfigError names
// the field ("axes[1].linspace.count")
SweepConfig sweep_from_json(const Json& j);

// set a numeric field by path in a scenario document; phi_c_schedule.values grows with
// phi_c_normal entries as needed (unscheduled steps use phi_c_normal anyway)
void set_path(Json& doc, const std::string& path, double value, const std::string& where);
bool path_is_number(const Json& doc, const std::string& path);

std::string fnv1a_hex(const std::string& text);

}  // namespace reinit
