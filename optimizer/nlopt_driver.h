// A multi-start NLopt driver for bound-constrained, derivative-free minimisation: per start an
// optional global stage then an optional local polish from the best point so far. NLopt
// evaluates one point at a time within a start. minimize() runs the starts in parallel with
// OpenMP, each calling the objective for its points; minimize_rounds() runs each start on a
// thread of its own and evaluates the points of all starts together, in rounds, through one
// batch objective (the walkers of a round in SIMD lanes). Each start has its own slot, its own
// x0 and its own NLopt RNG seed, so the result does not depend on the thread count or on which
// of the two runs it. Exceptions in the objective, a stop flag (Ctrl-C) and the time limit all
// end the search cleanly with the best point seen.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace reinit::opt {

// f(x) to minimise; called concurrently from several threads (one per running start)
using Objective = std::function<double(const std::vector<double>& x)>;

// one point's value in a round: evaluated (value), failed (error) or neither (not run: a stop)
struct RoundValue {
  bool evaluated = false;
  double value = 0;
  std::exception_ptr error;
};
// the points of one round (one per start still searching, in start order) evaluated together;
// called on minimize_rounds' calling thread, one round at a time
using RoundObjective = std::function<std::vector<RoundValue>(const std::vector<std::vector<double>>& xs)>;

// the search: its stages, budgets and starts. reinit optimize reads it from its config's
// "optimize" object (optimizer/optimize.h); validate() is its one check
struct SearchSettings {
  std::string algorithm = "GN_CRS2_LM";     // global stage, NLopt name ("" = none)
  std::string local_algorithm = "LN_SBPLX";  // local polish, NLopt name ("" = none)
  int maxeval = 300;          // evaluations of the global stage, per start [1]
  int local_maxeval = 150;    // evaluations of the local stage, per start [1]
  double maxtime = 0;         // wall-clock limit of the whole search (0 = none) [s]
  int starts = 4;             // independent starts [1]
  int seed = 1;               // start k uses x0 and NLopt RNG seeds derived from (seed, k) [1]
  double local_step = 0;      // initial step of the local stage (0 = 10 % of each bound range) [x]
  double xtol_abs = 0;        // local stage: stop when a step moves x less than this (0 = off) [x]
};

// ConfigError naming the field ("algorithm", "local_algorithm", "starts") for settings the
// driver cannot run: no stage, an unusable algorithm, no start
void validate(const SearchSettings& s);

// the settings with what one run adds
struct DriverSettings : SearchSettings {
  double bad_value = 1e10;    // what a non-finite objective value counts as [f]
  std::vector<double> x0;     // start 0 begins here (empty = centre of the bounds); others random
  const std::atomic<bool>* interrupt = nullptr;  // set (e.g. by SIGINT) to stop every start
  bool parallel_starts = true;  // false: the starts one after the other on the calling thread
};

struct StartResult {
  bool ran = false;               // false: skipped (interrupted or out of time before it began)
  std::vector<double> x0;         // where it began
  std::vector<double> x;          // best point of this start
  double f = 0;                   // its value (HUGE_VAL if nothing was evaluated)
  std::string global_result;      // NLopt result code string of each stage ("" = stage not run)
  std::string local_result;
  int evaluations = 0;            // objective calls, both stages [1]
  double wall_time = 0;           // [s]
  std::vector<double> history;    // best-so-far value after each evaluation
};

struct DriverResult {
  std::vector<double> x;          // best point over all starts (lowest f, then lowest start)
  double f = 0;
  int best_start = -1;            // -1: no evaluation at all
  std::string result;             // NLopt result string of the best start's last stage, or
                                  // FORCED_STOP after an interrupt or objective exception
  int evaluations = 0;            // over all starts [1]
  double wall_time = 0;           // [s]
  bool interrupted = false;       // the stop flag ended the search
  bool timed_out = false;         // maxtime ended the search
  std::string error;              // message of the first objective exception ("" = none): of
                                  // the lowest start that failed (in rounds: in the first round
                                  // with a failure)
  std::vector<StartResult> starts;
  std::vector<double> history;    // best so far over the evaluations of start 0, then 1, ...
};

// NLopt algorithm by name: nlopt_algorithm_from_string, -1 if unknown
int algorithm_from_name(const std::string& name);
// why an algorithm cannot be used here as a stage ("" = it can): gradient-based, needs a
// subsidiary optimizer or constraints; `local` requires a local (LN_) algorithm
std::string algorithm_unusable(const std::string& name, bool local);
// the derivative-free algorithms this driver accepts (for messages and docs)
std::vector<std::string> usable_algorithms(bool local);

// validate(s) first (ConfigError); std::invalid_argument for empty or inverted bounds
DriverResult minimize(const Objective& f, const std::vector<double>& lower,
                      const std::vector<double>& upper, const DriverSettings& s);

// the same search in rounds: each start's NLopt search on a thread of its own (at most
// kRoundStarts at a time, the next start beginning when one ends) posts its next point and
// waits; once every start still searching has posted, f evaluates the round's points together
// and each start goes on with its own value. A start's points depend only on its own values, so
// with the same values the result is minimize()'s, bit for bit (parallel_starts is not used).
// Rounds are deterministic: the first error of a round (lowest start) is the search's error,
// and every start stops after that round; a point f did not evaluate (a stop) stops its start
constexpr int kRoundStarts = 64;
DriverResult minimize_rounds(const RoundObjective& f, const std::vector<double>& lower,
                             const std::vector<double>& upper, const DriverSettings& s);

// minimize_rounds for a search that counts its evaluated points against a budget (the progress
// bar of `reinit optimize`): eval(xs, stopped) evaluates a round, stopped() true once
// s.interrupt is set; on_evaluation(done, budget) (may be empty) after each evaluated point,
// done capped at budget
using StopPredicate = std::function<bool()>;
using RoundEvaluation =
    std::function<std::vector<RoundValue>(const std::vector<std::vector<double>>& xs, const StopPredicate& stopped)>;
using EvaluationCount = std::function<void(size_t done, size_t budget)>;
DriverResult minimize_rounds_counted(const RoundEvaluation& eval, const std::vector<double>& lower,
                                     const std::vector<double>& upper, const DriverSettings& s, size_t budget,
                                     const EvaluationCount& on_evaluation);

}  // namespace reinit::opt
