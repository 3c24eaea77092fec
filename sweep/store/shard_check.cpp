#include "sweep/store/shard_check.h"

#include "sweep/config/grid.h"
#include "sweep/sampling/sample.h"
#include "sweep/store/cell_check.h"
#include "sweep/store/survival_map.h"

namespace reinit {

namespace {

// of cell `cell`, stored at entry k
std::string checksum_of(const Json& results, size_t k, size_t cell) {
  Json row = Json::array({cell});
  for (auto it = results.begin(); it != results.end(); ++it) row.push_back(it.value()[k]);
  return fnv1a_hex(row.dump());
}

// config_hash names the config; axes, shape and cells follow from it
void check_config(const Json& j, const std::string& nm) {
  const auto need = [&](bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw ConfigError(nm, field + ": " + what);
  };
  need(j.contains("config") && j["config"].is_object(), "config", "missing");
  const Json& cfg = j["config"];
  need(fnv1a_hex(cfg.dump()) == j["config_hash"].get<std::string>(), "config",
       "does not match config_hash " + j["config_hash"].get<std::string>() + " (the map was edited)");
  need(cfg.contains("axes") && cfg["axes"].is_array() && !cfg["axes"].empty(), "config.axes", "missing or empty");
  const bool sampled = cfg.contains("sample");
  need(j.contains("sample") == sampled && (!sampled || j["sample"] == cfg["sample"]), "sample", "differs from config.sample (the map was edited)");
  Json axes;
  try {
    axes = map_axes_of(cfg);  // a sample's values drawn again from its config
  } catch (const std::exception& e) {
    need(false, "config.axes", std::string("not a sweep's axes (") + e.what() + ")");
  }
  need(j.contains("axes") && j["axes"] == axes, "axes",
       sampled ? "differ from the values config.sample and config.axes draw (the map was edited)" : "differ from config.axes (the map was edited)");
  const MapLayout lay = map_layout(axes, sampled, nm);
  const Json shape = lay.shape;
  need(j.contains("shape") && j["shape"] == shape, "shape", "is not the axes' sizes " + shape.dump());
  need(j["cells"] == Json(lay.cells()), "cells", "is not the product of the axes' sizes (" + std::to_string(lay.cells()) + ")");
}

// entry k of an adaptive map, a cell filled from its face's corners (results.simulated false)
bool filled_cell(const Json& res, size_t k) {
  return res.contains("simulated") && res["simulated"].is_array() && k < res["simulated"].size() &&
         res["simulated"][k] == Json(false);
}

// a filled cell (entry k) holds its outcome (a class name, checked with the map) and nothing else
void check_filled_cell(const Json& res, size_t k, const std::string& nm, const std::string& cell) {
  for (auto it = res.begin(); it != res.end(); ++it)
    if (it.key() != "outcome" && it.key() != "simulated" && !it.value()[k].is_null())
      throw ConfigError(nm, cell + "results." + it.key() + ": a value in a filled cell (a filled cell has its outcome only)");
}

}  // namespace

StoredCells stored_cells(const Json& map) {
  StoredCells s;
  if (map.contains("cell_index")) {
    s.index = &map["cell_index"];
    s.count = s.index->size();
  } else {
    s.count = map["cells"].get<size_t>();
  }
  return s;
}

void check_cell_index(const Json& map, size_t cells, const std::string& nm) {
  if (!map.contains("cell_index")) return;
  const Json& idx = map["cell_index"];
  if (!idx.is_array()) throw ConfigError(nm, "cell_index: not an array of cell indices");
  for (size_t k = 0; k < idx.size(); ++k) {
    const Json& v = idx[k];
    const std::string at = "cell_index[" + std::to_string(k) + "]: ";
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<size_t>() >= cells)
      throw ConfigError(nm, at + v.dump() + " is not a cell of the map (0 to " + std::to_string(cells - 1) + ")");
    if (k > 0 && v.get<size_t>() <= idx[k - 1].get<size_t>())
      throw ConfigError(nm, at + v.dump() + " does not follow " + idx[k - 1].dump() + " (cells are listed once, ascending)");
  }
}

Json cell_checksums(const Json& results, size_t entries, const Json* index) {
  Json out = Json::array();
  for (size_t k = 0; k < entries; ++k) {
    const size_t cell = index ? (*index)[k].get<size_t>() : k;
    out.push_back(results["outcome"][k].is_null() ? Json(nullptr) : Json(checksum_of(results, k, cell)));
  }
  return out;
}

void check_shard_content(const Json& j, const std::string& nm, int index,
                         const std::function<size_t(size_t)>& shard_of) {
  check_config(j, nm);
  check_shard_cells(j, nm, index, shard_of);
}

void check_shard_config(const Json& j, const std::string& nm) { check_config(j, nm); }

void check_shard_cells(const Json& j, const std::string& nm, int index, const std::function<size_t(size_t)>& shard_of) {
  const StoredCells stored = stored_cells(j);
  const Json& res = j["results"];
  if (!j.contains("cell_checksums") || !j["cell_checksums"].is_array() || j["cell_checksums"].size() != stored.count)
    throw ConfigError(nm, "cell_checksums: missing or not an array of " + std::to_string(stored.count) + " cells");
  for (size_t k = 0; k < stored.count; ++k) {
    const size_t i = stored.cell(k);
    const std::string cell = "cell " + std::to_string(i) + ": ";
    if (shard_of(i) != static_cast<size_t>(index)) {
      if (stored.index) throw ConfigError(nm, cell + "listed in cell_index but another shard's cell (the map was edited)");
      if (!res["outcome"][k].is_null()) throw ConfigError(nm, cell + "a result in another shard's cell (the map was edited)");
      continue;
    }
    if (res["outcome"][k].is_null()) continue;  // not run: merge names it
    if (j["cell_checksums"][k] != Json(checksum_of(res, k, i)))
      throw ConfigError(nm, cell + "checksum mismatch (the cell was edited or damaged)");
    if (filled_cell(res, k)) {
      check_filled_cell(res, k, nm, cell);
      continue;
    }
    CellResult c;
    std::string problem = cell_from_map(res, k, c);
    if (problem.empty()) problem = cell_value_problem(c);
    if (!problem.empty()) throw ConfigError(nm, cell + problem);
  }
}

}  // namespace reinit
