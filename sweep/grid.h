// A sweep: a base scenario and N axes, each naming a numeric scenario field by path
// ("pushes[0].force", "phi_c_schedule.values[1]", "model.neural.gamma") and giving its values.
// Cells are the Cartesian product in row-major order (the last axis varies fastest).
#pragma once

#include <string>
#include <vector>

#include "core/config_io.h"
#include "core/scenario.h"
#include "sweep/cell_grid.h"
#include "sweep/field_path.h"

namespace reinit {

struct Axis {
  std::string name;  // label (defaults to the path)
  std::string path;  // scenario field in canonical form, e.g. "pushes[0].force" (= field.text)
  FieldPath field;   // the same, parsed
  std::string unit;  // the field's
  std::vector<double> values;
};

struct SweepConfig {
  Scenario base;  // the base scenario, validated
  std::vector<Axis> axes;
  int horizon = 10;        // BSPs after the last push a run must survive to count as walking [1]
  bool early_exit = true;  // stop a walking cell once its gait is back at the snapshot
  Json echo;               // the whole sweep config as parsed (defaults filled)
  std::string hash;        // of echo: identifies the config in journals, shards and maps

  Grid grid() const;
  size_t cells() const { return grid().cells(); }
  std::vector<size_t> shape() const { return grid().shape; }
  std::vector<size_t> coords(size_t cell) const { return grid().coords(cell); }
  // the base with axes[which[n]] at its value at[n] (schedule entries last: the list grows
  // with the scenario's phi_c_normal whatever the axis order); not validated
  Scenario scenario_at(const std::vector<int>& which, const std::vector<size_t>& at) const;
  // the scenario of one cell, validated (ConfigError names the cell, its axis values and the
  // field), and as JSON (what `reinit simulate` would replay; not validated)
  Scenario cell_scenario(size_t cell) const;
  Json cell_json(size_t cell) const;
  // axes that change the snapshot (model, dt, initial, snapshot fields)
  std::vector<int> snapshot_axes() const;

 private:
  Scenario cell_fields(size_t cell) const;
};

// parse, validate every axis value against the field it sets, and hash; ConfigError names
// the field ("axes[1].linspace.count"). An axis's values are sorted in increasing order, each
// once (a value given twice is an error naming the axis). keep (a probe of the sweep, e.g. for
// --dry-run): per axis the indices of the values to make, in that order; the others are
// counted, not made.
SweepConfig sweep_from_json(const Json& j, const std::vector<std::vector<size_t>>* keep = nullptr);
// the axes' sizes, from the document alone (no value made beyond what the file lists)
std::vector<size_t> sweep_shape(const Json& j);

std::string fnv1a_hex(const std::string& text);

}  // namespace reinit
