#include "sweep/boundary/adaptive_map.h"

#include "sweep/store/shard_check.h"

namespace reinit {

Json adaptive_map_to_json(const AdaptiveSweep& s, const AdaptiveRun& r) {
  Json j = map_to_json(s.cfg, r.sweep.map);
  Json& res = j["results"];
  Json simulated = Json::array(), verified = Json::array();
  for (size_t c = 0; c < r.state.size(); ++c) {
    const bool mine = r.state[c] != CellState::open;
    const bool ran = r.state[c] == CellState::run || r.verified[c];
    simulated.push_back(mine ? Json(ran) : Json(nullptr));
    verified.push_back(r.verified[c] ? Json(outcome_class_name(r.fill[c])) : Json(nullptr));
    if (mine && !ran)  // a filled cell has its outcome only
      for (auto& [key, col] : res.items())
        if (key != "outcome") col[c] = nullptr;
  }
  res["simulated"] = std::move(simulated);
  res["verified_fill"] = std::move(verified);
  j["cell_checksums"] = cell_checksums(res, r.state.size());  // of the columns as written
  j["adaptive"] = adaptive_summary(j);
  return j;
}

}  // namespace reinit
