// reinit optimize: a phi_c schedule (one knee target per BSP of a window after the first push)
// that carries the gait through a series of pushes, found with NLopt (optimizer/nlopt_driver.h).
// The objective is in docs/optimizer.md: survive first (any surviving schedule scores below any
// falling one), then margin.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/engine/simulate.h"
#include "core/io/config_io.h"
#include "core/model/model.h"
#include "core/model/scenario.h"
#include "optimizer/nlopt_driver.h"
#include "sweep/run/batch.h"

namespace reinit {

enum class OptMode { schedule, constant };

// the BSPs whose phi_c is free, counted as in a "push"-referenced PhiSchedule of push 0:
// BSP 0 is the first BSP after the first push's onset; BSPs before `start` keep phi_c_normal
struct WindowParams {
  int start = 0;   // first free BSP [1]
  int length = 4;  // free BSPs [1]
};

// the search's defaults for phi_c schedules: a time limit, and a local stage in radians
inline opt::SearchSettings schedule_search_defaults() {
  opt::SearchSettings s;
  s.maxtime = 1800;     // [s]
  s.local_step = 0.02;  // [rad]
  s.xtol_abs = 1e-4;    // [rad]
  return s;
}

struct SearchParams {
  OptMode mode = OptMode::schedule;  // "schedule": one phi_c per BSP; "constant": one for all
  WindowParams window;
  double lower = -0.25;  // lower bound of every phi_c [rad]
  double upper = -0.02;  // upper bound [rad]
  // the NLopt search (its fields sit in the "optimize" object beside these): start 0 from
  // phi_c_normal, x in rad
  opt::SearchSettings search = schedule_search_defaults();
  int scan_points = 47;      // constant mode: grid over [lower, upper] for the surviving range [1]
  double scan_tolerance = 1e-3;  // constant mode: range edges refined by bisection to this [rad]
};

struct ObjectiveParams {
  double hip_weight = 0.5;     // survivors: weight of the hip-height margin (rest: section) [1]
  double section_scale = 1.0;  // section distance to the steady gait that scores worst [1]
};

struct VerifyParams {
  double duration = 30.0;    // long re-run of the best schedule, no horizon [s]
  bool pushes_stop = true;   // also re-run with only the first k pushes, phi_c_normal after
};

struct OptimizeConfig {
  Scenario scenario;  // the pushes; its stop rule (use stop.horizon) bounds each evaluation
  SearchParams optimize;
  ObjectiveParams objective;
  VerifyParams verify;
};

template <class V> void visit_fields(WindowParams& w, V& v) {
  v.integer("start", w.start, 0, 1000);
  v.integer("length", w.length, 1, 1000);
}

namespace opt {
// the search's fields in an optimize config, x being phi_c
template <class V> void visit_fields(SearchSettings& s, V& v) {
  v.text("algorithm", s.algorithm);
  v.text("local_algorithm", s.local_algorithm);
  v.integer("maxeval", s.maxeval, 1, 100000000);
  v.integer("local_maxeval", s.local_maxeval, 1, 100000000);
  v.num("maxtime", s.maxtime, "s", kNonNegative);
  v.integer("starts", s.starts, 1, 100000);
  v.integer("seed", s.seed, 0, 2147483647);
  v.num("local_step", s.local_step, "rad", Range{0.0, kPi, true, false});
  v.num("xtol_abs", s.xtol_abs, "rad", kNonNegative);
}
}  // namespace opt

template <class V> void visit_fields(SearchParams& s, V& v) {
  v.choice("mode", s.mode, {{"schedule", OptMode::schedule}, {"constant", OptMode::constant}});
  v.object("window", s.window);
  v.num("lower", s.lower, "rad", Range{-kPi / 2, kPi / 2});
  v.num("upper", s.upper, "rad", Range{-kPi / 2, kPi / 2});
  visit_fields(s.search, v);  // flat: the same level as mode and window
  v.integer("scan_points", s.scan_points, 2, 100000);
  v.num("scan_tolerance", s.scan_tolerance, "rad", Range{0.0, 1.0, true, false});
}

template <class V> void visit_fields(ObjectiveParams& o, V& v) {
  v.num("hip_weight", o.hip_weight, "1", Range{0.0, 1.0});
  v.num("section_scale", o.section_scale, "1", kPositive);
}

template <class V> void visit_fields(VerifyParams& p, V& v) {
  v.num("duration", p.duration, "s", Range{0.0, 1e6, true, false});
  v.flag("pushes_stop", p.pushes_stop);
}

template <class V> void visit_fields(OptimizeConfig& c, V& v) {
  v.object("scenario", c.scenario);
  v.object("optimize", c.optimize);
  v.object("objective", c.objective);
  v.object("verify", c.verify);
}

// parse and validate (ConfigError naming the field, e.g.
// "optimize.algorithm: unknown NLopt algorithm 'GN_FOO'")
OptimizeConfig optimize_config_from_json(const Json& j);
void validate(const OptimizeConfig& c);

// what one schedule does
// objective tiers (docs/optimizer.md): [0, 1] walking and back at the steady gait, [1, 2]
// walking but not yet back, [2, 3) fell (later is lower), 4 diverged or non-finite
struct Evaluation {
  double objective = 0;
  bool survives = false;   // walking at the end of the run
  bool recovered = false;  // and a left-BSP section came within stop.recovery_tolerance
  RunResult run;
};

// the objective: the scenario with a phi_c schedule, simulated and scored. Thread-safe:
// evaluate() copies the scenario and only reads the model and snapshot.
class WalkerObjective {
 public:
  // builds the model, the steady-gait snapshot (start "snapshot") and the unpushed hip
  // reference; ConfigError if the snapshot does not converge
  explicit WalkerObjective(const OptimizeConfig& c);

  int dimension() const;  // free parameters: window.length, or 1 in constant mode
  // the full schedule (phi_c per BSP from the first push) for free parameters x
  std::vector<double> schedule(const std::vector<double>& x) const;
  double score(const RunResult& r) const;
  // run `sc` (default: the config's scenario) with this schedule and score it
  Evaluation evaluate_schedule(const std::vector<double>& values) const;
  Evaluation evaluate_schedule(const std::vector<double>& values, const Scenario& sc) const;
  Evaluation evaluate(const std::vector<double>& x) const { return evaluate_schedule(schedule(x)); }
  // `sc` with the schedule `values`, as evaluate_schedule runs it
  Scenario scheduled(const std::vector<double>& values, const Scenario& sc) const;
  // independent runs (scenarios of this objective's model and snapshot) as one list through the
  // engine's lanes on all OpenMP threads, scored; the same as evaluate_schedule one by one.
  // ok (may be null) marks the runs that ran: without it the first error is rethrown; a run
  // not begun before stop() (may be empty) returns true is not ok; errors (may be null) gets
  // each run's error (null for a run that ran or did not begin)
  std::vector<Evaluation> evaluate_all(const std::vector<Scenario>& list, RunEngine e, std::vector<char>* ok = nullptr,
                                       const std::function<bool()>& stop = {},
                                       std::vector<std::exception_ptr>* errors = nullptr) const;
  // the search's rounds (opt::minimize_rounds): the points' schedules as one list through e;
  // a point not run after stop() (may be empty) returns true is not evaluated. The batch engine
  // runs a round on as many threads as give each at least half the instruction set's lanes
  // (4 starts on AVX-512: one thread at width 4, not two at width 2, which cost twice the CPU
  // per walker-step and gain no wall time)
  std::vector<opt::RoundValue> evaluate_round(const std::vector<std::vector<double>>& xs, RunEngine e,
                                              const std::function<bool()>& stop = {}) const;

  const Scenario& scenario() const { return sc_; }

 private:
  std::vector<Evaluation> evaluate_list(const std::vector<Scenario>& list, RunEngine e, int threads, std::vector<char>* ok,
                                        const std::function<bool()>& stop,
                                        std::vector<std::exception_ptr>* errors) const;

 public:
  const Snapshot* snapshot() const { return has_snap_ ? &snap_ : nullptr; }
  double hip_reference() const { return h_ref_; }  // lowest hip height of the unpushed gait [m]

 private:
  OptimizeConfig cfg_;
  Scenario sc_;
  Model model_;
  Snapshot snap_;
  bool has_snap_ = false;
  double h_ref_ = 0;
  double h_fall_ = 0;
};

// everything `reinit optimize` writes, as JSON (config included)
struct OptimizeOutput {
  Json json;
  Scenario found;  // the scenario as searched with the best schedule: `reinit simulate` of it
                   // gives json["verified"]
  bool survives = false;
  bool recovered = false;
  bool interrupted = false;
  std::string error;  // an exception in the objective ("" = none)
};

// how a search went, into j: result, evaluations, interrupted, timed_out, error, best_start, starts
void search_json(const opt::DriverResult& res, Json& j);

// the search's objective evaluations at most: every start's global and local budgets [1]
size_t evaluation_budget(const OptimizeConfig& c);

// after each evaluation of the search (done, evaluation_budget), one call at a time
using EvaluationProgress = std::function<void(size_t done, size_t budget)>;

// run the search and the independent verification; `interrupt` (may be null) stops it early
// with the best so far. std::runtime_error when the scenario's steady gait is not reached. Every
// list of independent runs goes through the engine `e`: the search's rounds (one point of each
// start still searching, opt::minimize_rounds), the verification, the long run, the
// pushes-stop runs, the constant scan's grid and each round of its edge bisections
OptimizeOutput run_optimize(const OptimizeConfig& c, const std::atomic<bool>* interrupt = nullptr,
                            bool progress = false, const EvaluationProgress& on_evaluation = {}, RunEngine e = {});

}  // namespace reinit
