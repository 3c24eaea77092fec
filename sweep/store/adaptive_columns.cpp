#include "sweep/store/adaptive_columns.h"

#include <memory>

#include "sweep/config/adaptive.h"
#include "sweep/config/refinement.h"
#include "sweep/sampling/binomial.h"
#include "sweep/store/shard_check.h"

namespace reinit {

namespace {

Refinement refinement_of(const Json& map) {
  return Refinement(map["shape"].get<std::vector<size_t>>(), map["config"]["adaptive"]["initial"].get<std::vector<size_t>>());
}

Json verify_json(double fraction, size_t checked, const std::vector<size_t>& wrong) {
  Json v = {{"fraction", fraction}, {"cells", checked}, {"wrong", wrong.size()}, {"wrong_cells", wrong}};
  if (checked == 0) {
    v["error_rate"] = nullptr;
    v["ci95"] = nullptr;
    return v;
  }
  const auto [lo, hi] = clopper_pearson(wrong.size(), checked);
  v["error_rate"] = static_cast<double>(wrong.size()) / static_cast<double>(checked);
  v["ci95"] = {lo, hi};
  return v;
}

}  // namespace

bool is_adaptive_map(const Json& map) {
  return map.is_object() && map.contains("config") && map["config"].is_object() && map["config"].contains("adaptive");
}

Json adaptive_summary(const Json& map) {
  const Refinement ref = refinement_of(map);
  const Json& res = map["results"];
  std::vector<size_t> per_level(static_cast<size_t>(ref.levels()) + 1, 0), wrong;
  size_t filled = 0, checked = 0;
  for (size_t c = 0; c < ref.cells(); ++c) {
    const Json& sim = res["simulated"][c];
    if (sim.is_null()) continue;  // another shard's cell
    const Json& vf = res["verified_fill"][c];
    if (!vf.is_null()) {
      ++checked;
      if (vf != res["outcome"][c]) wrong.push_back(c);
    }
    if (sim.get<bool>() && vf.is_null()) ++per_level[static_cast<size_t>(ref.level_of(c))];
    else ++filled;
  }
  size_t run = 0;
  for (size_t n : per_level) run += n;
  const Json& a = map["config"]["adaptive"];
  return Json{{"initial", a["initial"]},
              {"levels", ref.levels() + 1},
              {"simulated_per_level", per_level},
              {"simulated", run},
              {"filled", filled},
              {"cells", ref.cells()},
              {"verify", verify_json(a["verify"].get<double>(), checked, wrong)}};
}

void check_adaptive_columns(const Json& map, const std::string& name) {
  const size_t n = stored_cells(map).count;  // a compact shard map: its own cells
  for (const char* k : {"simulated", "verified_fill"})
    if (!map["results"].contains(k) || !map["results"][k].is_array() || map["results"][k].size() != n)
      throw ConfigError(name, std::string("results.") + k + ": missing or not an array of " + std::to_string(n) + " cells (an adaptive map's)");
  try {
    if (!map.contains("shape") || !map["shape"].is_array()) throw ConfigError("shape", "missing");
    std::vector<size_t> shape;
    for (const Json& v : map["shape"]) shape.push_back(v.is_number_unsigned() ? v.get<size_t>() : 0);
    adaptive_spec_from_json(map["config"]["adaptive"], shape);
  } catch (const ConfigError& e) {
    throw ConfigError(name, std::string("config.") + e.what());
  }
}

std::function<size_t(size_t)> shard_of_cell(const Json& map, int count) {
  const size_t n = static_cast<size_t>(count);
  if (!is_adaptive_map(map)) return [n](size_t i) { return i % n; };
  auto ref = std::make_shared<Refinement>(refinement_of(map));
  return [ref, n](size_t i) { return ref->box_of(i) % n; };
}

}  // namespace reinit
