#include "sweep/boundary/branch.h"

#include <algorithm>
#include <cmath>

#include "core/engine/simulate.h"
#include "core/io/error.h"
#include "core/stability/gait_stability.h"
#include "sweep/boundary/critical.h"
#include "sweep/store/survival_map.h"

namespace reinit {

void check_branch_spec(const Scenario& base, const BranchSpec& s) {
  if (s.param.tokens.empty() || s.param.tokens[0].key != "model")
    throw ConfigError("--param", "'" + s.param.text + "' is not a model parameter (a path under model.)");
  if (!find_field(base, s.param).numeric) throw ConfigError("--param", "'" + s.param.text + "' names no number");
  if (!std::isfinite(s.from)) throw ConfigError("--from", "not a finite number");
  if (!std::isfinite(s.to)) throw ConfigError("--to", "not a finite number");
  if (s.steps < 1 || s.steps > 100000) throw ConfigError("--steps", "expected 1 to 100000, got " + std::to_string(s.steps));
  if (!(s.critical_phase >= 0 && s.critical_phase < 10))
    throw ConfigError("--critical-phase", "expected 0 <= phase < 10, got " + format_number(s.critical_phase));
  if (!(s.critical_max > 0)) throw ConfigError("--critical-max", "expected > 0 N, got " + format_number(s.critical_max));
  if (!(s.critical_tolerance > 0 && s.critical_tolerance <= s.critical_max))
    throw ConfigError("--critical-tolerance", "expected 0 < tolerance <= --critical-max, got " + format_number(s.critical_tolerance));
  if (!(s.summary_duration > 0)) throw ConfigError("--duration", "expected > 0 s");
  for (int i : {0, s.steps}) branch_scenario(base, s, i);  // the reader's checks at both ends
}

Scenario branch_scenario(const Scenario& base, const BranchSpec& s, int i) {
  Scenario sc = base;
  sc.pushes.clear();
  sc.phi_c_schedule.values.clear();
  sc.start = StartKind::snapshot;
  set_field(sc, s.param, s.value(i), Check::as_reader);
  return sc;
}

namespace {

Json peaks_json(const Peaks& p) { return Json{{"hip", p.hip}, {"knee", p.knee}, {"ankle", p.ankle}}; }
Json num_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

BranchPoint lost(BranchPoint p, const std::string& why, bool ended) {
  p.lost = true;
  p.ended = ended;
  p.row["lost"] = why;
  return p;
}

}  // namespace

Json walking_summary(const Model& m, Scenario sc, const Snapshot& snap, double duration) {
  sc.stop.duration = duration;
  sc.stop.horizon = -1;
  sc.stop.stop_on_recovery = false;
  const RunResult r = simulate(m, sc, &snap);
  return Json{{"outcome", outcome_name(r.outcome)}, {"duration", duration}, {"speed", r.mean_speed},
              {"step_period", num_or_null(r.step_period)}, {"step_length", num_or_null(r.step_length)},
              {"knee_at_bsp", num_or_null(r.knee_at_bsp)}, {"peak_torque_per_weight", peaks_json(r.peak_torque)},
              {"peak_torque_stance_per_weight", peaks_json(r.peak_torque_stance)}};
}

CriticalPushSpec critical_push_spec(const BranchSpec& s) {
  CriticalPushSpec c;
  c.phase = s.critical_phase;
  c.max = s.critical_max;
  c.tolerance = s.critical_tolerance;
  c.duration = s.critical_duration;
  return c;
}

// the largest push walked at the onset phase, by the scan and bisection of `reinit critical`:
// a push `duration` long, phase steps after the third left BSP, 20 BSPs of horizon
Json critical_push(const Model& m, const Scenario& sc0, const Snapshot& snap, const CriticalPushSpec& s) {
  CriticalSpec cs;
  cs.start = 0;
  cs.stop = s.max;
  cs.tolerance = s.tolerance;
  cs.intervals = static_cast<size_t>(std::ceil(s.max / s.tolerance - 1e-9));
  cs.probes = s.probes;
  cs.bands = s.bands;
  const double step = s.max / static_cast<double>(cs.intervals);
  const int horizon = 20;
  const auto at = [&](long k) {
    Scenario sc = sc0;
    Push p;
    p.force = step * static_cast<double>(k);
    p.duration = s.duration;
    p.onset.after = OnsetRef::left_bsp;
    p.onset.index = 2;
    p.onset.phase = s.phase;
    sc.pushes = {p};
    if (s.modulated) {
      sc.phi_c_schedule.reference = ScheduleRef::push;
      sc.phi_c_schedule.push = 0;
      sc.phi_c_schedule.values = {s.phi_c};
    }
    sc.stop.duration = 20.0;
    sc.stop.horizon = horizon;
    sc.stop.stop_on_recovery = true;
    return cell_result_from(simulate(m, sc, &snap), horizon).outcome;
  };
  const CriticalPoint cp = search_point(cs, at);
  Json j{{"phase", s.phase}, {"duration", s.duration}, {"tolerance", step},
         {"status", point_status_name(cp.status)}, {"runs", cp.runs}};
  j["survived_N"] = cp.survived >= 0 ? Json(step * static_cast<double>(cp.survived)) : Json(nullptr);
  j["fell_N"] = cp.fell >= 0 ? Json(step * static_cast<double>(cp.fell)) : Json(nullptr);
  if (cp.fell >= 0) j["outcome_at_fell"] = outcome_class_name(cp.outcome);
  if (s.modulated) j["phi_c"] = s.phi_c;
  if (s.bands) {
    Json bands = Json::array();
    long top = -1;
    for (const Band& b : cp.bands) {
      bands.push_back({{"from_N", step * static_cast<double>(b.from)}, {"to_N", step * static_cast<double>(b.to)}});
      top = std::max(top, b.to);
    }
    j["bands"] = std::move(bands);
    j["largest_N"] = top >= 0 ? Json(step * static_cast<double>(top)) : Json(nullptr);
  }
  return j;
}

BranchPoint branch_point(const Scenario& base, const BranchSpec& s, int i, const Snapshot* prev) {
  BranchPoint p;
  const Scenario sc = branch_scenario(base, s, i);
  const Model m = make_model(sc.model);
  p.row["index"] = i;
  p.row["value"] = s.value(i);
  if (prev) {
    const Model m0 = make_model(branch_scenario(base, s, i - 1).model);
    p.snap = continue_snapshot(m, sc, m0, *prev);
  } else {
    p.snap = make_snapshot(m, sc);
  }
  p.row["snapshot"] = {{"converged", p.snap.converged}, {"strides", p.snap.strides},
                       {"residual", num_or_null(p.snap.residual)}, {"period", num_or_null(p.snap.period)}};
  if (!p.snap.converged)
    return lost(p, p.snap.strides < 2 ? "no gait: the walker fell on the way from the previous value's gait"
                                      : "no gait: the sections did not repeat within snapshot.tolerance",
                true);
  p.row["walking"] = walking_summary(m, sc, p.snap, s.summary_duration);
  if (p.row["walking"]["outcome"] != "walking") return lost(p, "the gait falls within the summary run", true);
  const GaitStability g = gait_stability(m, p.snap, sc.dt);
  p.row["stability"] = gait_stability_to_json(g);
  if (s.critical) p.row["critical"] = critical_push(m, sc, p.snap, critical_push_spec(s));
  if (!g.ok) return lost(p, "the located stride map: " + g.failure, false);
  if (g.floquet.dominant_modulus() >= 1.0)
    return lost(p, "a Floquet multiplier leaves the unit circle (|mu| = " + format_number(g.floquet.dominant_modulus()) + ")",
                false);
  return p;
}

}  // namespace reinit
