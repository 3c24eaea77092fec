#include "optimizer/nlopt_driver.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <condition_variable>
#include <cmath>
#include <cstring>
#include <exception>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include <nlopt.hpp>

#include "core/io/error.h"

namespace reinit::opt {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// shared by all starts: the first exception (of the lowest start that failed), and the stop
// request it implies
struct Shared {
  std::atomic<bool> abort{false};
  std::mutex mu;
  std::string error;
  size_t error_start = SIZE_MAX;

  void fail(size_t k, const std::string& what) {
    std::lock_guard<std::mutex> lock(mu);
    if (k < error_start) error = what, error_start = k;
    abort = true;
  }
};

// the message of the exception being handled
std::string current_message() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

std::string message_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (...) {
    return current_message();
  }
}

// the rounds of minimize_rounds: each start's thread posts its point and waits; the evaluator
// (the calling thread) takes a round once every live start has posted or ended
class Gate {
 public:
  explicit Gate(size_t starts) : slots_(starts) {}
  // start k's thread: post x, wait for its value
  RoundValue evaluate(size_t k, const std::vector<double>& x) {
    std::unique_lock<std::mutex> lock(mu_);
    Slot& s = slots_[k];
    s.x = x;
    s.posted = true;
    ++posted_;
    idle_.notify_one();
    answered_.wait(lock, [&] { return s.answered; });
    s.answered = false;
    return std::move(s.v);
  }
  void begin() {
    const std::lock_guard<std::mutex> lock(mu_);
    ++live_;
  }
  void end() {  // a start's thread, as it ends (or a start whose thread did not begin)
    const std::lock_guard<std::mutex> lock(mu_);
    --live_;
    idle_.notify_one();
  }
  // the evaluator: wait until every live start has posted or ended; the starts live
  size_t wait_idle() {
    std::unique_lock<std::mutex> lock(mu_);
    idle_.wait(lock, [&] { return posted_ == live_; });
    return live_;
  }
  // the points posted, in start order
  void posted(std::vector<size_t>& ks, std::vector<std::vector<double>>& xs) {
    const std::lock_guard<std::mutex> lock(mu_);
    for (size_t k = 0; k < slots_.size(); ++k)
      if (slots_[k].posted) ks.push_back(k), xs.push_back(slots_[k].x);
  }
  void answer(const std::vector<size_t>& ks, std::vector<RoundValue>& v) {
    const std::lock_guard<std::mutex> lock(mu_);
    for (size_t i = 0; i < ks.size(); ++i) {
      Slot& s = slots_[ks[i]];
      s.v = std::move(v[i]);
      s.posted = false;
      s.answered = true;
    }
    posted_ -= ks.size();
    answered_.notify_all();
  }

 private:
  struct Slot {
    bool posted = false, answered = false;
    std::vector<double> x;
    RoundValue v;
  };
  std::mutex mu_;
  std::condition_variable idle_, answered_;
  std::vector<Slot> slots_;
  size_t live_ = 0, posted_ = 0;
};

// one start's evaluation record; the NLopt callback's data
struct Tracker {
  const Objective* f = nullptr;
  const DriverSettings* s = nullptr;
  const std::vector<double>* lower = nullptr;
  const std::vector<double>* upper = nullptr;
  Shared* shared = nullptr;
  Gate* gate = nullptr;           // minimize_rounds: the point goes through the gate
  size_t index = 0;               // the start
  std::vector<double> xbuf;       // the point handed to f, clamped into the bounds
  std::vector<double> best_x;
  double best_f = HUGE_VAL;
  int evals = 0;
  bool stopped = false;           // interrupt or exception seen
  std::vector<double> history;

  bool stop_requested() const {
    return shared->abort.load() || (s->interrupt && s->interrupt->load());
  }
};

// the value of t.xbuf, from f or from the gate's round; `ran` false: the round did not evaluate
// it (a stop), thrown as a forced stop
double value_at(Tracker& t, bool& ran) {
  if (!t.gate) return (*t.f)(t.xbuf);
  RoundValue r = t.gate->evaluate(t.index, t.xbuf);
  if (r.error) std::rethrow_exception(r.error);
  if (!r.evaluated) {
    ran = false;
    throw nlopt::forced_stop();
  }
  return r.value;
}

// an exception thrown here ends the stage: nlopt::opt's objective wrapper catches it, forces a
// stop (result FORCED_STOP) and optimize() throws
double callback(unsigned n, const double* x, double* /*grad*/, void* data) {
  Tracker& t = *static_cast<Tracker*>(data);
  if (t.stop_requested()) {
    t.stopped = true;
    throw nlopt::forced_stop();
  }
  for (unsigned i = 0; i < n; ++i) t.xbuf[i] = std::clamp(x[i], (*t.lower)[i], (*t.upper)[i]);
  double v;
  bool ran = true;
  try {
    v = value_at(t, ran);
  } catch (...) {  // the lowest start's message is kept; the other starts stop at their next call
    if (ran) t.shared->fail(t.index, current_message());
    t.stopped = true;
    throw;
  }
  if (!std::isfinite(v)) v = t.s->bad_value;
  ++t.evals;
  if (v < t.best_f) {  // strict: the first of equal values stays
    t.best_f = v;
    t.best_x = t.xbuf;
  }
  t.history.push_back(t.best_f);
  return v;
}

const char* result_string(nlopt::result r) {
  const char* s = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return s ? s : "UNKNOWN";
}

// one NLopt stage from x; returns its result string ("" if it did not run)
std::string run_stage(const std::string& alg, int maxeval, bool local, Tracker& t,
                      std::vector<double>& x, Clock::time_point t0) {
  const DriverSettings& s = *t.s;
  const unsigned n = static_cast<unsigned>(x.size());
  double remaining = 0;
  if (s.maxtime > 0) {
    remaining = s.maxtime - seconds_since(t0);
    if (remaining <= 0) return result_string(nlopt::MAXTIME_REACHED);
  }
  nlopt::opt o(static_cast<nlopt::algorithm>(algorithm_from_name(alg)), n);
  o.set_lower_bounds(*t.lower);
  o.set_upper_bounds(*t.upper);
  o.set_maxeval(maxeval);
  if (remaining > 0) o.set_maxtime(remaining);
  if (local) {
    std::vector<double> step(n);
    for (unsigned i = 0; i < n; ++i)
      step[i] = s.local_step > 0 ? s.local_step : 0.1 * ((*t.upper)[i] - (*t.lower)[i]);
    o.set_initial_step(step);
    if (s.xtol_abs > 0) o.set_xtol_abs(s.xtol_abs);
  } else if (alg.find("MLSL") != std::string::npos) {
    // NLopt 2.7.1 builds MLSL's default local optimizer by copying the outer xtol_abs, which
    // is NULL unless set (a segfault: nlopt issue #461): set it, to 0 (no test)
    o.set_xtol_abs(0.0);
  }
  o.set_min_objective(callback, &t);
  double fx = HUGE_VAL;
  try {
    o.optimize(x, fx);
  } catch (const std::exception&) {  // forced stop, roundoff, invalid arguments, failure: the code says which
  }
  return result_string(o.last_optimize_result());
}

// uniform in [0, 1) from the top 53 bits: the same on every platform
double unit(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace

int algorithm_from_name(const std::string& name) {
  if (name.empty()) return -1;
  return static_cast<int>(nlopt_algorithm_from_string(name.c_str()));
}

std::string algorithm_unusable(const std::string& name, bool local) {
  const int a = algorithm_from_name(name);
  if (a < 0) {
    std::string choices;
    for (const std::string& n : usable_algorithms(local)) choices += (choices.empty() ? "" : ", ") + n;
    return "unknown NLopt algorithm '" + name + "' (usable here: " + choices + ")";
  }
  const std::string desc = nlopt_algorithm_name(static_cast<nlopt_algorithm>(a));
  if (desc.find("NOT COMPILED") != std::string::npos)
    return "NLopt algorithm '" + name + "' is not compiled into this NLopt";
  const bool derivative_free = name.size() > 3 && name[1] == 'N' && name[2] == '_';
  if (!derivative_free)
    return "NLopt algorithm '" + name +
           "' needs gradients or a sub-algorithm: use a derivative-free GN_ or LN_ algorithm";
  if (name.find("AUGLAG") != std::string::npos)
    return "NLopt algorithm '" + name + "' is for constrained problems (needs a sub-algorithm)";
  if (name == "LN_NEWUOA") return "NLopt algorithm 'LN_NEWUOA' ignores bounds: use LN_NEWUOA_BOUND";
  if (local && name[0] != 'L')
    return "NLopt algorithm '" + name + "' is global: the local stage needs an LN_ algorithm";
  return "";
}

std::vector<std::string> usable_algorithms(bool local) {
  std::vector<std::string> v;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* nm = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (nm && algorithm_unusable(nm, local).empty()) v.emplace_back(nm);
  }
  return v;
}

void validate(const SearchSettings& s) {
  if (s.starts < 1) throw ConfigError("starts", "value " + std::to_string(s.starts) + " is below 1");
  if (s.algorithm.empty() && s.local_algorithm.empty())
    throw ConfigError("algorithm", "no algorithm: set algorithm, local_algorithm or both");
  for (const auto& [alg, local] : {std::pair{s.algorithm, false}, std::pair{s.local_algorithm, true}})
    if (!alg.empty()) {
      const std::string why = algorithm_unusable(alg, local);
      if (!why.empty()) throw ConfigError(local ? "local_algorithm" : "algorithm", why);
    }
}

namespace {

// start points, fixed before any thread runs: start 0 at s.x0 (or the centre), the others
// uniform in the bounds from (seed, k)
std::vector<std::vector<double>> start_points(const std::vector<double>& lower, const std::vector<double>& upper,
                                              const DriverSettings& s) {
  const size_t n = lower.size();
  std::vector<std::vector<double>> x0(static_cast<size_t>(s.starts), std::vector<double>(n));
  for (size_t i = 0; i < n; ++i)
    x0[0][i] = s.x0.size() == n ? std::clamp(s.x0[i], lower[i], upper[i]) : 0.5 * (lower[i] + upper[i]);
  for (size_t k = 1; k < x0.size(); ++k) {
    std::mt19937_64 g(static_cast<unsigned long long>(s.seed) * 1000003ULL + k);
    for (size_t i = 0; i < n; ++i) x0[k][i] = lower[i] + unit(g) * (upper[i] - lower[i]);
  }
  return x0;
}

// start k: its global stage, then its local polish from the best point so far
void run_start(int k, Tracker& t, StartResult& r, Clock::time_point t0) {
  const DriverSettings& s = *t.s;
  t.xbuf.assign(r.x0.size(), 0.0);
  t.history.reserve(static_cast<size_t>(std::max(0, s.maxeval)) + static_cast<size_t>(std::max(0, s.local_maxeval)) + 16);
  if (t.stop_requested() || (s.maxtime > 0 && seconds_since(t0) >= s.maxtime)) {
    r.x = r.x0;
    r.f = HUGE_VAL;
    return;
  }
  const auto ts = Clock::now();
  r.ran = true;
  // NLopt's RNG (CRS2, MLSL, ISRES, ESCH, *_RAND) is thread-local in NLopt 2.7 (the
  // library's TLS segment holds the Mersenne Twister state): seed it per start, in this thread
  nlopt::srand(static_cast<unsigned long>(s.seed) * 7919UL + static_cast<unsigned long>(k) + 1UL);
  std::vector<double> x = r.x0;
  if (!s.algorithm.empty()) r.global_result = run_stage(s.algorithm, s.maxeval, false, t, x, t0);
  if (!s.local_algorithm.empty() && !t.stopped) {
    if (!t.best_x.empty()) x = t.best_x;
    r.local_result = run_stage(s.local_algorithm, s.local_maxeval, true, t, x, t0);
  }
  r.x = t.best_x.empty() ? r.x0 : t.best_x;
  r.f = t.best_f;
  r.evaluations = t.evals;
  r.history = std::move(t.history);
  r.wall_time = seconds_since(ts);
}

// the best start (lowest f, then lowest index), the totals and why the search ended
void combine(DriverResult& out) {
  double best = HUGE_VAL;
  double run_best = HUGE_VAL;
  for (size_t k = 0; k < out.starts.size(); ++k) {
    const StartResult& r = out.starts[k];
    out.evaluations += r.evaluations;
    for (double v : r.history) {
      run_best = std::min(run_best, v);
      out.history.push_back(run_best);
    }
    if (r.ran && r.evaluations > 0 && r.f < best) {  // strict: lowest start index wins ties
      best = r.f;
      out.best_start = static_cast<int>(k);
    }
    const std::string& last = r.local_result.empty() ? r.global_result : r.local_result;
    if (last == "MAXTIME_REACHED" || (!r.ran && !out.interrupted && out.error.empty())) out.timed_out = true;
  }
  if (out.best_start >= 0) {
    const StartResult& b = out.starts[static_cast<size_t>(out.best_start)];
    out.x = b.x;
    out.f = b.f;
    out.result = b.local_result.empty() ? b.global_result : b.local_result;
  } else {
    out.x = out.starts[0].x0;
    out.f = HUGE_VAL;
    out.result = "FORCED_STOP";
  }
  if (out.interrupted || !out.error.empty()) out.result = "FORCED_STOP";
}

}  // namespace

namespace {

void check_bounds(const std::vector<double>& lower, const std::vector<double>& upper) {
  const size_t n = lower.size();
  if (n == 0 || upper.size() != n) throw std::invalid_argument("minimize: bad bounds");
  for (size_t i = 0; i < n; ++i)
    if (!(lower[i] < upper[i])) throw std::invalid_argument("minimize: lower bound not below upper");
}

// a result with every start's x0
DriverResult with_starts(const std::vector<double>& lower, const std::vector<double>& upper, const DriverSettings& s) {
  DriverResult out;
  out.starts.resize(static_cast<size_t>(s.starts));
  const std::vector<std::vector<double>> x0 = start_points(lower, upper, s);
  for (size_t k = 0; k < x0.size(); ++k) out.starts[k].x0 = x0[k];
  return out;
}

Tracker tracker(const Objective* f, const DriverSettings& s, const std::vector<double>& lower,
                const std::vector<double>& upper, Shared& shared, size_t k) {
  Tracker t;
  t.f = f;
  t.s = &s;
  t.lower = &lower;
  t.upper = &upper;
  t.shared = &shared;
  t.index = k;
  return t;
}

// one search's state: the bounds and settings checked, every start's x0, the clock
struct SearchState {
  SearchState(const std::vector<double>& lower, const std::vector<double>& upper, const DriverSettings& s)
      : settings(s) {
    check_bounds(lower, upper);
    validate(s);
    out = with_starts(lower, upper, s);
  }
  DriverResult finish() {
    out.wall_time = seconds_since(t0);
    out.error = shared.error;
    out.interrupted = settings.interrupt && settings.interrupt->load();
    combine(out);
    return std::move(out);
  }
  const DriverSettings& settings;
  const Clock::time_point t0 = Clock::now();
  Shared shared;
  DriverResult out;
};

// a round's values from f: one per point, an exception of f itself being every point's error
std::vector<RoundValue> evaluate_round(const RoundObjective& f, const std::vector<std::vector<double>>& xs) {
  std::vector<RoundValue> v;
  try {
    v = f(xs);
    if (v.size() != xs.size()) throw std::logic_error("the round objective returned " + std::to_string(v.size()) +
                                                      " values for " + std::to_string(xs.size()) + " points");
  } catch (...) {
    v.assign(xs.size(), RoundValue{false, 0, std::current_exception()});
  }
  return v;
}

// the evaluator's loop: begin starts up to kRoundStarts live, wait until each live one has
// posted or ended, evaluate the round, record its errors (lowest start first) before any
// start goes on, answer; until no start is live and none is left
void run_rounds(const RoundObjective& f, Gate& gate, Shared& shared, const std::function<void(size_t)>& launch,
                size_t starts) {
  size_t next = 0;
  for (;;) {
    size_t live = gate.wait_idle();
    if (live < static_cast<size_t>(kRoundStarts) && next < starts) {
      for (; live < static_cast<size_t>(kRoundStarts) && next < starts; ++live) launch(next++);
      continue;
    }
    std::vector<size_t> ks;
    std::vector<std::vector<double>> xs;
    gate.posted(ks, xs);
    if (ks.empty()) return;
    std::vector<RoundValue> v = evaluate_round(f, xs);
    for (size_t i = 0; i < ks.size(); ++i)
      if (v[i].error) shared.fail(ks[i], message_of(v[i].error));
    gate.answer(ks, v);
  }
}

}  // namespace

DriverResult minimize(const Objective& f, const std::vector<double>& lower,
                      const std::vector<double>& upper, const DriverSettings& s) {
  SearchState st(lower, upper, s);
#pragma omp parallel for schedule(dynamic, 1) if (s.parallel_starts)
  for (int k = 0; k < s.starts; ++k) {
    Tracker t = tracker(&f, s, lower, upper, st.shared, static_cast<size_t>(k));
    run_start(k, t, st.out.starts[static_cast<size_t>(k)], st.t0);
  }
  return st.finish();
}

DriverResult minimize_rounds(const RoundObjective& f, const std::vector<double>& lower,
                             const std::vector<double>& upper, const DriverSettings& s) {
  SearchState st(lower, upper, s);
  const size_t n = st.out.starts.size();
  Gate gate(n);
  std::vector<std::thread> threads;
  threads.reserve(n);
  const auto body = [&](size_t k) {
    try {
      Tracker t = tracker(nullptr, s, lower, upper, st.shared, k);
      t.gate = &gate;
      run_start(static_cast<int>(k), t, st.out.starts[k], st.t0);
    } catch (...) {
      st.shared.fail(k, current_message());
    }
    gate.end();
  };
  const auto launch = [&](size_t k) {
    gate.begin();
    try {
      threads.emplace_back(body, k);
    } catch (...) {  // no thread: the start does not run, and the search stops
      st.shared.fail(k, current_message());
      gate.end();
    }
  };
  run_rounds(f, gate, st.shared, launch, n);
  for (std::thread& t : threads) t.join();
  return st.finish();
}

DriverResult minimize_rounds_counted(const RoundEvaluation& eval, const std::vector<double>& lower,
                                     const std::vector<double>& upper, const DriverSettings& s, size_t budget,
                                     const EvaluationCount& on_evaluation) {
  size_t done = 0;
  const std::atomic<bool>* interrupt = s.interrupt;
  const StopPredicate stopped = [interrupt] { return interrupt && interrupt->load(); };
  const RoundObjective f = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<RoundValue> v = eval(xs, stopped);
    for (const RoundValue& r : v)
      if (r.evaluated && on_evaluation) on_evaluation(std::min(++done, budget), budget);
    return v;
  };
  return minimize_rounds(f, lower, upper, s);
}

}  // namespace reinit::opt
