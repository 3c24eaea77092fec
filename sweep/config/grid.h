// A sweep: a base scenario and N axes, each naming a numeric scenario field by path
// ("pushes[0].force", "phi_c_schedule.values[1]", "model.neural.gamma") and giving its values.
// A grid's cells are the Cartesian product of its dimensions in row-major order (the last
// varies fastest); an axis is one dimension, an axis group (paths + points) one for all its
// paths. A sampled sweep ("sample", sweep/sampling/sample.h) is a list of n cells, one dimension whose
// values each axis draws per cell.
#pragma once

#include <string>
#include <vector>

#include "core/io/config_io.h"
#include "core/model/scenario.h"
#include "sweep/config/cell_grid.h"
#include "sweep/config/field_path.h"
#include "sweep/sampling/sample.h"

namespace reinit {

struct Axis {
  std::string name;  // label (defaults to the path)
  std::string path;  // scenario field in canonical form, e.g. "pushes[0].force" (= field.text)
  FieldPath field;   // the same, parsed
  std::string unit;  // the field's
  // grid: its dimension's values (increasing; a group's in point order); sampled: one per cell
  std::vector<double> values;
  size_t dim = 0;    // the dimension its value index comes from (sampled: 0)
  int group = -1;    // the axis group it belongs to (-1: none)
};

struct SweepConfig {
  Scenario base;  // the base scenario, validated
  std::vector<Axis> axes;
  int horizon = 10;        // BSPs after the last push a run must survive to count as walking [1]
  bool early_exit = true;  // stop a walking cell once its gait is back at the snapshot
  Json echo;               // the whole sweep config as parsed (defaults filled)
  std::string hash;        // of echo: identifies the config in journals, shards and maps
  bool sampled = false;    // "sample" given: the cells are n independent draws
  SampleSpec sample;
  std::vector<size_t> dims;  // values per dimension (sampled: {n})

  Grid grid() const;
  size_t cells() const { return grid().cells(); }
  std::vector<size_t> shape() const { return dims; }
  std::vector<size_t> coords(size_t cell) const { return grid().coords(cell); }  // per dimension
  // every axis its own dimension, given by values or linspace (what adaptive maps and
  // critical searches need)
  bool plain_grid() const;
  double value(size_t axis, size_t cell) const;  // axis's value in this cell
  // the base with axes[which[n]] at their values in `cell` (schedule entries last: the list
  // grows with the scenario's phi_c_normal whatever the axis order); not validated
  Scenario scenario_at(const std::vector<int>& which, size_t cell) const;
  // the dimensions these axes take their values from, increasing, each once
  std::vector<int> dims_of(const std::vector<int>& which) const;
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
// once (a value given twice is an error naming the axis). keep (a probe of a grid): per axis
// entry the indices of the values (a group's: points) to make, in that order; the others are
// counted, not made (a sampled sweep makes all its cells).
SweepConfig sweep_from_json(const Json& j, const std::vector<std::vector<size_t>>* keep = nullptr);
// the dimensions' sizes, from the document alone (no value made beyond what the file lists)
std::vector<size_t> sweep_shape(const Json& j);


}  // namespace reinit
