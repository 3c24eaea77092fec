#include "sweep/store/shard_check.h"

#include "sweep/config/grid.h"
#include "sweep/sampling/sample.h"
#include "sweep/store/cell_check.h"
#include "sweep/store/survival_map.h"

namespace reinit {

namespace {

std::string checksum_of(const Json& results, size_t i) {
  Json row = Json::array({i});
  for (auto it = results.begin(); it != results.end(); ++it) row.push_back(it.value()[i]);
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

// a cell of an adaptive map filled from its face's corners (results.simulated false)
bool filled_cell(const Json& res, size_t i) {
  return res.contains("simulated") && res["simulated"].is_array() && i < res["simulated"].size() &&
         res["simulated"][i] == Json(false);
}

// a filled cell holds its outcome (a class name, checked with the map) and nothing else
void check_filled_cell(const Json& res, size_t i, const std::string& nm, const std::string& cell) {
  for (auto it = res.begin(); it != res.end(); ++it)
    if (it.key() != "outcome" && it.key() != "simulated" && !it.value()[i].is_null())
      throw ConfigError(nm, cell + "results." + it.key() + ": a value in a filled cell (a filled cell has its outcome only)");
}

}  // namespace

Json cell_checksums(const Json& results, size_t cells) {
  Json out = Json::array();
  for (size_t i = 0; i < cells; ++i)
    out.push_back(results["outcome"][i].is_null() ? Json(nullptr) : Json(checksum_of(results, i)));
  return out;
}

void check_shard_content(const Json& j, const std::string& nm, int index,
                         const std::function<size_t(size_t)>& shard_of) {
  check_config(j, nm);
  const size_t n = j["cells"].get<size_t>();
  const Json& res = j["results"];
  if (!j.contains("cell_checksums") || !j["cell_checksums"].is_array() || j["cell_checksums"].size() != n)
    throw ConfigError(nm, "cell_checksums: missing or not an array of " + std::to_string(n) + " cells");
  for (size_t i = 0; i < n; ++i) {
    const std::string cell = "cell " + std::to_string(i) + ": ";
    if (shard_of(i) != static_cast<size_t>(index)) {
      if (!res["outcome"][i].is_null()) throw ConfigError(nm, cell + "a result in another shard's cell (the map was edited)");
      continue;
    }
    if (res["outcome"][i].is_null()) continue;  // not run: merge names it
    if (j["cell_checksums"][i] != Json(checksum_of(res, i)))
      throw ConfigError(nm, cell + "checksum mismatch (the cell was edited or damaged)");
    if (filled_cell(res, i)) {
      check_filled_cell(res, i, nm, cell);
      continue;
    }
    CellResult c;
    std::string problem = cell_from_map(res, i, c);
    if (problem.empty()) problem = cell_value_problem(c);
    if (!problem.empty()) throw ConfigError(nm, cell + problem);
  }
}

}  // namespace reinit
