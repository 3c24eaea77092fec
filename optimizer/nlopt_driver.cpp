#include "optimizer/nlopt_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <mutex>
#include <random>
#include <stdexcept>

#include <nlopt.hpp>

namespace reinit::opt {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// shared by all starts: the first exception, and the stop request it implies
struct Shared {
  std::atomic<bool> abort{false};
  std::mutex mu;
  std::string error;
};

// one start's evaluation record; the NLopt callback's data
struct Tracker {
  const Objective* f = nullptr;
  const DriverSettings* s = nullptr;
  const std::vector<double>* lower = nullptr;
  const std::vector<double>* upper = nullptr;
  Shared* shared = nullptr;
  nlopt::opt* current = nullptr;  // the stage running now (for force_stop)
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

double callback(unsigned n, const double* x, double* /*grad*/, void* data) {
  Tracker& t = *static_cast<Tracker*>(data);
  if (t.stop_requested()) {
    t.stopped = true;
    t.current->force_stop();
    return HUGE_VAL;
  }
  for (unsigned i = 0; i < n; ++i) t.xbuf[i] = std::clamp(x[i], (*t.lower)[i], (*t.upper)[i]);
  double v;
  try {
    v = (*t.f)(t.xbuf);
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(t.shared->mu);
    if (t.shared->error.empty()) t.shared->error = e.what();
    t.shared->abort = true;
    t.stopped = true;
    t.current->force_stop();
    return HUGE_VAL;
  } catch (...) {
    std::lock_guard<std::mutex> lock(t.shared->mu);
    if (t.shared->error.empty()) t.shared->error = "unknown exception";
    t.shared->abort = true;
    t.stopped = true;
    t.current->force_stop();
    return HUGE_VAL;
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
  t.current = &o;
  double fx = HUGE_VAL;
  try {
    o.optimize(x, fx);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::exception&) {  // invalid arguments, failure: the code says which
  }
  t.current = nullptr;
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

DriverResult minimize(const Objective& f, const std::vector<double>& lower,
                      const std::vector<double>& upper, const DriverSettings& s) {
  const size_t n = lower.size();
  if (n == 0 || upper.size() != n) throw std::invalid_argument("minimize: bad bounds");
  for (size_t i = 0; i < n; ++i)
    if (!(lower[i] < upper[i])) throw std::invalid_argument("minimize: lower bound not below upper");
  if (s.starts < 1) throw std::invalid_argument("minimize: starts < 1");
  if (s.algorithm.empty() && s.local_algorithm.empty())
    throw std::invalid_argument("minimize: no algorithm");
  for (const auto& [alg, local] : {std::pair{s.algorithm, false}, std::pair{s.local_algorithm, true}})
    if (!alg.empty()) {
      const std::string why = algorithm_unusable(alg, local);
      if (!why.empty()) throw std::invalid_argument(why);
    }

  const auto t0 = Clock::now();
  Shared shared;
  DriverResult out;
  out.starts.resize(s.starts);
  const int starts = s.starts;

  // start points, fixed before any thread runs
  for (int k = 0; k < starts; ++k) {
    std::vector<double>& x0 = out.starts[k].x0;
    x0.resize(n);
    if (k == 0) {
      for (size_t i = 0; i < n; ++i)
        x0[i] = s.x0.size() == n ? std::clamp(s.x0[i], lower[i], upper[i]) : 0.5 * (lower[i] + upper[i]);
    } else {
      std::mt19937_64 g(s.seed * 1000003ULL + static_cast<unsigned long long>(k));
      for (size_t i = 0; i < n; ++i) x0[i] = lower[i] + unit(g) * (upper[i] - lower[i]);
    }
  }

#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < starts; ++k) {
    StartResult& r = out.starts[k];
    Tracker t;
    t.f = &f;
    t.s = &s;
    t.lower = &lower;
    t.upper = &upper;
    t.shared = &shared;
    t.xbuf.assign(n, 0.0);
    t.history.reserve(static_cast<size_t>(std::max(0, s.maxeval)) + std::max(0, s.local_maxeval) + 16);
    if (t.stop_requested() || (s.maxtime > 0 && seconds_since(t0) >= s.maxtime)) {
      r.x = r.x0;
      r.f = HUGE_VAL;
      continue;
    }
    const auto ts = Clock::now();
    r.ran = true;
    // NLopt's RNG (CRS2, MLSL, ISRES, ESCH, *_RAND) is thread-local in NLopt 2.7 (the
    // library's TLS segment holds the Mersenne Twister state): seed it per start, in this thread
    nlopt::srand(s.seed * 7919UL + static_cast<unsigned long>(k) + 1UL);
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

  out.wall_time = seconds_since(t0);
  out.error = shared.error;
  out.interrupted = s.interrupt && s.interrupt->load();
  double best = HUGE_VAL;
  double run_best = HUGE_VAL;
  for (int k = 0; k < starts; ++k) {
    const StartResult& r = out.starts[k];
    out.evaluations += r.evaluations;
    for (double v : r.history) {
      run_best = std::min(run_best, v);
      out.history.push_back(run_best);
    }
    if (r.ran && r.evaluations > 0 && r.f < best) {  // strict: lowest start index wins ties
      best = r.f;
      out.best_start = k;
    }
    const std::string& last = r.local_result.empty() ? r.global_result : r.local_result;
    if (last == "MAXTIME_REACHED" || (!r.ran && !out.interrupted && out.error.empty()))
      out.timed_out = true;
  }
  if (out.best_start >= 0) {
    const StartResult& b = out.starts[out.best_start];
    out.x = b.x;
    out.f = b.f;
    out.result = b.local_result.empty() ? b.global_result : b.local_result;
  } else {
    out.x = out.starts[0].x0;
    out.f = HUGE_VAL;
    out.result = "FORCED_STOP";
  }
  if (out.interrupted || !out.error.empty()) out.result = "FORCED_STOP";
  return out;
}

}  // namespace reinit::opt
