#include "sweep/random/policy_fit.h"

#include <cmath>
#include <regex>

#include "core/engine/report.h"
#include "core/model/push_process.h"

namespace reinit {

namespace {

struct MapAxes {
  int force = -1, phi = -1, phase = -1;
  int push = 0;  // which push the force axis belongs to
};

MapAxes find_axes(const Json& map, const std::string& name) {
  MapAxes a;
  if (!map.contains("axes") || !map["axes"].is_array()) throw ConfigError(name, "axes: missing (not a survival map)");
  const std::regex force(R"(pushes\[(\d+)\]\.force)"), phase(R"(pushes\[(\d+)\]\.onset\.phase)");
  for (size_t i = 0; i < map["axes"].size(); ++i) {
    const std::string path = map["axes"][i].at("path").get<std::string>();
    std::smatch m;
    const int k = static_cast<int>(i);
    if (std::regex_match(path, m, force)) {
      a.force = k, a.push = std::stoi(m[1]);
    } else if (path == "phi_c_schedule.values[0]") {
      a.phi = k;
    } else if (std::regex_match(path, m, phase)) {
      a.phase = k;
    } else if (map["axes"][i].at("values").size() > 1) {
      throw ConfigError(name, "axes[" + std::to_string(i) + "] (" + path +
                                  "): a policy is fitted over push force, phi_c_schedule.values[0] and the onset phase only");
    }
  }
  if (a.force < 0) throw ConfigError(name, "axes: no pushes[i].force axis");
  if (a.phi < 0) throw ConfigError(name, "axes: no phi_c_schedule.values[0] axis");
  return a;
}

std::vector<double> values(const Json& map, int axis) {
  return axis < 0 ? std::vector<double>{} : map["axes"][static_cast<size_t>(axis)]["values"].get<std::vector<double>>();
}

}  // namespace

bool longest_run(const std::vector<bool>& walks, size_t& first, size_t& last) {
  size_t best = 0;
  for (size_t i = 0; i < walks.size();) {
    if (!walks[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < walks.size() && walks[j + 1]) ++j;
    if (j - i + 1 > best) best = j - i + 1, first = i, last = j;
    i = j + 1;
  }
  return best > 0;
}

Json fit_table_policy(const Json& map, const std::string& name) {
  if (map.is_object() && map.contains("cell_index"))
    throw ConfigError(name, "cell_index: a shard map holds one shard's cells; merge the shards first (reinit merge)");
  const MapAxes ax = find_axes(map, name);
  if (!map.contains("config") || !map["config"].contains("base")) throw ConfigError(name, "config.base: missing");
  const Scenario base = scenario_from_json(map["config"]["base"], "config.base");
  const Push& push = base.pushes.at(static_cast<size_t>(ax.push));
  if (ax.phase >= 0 && push.onset.delay != 0)
    throw ConfigError(name, "config.base.pushes[" + std::to_string(ax.push) +
                                "].onset.delay: a phase axis with a delay too; the table's phase is the onset after the BSP");
  const std::vector<double> F = values(map, ax.force), phi = values(map, ax.phi), ph = values(map, ax.phase);
  const Json& out = map.at("results").at("outcome");
  const Json& shape = map.at("shape");
  std::vector<size_t> stride(shape.size(), 1);
  for (size_t i = shape.size() - 1; i-- > 0;) stride[i] = stride[i + 1] * shape[i + 1].get<size_t>();
  Json impulse = Json::array(), table = Json::array();
  const long len = std::max(1L, std::lround(push.duration / base.dt));
  for (size_t i = 0; i < F.size(); ++i) {
    impulse.push_back(push_impulse(push.shape, F[i], len, base.dt));
    Json row = Json::array();
    for (size_t j = 0; j < std::max<size_t>(1, ph.size()); ++j) {
      std::vector<bool> walks;
      for (size_t k = 0; k < phi.size(); ++k) {
        const size_t cell = i * stride[static_cast<size_t>(ax.force)] + k * stride[static_cast<size_t>(ax.phi)] +
                            (ax.phase >= 0 ? j * stride[static_cast<size_t>(ax.phase)] : 0);
        walks.push_back(out.at(cell).is_string() && out[cell] == "walking");
      }
      size_t a = 0, b = 0;
      row.push_back(longest_run(walks, a, b) ? 0.5 * (phi[a] + phi[b]) : base.model.posture.phi_c_normal);
    }
    table.push_back(row);
  }
  Json p{{"type", "table"}, {"impulse", impulse}};
  if (ax.phase >= 0) p["phase"] = ph;
  p["phi_c"] = ax.phase >= 0 ? table : [&] {
    Json flat = Json::array();
    for (const Json& r : table) flat.push_back(r[0]);
    return flat;
  }();
  return p;
}

}  // namespace reinit
