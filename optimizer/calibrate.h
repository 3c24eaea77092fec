// reinit calibrate: model parameters (by field path, with bounds) searched with NLopt
// (optimizer/nlopt_driver.h) so that the gait meets the paper's targets, each a named term of
// the objective with its weight (docs/calibration.md). A candidate whose gait is lost (no
// steady gait, or a period-1 gait with a Floquet multiplier outside the unit circle) scores
// `evaluation.infeasible`. The expensive target (three successive pushes rescued by an
// optimised phi_c schedule, `reinit optimize`) is evaluated only in a final stage on the best
// points of the search.
#pragma once

#include <atomic>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/io/config_io.h"
#include "core/model/scenario.h"
#include "optimizer/nlopt_driver.h"
#include "optimizer/optimize.h"

namespace reinit {

// one searched parameter: a model field, or several set together
struct CalParam {
  std::string name;     // label in the output ("" = the path)
  std::string path;     // "model.joints.k_r", or several paths joined by commas (set together)
  double lower = 0, upper = 0;  // bounds of the value [the field's unit, or 1 when scale]
  double start = NAN;   // start 0 begins here (default: the base scenario's value, or 1 when scale)
  bool scale = false;   // the value multiplies each field's base value instead of replacing it
};

// the critical push at phi_c_normal: the worst (smallest) over the onset phases given
struct CriticalTarget {
  double weight = 1.0;
  double target = 280.0;  // at least [N]
  std::vector<double> phases{0.5};  // onset: fraction of a step after the third left BSP [1]
  double max = 400.0;       // searched on [0, max] [N]
  double tolerance = 2.0;   // [N]
  double duration = 0.1;    // push duration [s]
};

enum class TorqueSpan { stance, stride };
// peak active torques in steady walking per body weight, each at most its target
struct TorqueTarget {
  double weight = 1.0;
  double hip = 0.15, knee = 0.1, ankle = 0.2;  // [N m/N]
  TorqueSpan over = TorqueSpan::stance;  // stance: each leg's joints while its foot is down (no
                                         // swing limiter spikes); stride: the whole stride
};

struct SpeedTarget {
  double weight = 1.0;
  double min = 0.5, max = 1.5;  // walking speed within [m/s]
};

// the gain from per-step phi_c, at one onset phase: the largest push walked with phi_c of the
// first BSP after the push (over a grid of phi_c values, each the top of its highest walking band
// of forces: a flexed knee can fall at small pushes and walk at large ones) over the critical
// push at phi_c_normal
struct GainTarget {
  double weight = 1.0;
  double target = 1.8;  // at least [1]
  double phase = 0.5;   // [1]
  double lower = -0.3, upper = 0.3;  // phi_c grid [rad]
  int count = 7;        // grid values [1]
  double max = 800.0;   // each critical push searched on [0, max] [N]
  double tolerance = 4.0;  // [N]
  double duration = 0.1;   // [s]
  int probes = 8;          // force scan values between 0 and max, per phi_c [1]
};

// three successive pushes rescued by a phi_c schedule of `reinit optimize`: final stage only
struct SuccessiveTarget {
  double weight = 1.0;
  int candidates = 2;       // best distinct points of the search that the final stage ranks [1]
  std::vector<Push> pushes = default_pushes();
  StopParams stop = default_stop();
  SearchParams optimize = default_search();
  ObjectiveParams objective;
  VerifyParams verify;

  static std::vector<Push> default_pushes();
  static StopParams default_stop();
  static SearchParams default_search();
};

struct CalTargets {
  CriticalTarget critical_push;
  TorqueTarget torques;
  SpeedTarget speed;
  GainTarget phi_c_gain;
  SuccessiveTarget successive;
};

struct EvalParams {
  double summary_duration = 10.0;  // walking from the snapshot for speed and torques [s]
  bool stability = true;           // Floquet multipliers: a period-1 gait outside the unit circle is lost
  double infeasible = 100.0;       // the objective of a lost candidate [1]
};

// the NLopt search in the unit cube of the parameters (u = (x - lower) / (upper - lower))
inline opt::SearchSettings calibrate_search_defaults() {
  opt::SearchSettings s;
  s.algorithm = "";
  s.local_algorithm = "LN_SBPLX";
  s.maxeval = 100;
  s.local_maxeval = 60;
  s.starts = 3;
  s.local_step = 0.1;
  s.xtol_abs = 0.005;
  return s;
}

struct CalibrateConfig {
  Scenario scenario;  // the base: model, dt, start and snapshot settings of every candidate
  std::vector<CalParam> parameters;
  CalTargets targets;
  opt::SearchSettings search = calibrate_search_defaults();
  EvalParams evaluation;
};

template <class V> void visit_fields(CalParam& p, V& v) {
  v.text("name", p.name);
  v.text("path", p.path);
  v.num("lower", p.lower, "field", kAny);
  v.num("upper", p.upper, "field", kAny);
  v.num("start", p.start, "field", kAny);
  v.flag("scale", p.scale);
}

template <class V> void visit_fields(CriticalTarget& t, V& v) {
  v.num("weight", t.weight, "1", kNonNegative);
  v.num("target", t.target, "N", kPositive);
  v.numbers("phases", t.phases, "1", Range{0.0, 10.0, false, true});
  v.num("max", t.max, "N", Range{0.0, 1e5, true, false});
  v.num("tolerance", t.tolerance, "N", kPositive);
  v.num("duration", t.duration, "s", Range{0.0, 100.0, true, false});
}

template <class V> void visit_fields(TorqueTarget& t, V& v) {
  v.num("weight", t.weight, "1", kNonNegative);
  v.num("hip", t.hip, "N m/N", kPositive);
  v.num("knee", t.knee, "N m/N", kPositive);
  v.num("ankle", t.ankle, "N m/N", kPositive);
  v.choice("over", t.over, {{"stance", TorqueSpan::stance}, {"stride", TorqueSpan::stride}});
}

template <class V> void visit_fields(SpeedTarget& t, V& v) {
  v.num("weight", t.weight, "1", kNonNegative);
  v.num("min", t.min, "m/s", kNonNegative);
  v.num("max", t.max, "m/s", kPositive);
}

template <class V> void visit_fields(GainTarget& t, V& v) {
  v.num("weight", t.weight, "1", kNonNegative);
  v.num("target", t.target, "1", kPositive);
  v.num("phase", t.phase, "1", Range{0.0, 10.0, false, true});
  v.num("lower", t.lower, "rad", Range{-kPi / 2, kPi / 2});
  v.num("upper", t.upper, "rad", Range{-kPi / 2, kPi / 2});
  v.integer("count", t.count, 1, 1000);
  v.num("max", t.max, "N", Range{0.0, 1e5, true, false});
  v.num("tolerance", t.tolerance, "N", kPositive);
  v.num("duration", t.duration, "s", Range{0.0, 100.0, true, false});
  v.integer("probes", t.probes, 0, 1000);
}

template <class V> void visit_fields(SuccessiveTarget& t, V& v) {
  v.num("weight", t.weight, "1", kNonNegative);
  v.integer("candidates", t.candidates, 1, 1000);
  v.list("pushes", t.pushes);
  v.object("stop", t.stop);
  v.object("optimize", t.optimize);
  v.object("objective", t.objective);
  v.object("verify", t.verify);
}

template <class V> void visit_fields(CalTargets& t, V& v) {
  v.object("critical_push", t.critical_push);
  v.object("torques", t.torques);
  v.object("speed", t.speed);
  v.object("phi_c_gain", t.phi_c_gain);
  v.object("successive", t.successive);
}

template <class V> void visit_fields(EvalParams& e, V& v) {
  v.num("summary_duration", e.summary_duration, "s", Range{0.0, 1e4, true, false});
  v.flag("stability", e.stability);
  v.num("infeasible", e.infeasible, "1", kPositive);
}

namespace cal {
// the search's fields in a calibrate config: steps and tolerances in the unit cube
struct Search {
  opt::SearchSettings* s;
};
template <class V> void visit_fields(Search& w, V& v) {
  opt::SearchSettings& s = *w.s;
  v.text("algorithm", s.algorithm);
  v.text("local_algorithm", s.local_algorithm);
  v.integer("maxeval", s.maxeval, 1, 100000000);
  v.integer("local_maxeval", s.local_maxeval, 1, 100000000);
  v.num("maxtime", s.maxtime, "s", kNonNegative);
  v.integer("starts", s.starts, 1, 100000);
  v.integer("seed", s.seed, 0, 2147483647);
  v.num("local_step", s.local_step, "1", Range{0.0, 1.0, true, false});
  v.num("xtol_abs", s.xtol_abs, "1", kNonNegative);
}
}  // namespace cal

// parse and validate: ConfigError naming the field and the value (an unknown or non-numeric
// path, inverted bounds, a start outside them, a bound the field refuses, a negative weight,
// every weight zero, ...); fills each parameter's start
CalibrateConfig calibrate_config_from_json(const Json& j);
Json calibrate_config_to_json(const CalibrateConfig& c);

// a candidate: the base scenario (no pushes, no schedule, start "snapshot") with the values set
Scenario candidate_scenario(const CalibrateConfig& c, const std::vector<double>& x);

// what one candidate gives
struct CandidateEval {
  double objective = 0;   // the sum of the terms evaluated (or evaluation.infeasible)
  bool feasible = false;
  std::string lost;       // why it is not ("" = feasible)
  Json gait;              // snapshot, walking summary, stability of the candidate's gait
  Json terms;             // per target: value, target, penalty, weight (and its details)
};

// the search's terms (every target but successive), or with `final_terms` all of them
CandidateEval evaluate_candidate(const CalibrateConfig& c, const std::vector<double>& x, bool final_terms);

// search evaluations at most (every start's budgets), and final-stage candidates at most
size_t calibrate_budget(const CalibrateConfig& c);

struct CalibrateOptions {
  std::string journal;   // evaluations appended here; a rerun replays them ("" = none)
  const std::atomic<bool>* interrupt = nullptr;
  std::function<void(size_t done, size_t budget)> on_evaluation;  // one call at a time
  std::function<void(const std::string&)> log;  // stage messages
};

struct CalibrateOutput {
  Json json;          // the calibration document (without the top-level metadata)
  Scenario preset;    // the base scenario with the calibrated values: starts from their gait
  bool interrupted = false;
  size_t replayed = 0;  // evaluations read from the journal
};

// the search, then the final stage; std::runtime_error for a journal that cannot be written,
// ConfigError (--output) for the journal of another config
CalibrateOutput run_calibrate(const CalibrateConfig& c, const CalibrateOptions& o);

}  // namespace reinit
