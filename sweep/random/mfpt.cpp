#include "sweep/random/mfpt.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <omp.h>
#include <sys/file.h>
#include <unistd.h>

#include "core/engine/report.h"
#include "core/engine/snapshot.h"
#include "core/model/model.h"
#include "sweep/config/grid.h"
#include "sweep/run/batch.h"
#include "sweep/run/snapshot_set.h"
#include "sweep/store/journal.h"

namespace reinit {

namespace {

int take_count(Json& j, const char* key, long long lo, long long hi, bool required, int fallback) {
  if (!j.contains(key)) {
    if (required) throw ConfigError(key, "missing (an mfpt config gives \"realisations\": R and \"seed\": S)");
    return fallback;
  }
  long long v = 0;
  if (!integer_in(j[key], lo, hi, v))
    throw ConfigError(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j[key].dump());
  j.erase(key);
  return static_cast<int>(v);
}

}  // namespace

MfptConfig mfpt_from_json(const Json& doc) {
  if (!doc.is_object()) throw ConfigError("(top level)", "expected an object, got " + json_type_name(doc));
  Json j = doc;
  MfptConfig c;
  c.realisations = take_count(j, "realisations", 1, 100000000, true, 0);
  c.seed = take_count(j, "seed", 0, 2147483647, false, 0);
  if (!j.contains("push_process")) throw ConfigError("push_process", "missing: reinit mfpt runs a scenario with a push process");
  for (const char* k : {"seed", "realisation"})
    if (j["push_process"].is_object() && j["push_process"].contains(k))
      throw ConfigError(std::string("push_process.") + k,
                        "set by reinit mfpt (from the top-level \"seed\" and the realisation index): remove it");
  c.sc = scenario_from_json(j);
  if (!c.sc.push_process.active())
    throw ConfigError("push_process.probability", "value 0: reinit mfpt needs pushes (probability > 0)");
  if (c.sc.start != StartKind::snapshot) throw ConfigError("start", "reinit mfpt starts every realisation from the steady gait");
  c.sc.push_process.seed = c.seed;
  c.echo = Json{{"scenario", to_json(c.sc)}, {"realisations", c.realisations}, {"seed", c.seed}};
  c.hash = fnv1a_hex(c.echo.dump());
  return c;
}

Scenario realisation_scenario(const MfptConfig& cfg, int i) {
  Scenario s = cfg.sc;
  s.push_process.realisation = i;
  return s;
}

MfptRecord mfpt_record(int index, const RunResult& r) {
  MfptRecord m;
  m.done = true;
  m.index = index;
  m.outcome = r.outcome;
  m.steps = r.outcome == Outcome::walking ? r.n_bsps : r.fall_step + 1;
  m.seconds = r.outcome == Outcome::walking ? r.t_end : r.fall_time;
  m.pushes = r.process_pushes;
  const size_t walked = static_cast<size_t>(std::max(0, r.outcome == Outcome::walking ? r.n_bsps : r.fall_step));
  for (size_t k = 0; k < std::min(walked, r.bsps.size()); ++k) m.phi_c.push_back(r.bsps[k].phi_c);
  return m;
}

Json record_to_json(const MfptRecord& r) {
  Json pushes = Json::array();
  for (const ProcessPush& p : r.pushes)
    pushes.push_back(Json{{"bsp", p.bsp}, {"onset", p.onset}, {"force", std::fabs(p.force)}, {"duration", p.duration},
                          {"direction", p.force < 0 ? "forward" : "backward"}});
  return Json{{"index", r.index}, {"steps", r.steps}, {"seconds", r.seconds}, {"outcome", outcome_name(r.outcome)},
              {"censored", r.censored()}, {"pushes", pushes}, {"phi_c", r.phi_c}};
}

std::string record_problem(const MfptRecord& r, const MfptConfig& cfg) {
  const int max_steps = cfg.sc.push_process.max_steps;
  const double end = cfg.sc.stop.duration + cfg.sc.dt;
  const auto num = [](double v) { return format_number(v); };
  if (r.index >= cfg.realisations)
    return "realisation " + std::to_string(r.index) + " of " + std::to_string(cfg.realisations);
  if (r.steps > max_steps) return "steps " + std::to_string(r.steps) + " past max_steps " + std::to_string(max_steps);
  if (!(r.seconds >= 0) || r.seconds > end) return "seconds " + num(r.seconds) + " outside [0, stop.duration " + num(cfg.sc.stop.duration) + "]";
  if (r.phi_c.size() > static_cast<size_t>(r.steps) + 1)
    return std::to_string(r.phi_c.size()) + " phi_c values for " + std::to_string(r.steps) + " steps";
  for (double v : r.phi_c)
    if (!(std::fabs(v) <= kPi / 2)) return "phi_c " + num(v) + " outside [-pi/2, pi/2]";
  for (const ProcessPush& p : r.pushes) {
    if (p.bsp < 0 || p.bsp > r.steps) return "a push after BSP " + std::to_string(p.bsp) + " of " + std::to_string(r.steps) + " steps";
    if (!(p.onset >= 0) || p.onset > r.seconds + cfg.sc.dt) return "a push at " + num(p.onset) + " s, after the record's end";
    const bool kick = cfg.sc.push_process.kind == ProcessKind::kick;  // a jump: duration 0, its size as force
    if (!(kick ? p.duration == 0 : p.duration > 0) || !std::isfinite(p.force))
      return "a push of duration " + num(p.duration) + " s, force " + num(p.force);
  }
  return "";
}

std::string record_checksum(const Json& record) { return fnv1a_hex(record.dump()); }

MfptRecord record_from_json(const Json& j) {
  MfptRecord r;
  r.done = true;
  r.index = j.at("index").get<int>();
  r.steps = j.at("steps").get<int>();
  r.seconds = j.at("seconds").get<double>();
  const std::string o = j.at("outcome").get<std::string>();
  bool known = false;
  for (Outcome c : {Outcome::walking, Outcome::fell_forward, Outcome::fell_backward, Outcome::diverged})
    if (o == outcome_name(c)) r.outcome = c, known = true;
  if (!known || r.index < 0 || r.steps < 0) throw std::runtime_error("not a realisation record: " + j.dump().substr(0, 80));
  for (const Json& p : j.at("pushes")) {
    const double f = p.at("force").get<double>();
    const bool forward = p.at("direction").get<std::string>() == "forward";
    r.pushes.push_back({p.at("bsp").get<int>(), p.at("onset").get<double>(), forward ? -f : f, p.at("duration").get<double>()});
  }
  for (const Json& v : j.at("phi_c")) r.phi_c.push_back(v.get<double>());
  if (record_to_json(r) != j) throw std::runtime_error("values of the wrong type: " + j.dump().substr(0, 80));
  return r;
}

}  // namespace reinit
