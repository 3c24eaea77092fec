// reinit optimize of a phi_c policy (docs/optimizer.md, "Tuning a phi_c policy"): the linear
// policy's gains K_j or the table's phi_c values, searched with the NLopt driver
// (optimizer/nlopt_driver.h) for survival or MFPT over one fixed set of seeded realisations of
// the scenario's push process, the same realisations (common random numbers) for every
// candidate; each candidate is one run of the mfpt runner (sweep/random/mfpt.h).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/io/config_io.h"
#include "optimizer/nlopt_driver.h"
#include "optimizer/optimize.h"
#include "sweep/random/mfpt.h"

namespace reinit {

enum class TuneObjective { survival, mfpt };

// one free parameter of the policy and its bounds
struct TuneParameter {
  std::string name;  // "gains.xd1" or "phi_c[3]"
  int index = 0;     // observable (gains) or table entry (phi_c)
  double lower = 0, upper = 0;
};

struct PolicyTuneConfig {
  MfptConfig mfpt;  // the scenario (push_process, phi_c_policy), realisations, seed
  TuneObjective objective = TuneObjective::mfpt;
  std::vector<TuneParameter> params;  // the gains named in tune.gains, or every table value
  opt::SearchSettings search;         // the "optimize" object
  Json echo;                          // the config as parsed, defaults filled in
  Engine engine = Engine::batch;      // not a config field: the command line's --engine, --simd
};

// the search's defaults for policies: a short global stage, then a local polish
opt::SearchSettings tune_search_defaults();

// a document with "tune" is a policy tuning config
bool is_policy_tune(const Json& doc);
// parse and validate: ConfigError naming the field (tune.gains.xd1, objective,
// scenario.phi_c_policy.type, optimize.algorithm, realisations, ...)
PolicyTuneConfig policy_tune_from_json(const Json& doc);

// the evaluations of one candidate
struct TuneEvaluation {
  double objective = 0;  // minimised (docs/optimizer.md)
  Json estimates;        // mfpt_estimates of its realisations
  std::vector<MfptRecord> records;
};

// the realisations of one candidate policy; the model, the steady gait and the policy's y* are
// made once. Thread-safe: evaluate() only reads the members.
class PolicyObjective {
 public:
  explicit PolicyObjective(const PolicyTuneConfig& c);  // std::runtime_error without a steady gait
  std::vector<double> start() const;                    // the scenario's own policy values
  PhiPolicy policy(const std::vector<double>& x) const;
  // run the realisations of the policy at x on `threads` threads
  TuneEvaluation evaluate(const std::vector<double>& x, int threads) const;
  // the search's rounds (opt::minimize_rounds): the realisations of every point's policy as one
  // list on `threads` threads through the config's engine, each point's value evaluate()'s; a
  // point with a realisation not run after stop() (may be empty) returns true is not evaluated,
  // one with a failing realisation has that error (the lowest realisation's)
  std::vector<opt::RoundValue> evaluate_round(const std::vector<std::vector<double>>& xs, int threads,
                                              const std::function<bool()>& stop = {}) const;
  // the mfpt config of the policy at x (`reinit mfpt` of it gives evaluate(x))
  Json mfpt_config(const std::vector<double>& x) const;

 private:
  TuneEvaluation scored(std::vector<MfptRecord> records) const;  // estimates and objective
  PolicyTuneConfig cfg_;
  Model model_;
  Snapshot snap_;
  PhiPolicy prepared_;  // with y*
};

struct PolicyTuneOutput {
  Json json;
  Json found;  // the mfpt config of the best policy
  bool interrupted = false;
  std::string error;
};

size_t tune_evaluation_budget(const PolicyTuneConfig& c);

// the search, then the start and the best policy run again and compared pair by pair
PolicyTuneOutput run_policy_tune(const PolicyTuneConfig& c, int threads, const std::atomic<bool>* interrupt,
                                 bool progress, const EvaluationProgress& on_evaluation);

}  // namespace reinit
