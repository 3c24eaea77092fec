// The NLopt search in rounds (opt::minimize_rounds): every start on a thread of its own, the
// points of all starts evaluated together. The same result as the one-point-at-a-time driver
// (opt::minimize) bit for bit, with starts that end at different evaluation counts and more
// starts than run at once; a failing round's error is its lowest start's and every start stops
// after it; an interrupt stops the search with the best so far. The walker optimiser's and the
// policy tuning's searches: the batch engine equals the scalar engine and the one-point driver,
// on 1 and 2 threads, with an evaluation error too.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "optimizer/nlopt_driver.h"
#include "optimizer/optimize.h"
#include "optimizer/policy_tune.h"

using namespace reinit;

namespace {

double rastrigin(const std::vector<double>& x) {
  double v = 10.0 * static_cast<double>(x.size());
  for (double xi : x) v += xi * xi - 10 * std::cos(2 * kPi * xi);
  return v;
}

// a round objective of f, its points on the OpenMP threads
opt::RoundObjective rounds_of(double (*f)(const std::vector<double>&)) {
  return [f](const std::vector<std::vector<double>>& xs) {
    std::vector<opt::RoundValue> v(xs.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < static_cast<int>(xs.size()); ++i) v[static_cast<size_t>(i)] = {true, f(xs[static_cast<size_t>(i)]), nullptr};
    return v;
  };
}

// everything of a search but its timings
void check_same(const opt::DriverResult& a, const opt::DriverResult& b) {
  CHECK(a.x == b.x);
  CHECK(a.f == b.f);
  CHECK(a.best_start == b.best_start);
  CHECK(a.result == b.result);
  CHECK(a.evaluations == b.evaluations);
  CHECK(a.history == b.history);
  CHECK(a.error == b.error);
  CHECK(a.interrupted == b.interrupted);
  REQUIRE(a.starts.size() == b.starts.size());
  for (size_t k = 0; k < a.starts.size(); ++k) {
    INFO("start " << k);
    CHECK(a.starts[k].ran == b.starts[k].ran);
    CHECK(a.starts[k].x0 == b.starts[k].x0);
    CHECK(a.starts[k].x == b.starts[k].x);
    CHECK(a.starts[k].f == b.starts[k].f);
    CHECK(a.starts[k].global_result == b.starts[k].global_result);
    CHECK(a.starts[k].local_result == b.starts[k].local_result);
    CHECK(a.starts[k].evaluations == b.starts[k].evaluations);
    CHECK(a.starts[k].history == b.starts[k].history);
  }
}

// a search's per-start evaluation counts, distinct values
size_t distinct_counts(const opt::DriverResult& r) {
  std::vector<int> n;
  for (const opt::StartResult& s : r.starts)
    if (std::find(n.begin(), n.end(), s.evaluations) == n.end()) n.push_back(s.evaluations);
  return n.size();
}

// a short schedule search: 3 starts, the local stage ending on xtol at different counts; two
// 40 N pushes after BSPs 4 and 5
Json rounds_config() {
  const Json push = Json::parse(R"({"force": 40.0, "duration": 0.1, "onset": {"after": "any_bsp", "index": 4, "delay": 0.15}})");
  Json j = Json::parse(R"({"scenario": {"stop": {"duration": 6.0, "horizon": 5}}, "verify": {"duration": 6.0, "pushes_stop": false},
    "optimize": {"window": {"length": 2}, "lower": -0.3, "upper": 0.1, "maxeval": 10, "local_maxeval": 24,
                 "xtol_abs": 0.01, "local_step": 0.05, "starts": 3, "seed": 2}})");
  j["scenario"]["pushes"] = Json::array({push, push});
  j["scenario"]["pushes"][1]["onset"]["index"] = 5;
  return j;
}

// the walker search's config, objective, settings (as optimize.cpp sets them) and bounds; the
// OpenMP thread count restored at the end
struct WalkerSearch {
  OptimizeConfig c = optimize_config_from_json(rounds_config());
  WalkerObjective obj{c};
  opt::DriverSettings ds;
  std::vector<double> lo = std::vector<double>(2, c.optimize.lower), hi = std::vector<double>(2, c.optimize.upper);
  int saved = omp_get_max_threads();
  WalkerSearch() {
    static_cast<opt::SearchSettings&>(ds) = c.optimize.search;
    ds.bad_value = 4.0;
    ds.x0.assign(2, c.scenario.model.posture.phi_c_normal);
  }
  ~WalkerSearch() { omp_set_num_threads(saved); }
  WalkerSearch(const WalkerSearch&) = delete;
  WalkerSearch& operator=(const WalkerSearch&) = delete;
};

}  // namespace

TEST_CASE("the search in rounds equals the one-point driver bit for bit", "[optimizer][rounds]") {
  opt::DriverSettings s;
  s.starts = 5;
  s.maxeval = 120;
  s.local_maxeval = 200;
  s.xtol_abs = 1e-6;
  s.seed = 4;
  const std::vector<double> lo{-5.0, -5.0}, hi{5.0, 5.0};
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    omp_set_num_threads(threads);
    const opt::DriverResult one = opt::minimize(rastrigin, lo, hi, s);
    REQUIRE(distinct_counts(one) > 1);  // the starts end at different evaluation counts
    check_same(opt::minimize_rounds(rounds_of(rastrigin), lo, hi, s), one);
    // a global stage alone, and a local stage alone
    opt::DriverSettings g = s, l = s;
    g.local_algorithm = "";
    l.algorithm = "";
    check_same(opt::minimize_rounds(rounds_of(rastrigin), lo, hi, g), opt::minimize(rastrigin, lo, hi, g));
    check_same(opt::minimize_rounds(rounds_of(rastrigin), lo, hi, l), opt::minimize(rastrigin, lo, hi, l));
  }
  // more starts than run at once: the next begins as one ends
  s.starts = opt::kRoundStarts + 6;
  s.maxeval = 30;
  s.local_maxeval = 30;
  const opt::DriverResult many = opt::minimize(rastrigin, lo, hi, s);
  check_same(opt::minimize_rounds(rounds_of(rastrigin), lo, hi, s), many);
  omp_set_num_threads(saved);
}

TEST_CASE("a failing round: the lowest start's error, every start stops after it", "[optimizer][rounds]") {
  opt::DriverSettings s;
  s.starts = 4;
  s.maxeval = 100;
  s.local_maxeval = 100;
  int round = 0;
  // round 3 fails at every point but the first
  const opt::RoundObjective f = [&](const std::vector<std::vector<double>>& xs) {
    ++round;
    std::vector<opt::RoundValue> v(xs.size());
    for (size_t i = 0; i < xs.size(); ++i) {
      v[i] = {true, rastrigin(xs[i]), nullptr};
      if (round == 3 && i > 0)
        v[i] = {false, 0, std::make_exception_ptr(std::runtime_error("point " + std::to_string(i) + " of round 3"))};
    }
    return v;
  };
  const opt::DriverResult r = opt::minimize_rounds(f, {-5.0, -5.0}, {5.0, 5.0}, s);
  CHECK(round == 3);
  CHECK(r.error == "point 1 of round 3");
  CHECK(r.result == "FORCED_STOP");
  CHECK(r.starts[0].evaluations == 3);  // its third value came back; it stopped at its fourth call
  for (size_t k = 1; k < r.starts.size(); ++k) CHECK(r.starts[k].evaluations == 2);
  CHECK(r.evaluations == 3 + 2 * 3);
  REQUIRE(r.best_start >= 0);
  CHECK(r.f == rastrigin(r.x));
  // an exception of the round objective itself: every point's error
  const opt::RoundObjective g = [](const std::vector<std::vector<double>>&) -> std::vector<opt::RoundValue> {
    throw std::runtime_error("the round failed");
  };
  const opt::DriverResult q = opt::minimize_rounds(g, {-5.0, -5.0}, {5.0, 5.0}, s);
  CHECK(q.error == "the round failed");
  CHECK(q.evaluations == 0);
  CHECK(q.best_start == -1);
  CHECK(q.result == "FORCED_STOP");
}

TEST_CASE("the search in rounds: an interrupt or an unevaluated point stops it with the best so far", "[optimizer][rounds]") {
  opt::DriverSettings s;
  s.starts = 3;
  s.maxeval = 200;
  s.local_maxeval = 100;
  std::atomic<bool> stop{false};
  s.interrupt = &stop;
  int round = 0;
  const opt::RoundObjective f = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<opt::RoundValue> v(xs.size());
    for (size_t i = 0; i < xs.size(); ++i) v[i] = {true, rastrigin(xs[i]), nullptr};
    if (++round == 6) {  // as SIGINT during the round: its last point is not run
      stop = true;
      v.back().evaluated = false;
    }
    return v;
  };
  const opt::DriverResult r = opt::minimize_rounds(f, {-5.0, -5.0}, {5.0, 5.0}, s);
  CHECK(r.interrupted);
  CHECK(r.error.empty());
  CHECK(r.result == "FORCED_STOP");
  CHECK(r.evaluations == 6 * 3 - 1);
  CHECK(r.starts[2].evaluations == 5);
  REQUIRE(r.best_start >= 0);
  CHECK(r.f == rastrigin(r.x));
}

TEST_CASE("the walker search in rounds: batch equals scalar and the one-point driver, on 1 and 2 threads",
          "[optimizer][rounds][batch]") {
  const WalkerSearch w;
  const WalkerObjective& obj = w.obj;
  omp_set_num_threads(2);
  const opt::DriverResult one = opt::minimize([&](const std::vector<double>& x) { return obj.evaluate(x).objective; },
                                              w.lo, w.hi, w.ds);
  REQUIRE(distinct_counts(one) > 1);
  REQUIRE(one.evaluations > 30);
  // the whole output but its timings and engine name
  const auto out = [&](Engine e) {
    Json j = run_optimize(w.c, nullptr, false, {}, RunEngine{e, 0}).json;
    for (const char* k : {"wall_time_s", "search_wall_time_s", "engine"}) j.erase(k);
    for (Json& st : j["starts"]) st.erase("wall_time_s");
    return j;
  };
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    omp_set_num_threads(threads);
    const Json b = out(Engine::batch);
    if (threads == 1) CHECK(out(Engine::scalar) == b);
    CHECK(b["x"] == Json(one.x));
    CHECK(b["objective"] == Json(one.f));
    CHECK(b["history"] == Json(one.history));
    CHECK(b["evaluations"] == one.evaluations);
    REQUIRE(b["starts"].size() == one.starts.size());
    for (size_t k = 0; k < one.starts.size(); ++k) {
      CHECK(b["starts"][k]["x"] == Json(one.starts[k].x));
      CHECK(b["starts"][k]["evaluations"] == one.starts[k].evaluations);
      CHECK(b["starts"][k]["local_result"] == one.starts[k].local_result);
    }
  }
}

TEST_CASE("the walker search in rounds with an evaluation error: the same with each engine and thread count",
          "[optimizer][rounds][batch]") {
  const WalkerSearch w;
  // the walker's rounds, round 8 failing at every point but the first (start 0's)
  const auto search = [&](Engine e) {
    int round = 0;
    const opt::RoundObjective f = [&](const std::vector<std::vector<double>>& xs) {
      std::vector<opt::RoundValue> v = w.obj.evaluate_round(xs, RunEngine{e, 0});
      if (++round == 8)
        for (size_t i = 1; i < xs.size(); ++i)
          v[i] = {false, 0, std::make_exception_ptr(std::runtime_error("point " + std::to_string(i) + " failed"))};
      return v;
    };
    return opt::minimize_rounds(f, w.lo, w.hi, w.ds);
  };
  omp_set_num_threads(1);
  const opt::DriverResult ref = search(Engine::scalar);
  CHECK(ref.error == "point 1 failed");
  CHECK(ref.result == "FORCED_STOP");
  CHECK(ref.evaluations == 8 + 2 * 7);
  REQUIRE(ref.best_start >= 0);
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    omp_set_num_threads(threads);
    check_same(search(Engine::batch), ref);
    if (threads == 2) check_same(search(Engine::scalar), ref);
  }
}

TEST_CASE("the policy tuning in rounds: batch equals scalar and the one-point driver, on 1 and 2 threads",
          "[optimizer][rounds][policy_tune]") {
  // a linear policy's xd1 gain over 6 realisations of 5 steps, 3 starts
  Json doc = Json::parse(R"({"realisations": 6, "seed": 5, "objective": "mfpt", "tune": {"gains": {"xd1": [-1.5, 1.5]}},
    "optimize": {"algorithm": "GN_CRS2_LM", "maxeval": 6, "local_algorithm": "LN_SBPLX", "local_maxeval": 6,
                 "xtol_abs": 0.05, "starts": 3}})");
  doc["scenario"] = Json::parse(R"({"phi_c_policy": {"type": "linear", "gains": {"xd1": 0.0}}, "stop": {"duration": 8},
    "push_process": {"probability": 0.7, "force": {"uniform": [40, 140]}, "delay": {"uniform": [0.05, 0.25]},
                     "duration": 0.1, "max_steps": 5}})");
  PolicyTuneConfig c = policy_tune_from_json(doc);
  const PolicyObjective obj(c);
  opt::DriverSettings ds;
  static_cast<opt::SearchSettings&>(ds) = c.search;
  ds.x0 = obj.start();
  const opt::DriverResult one = opt::minimize([&](const std::vector<double>& x) { return obj.evaluate(x, 1).objective; },
                                              {-1.5}, {1.5}, ds);
  const auto out = [&](Engine e, int threads) {
    c.engine = e;
    Json j = run_policy_tune(c, threads, nullptr, false, {}).json;
    for (const char* k : {"wall_time_s", "search_wall_time_s"}) j.erase(k);
    for (Json& st : j["starts"]) st.erase("wall_time_s");
    return j;
  };
  const Json ref = out(Engine::scalar, 1);
  CHECK(ref["history"] == Json(one.history));
  CHECK(ref["x"] == Json(one.x));
  CHECK(ref["tuned"]["matches_search"] == true);
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    CHECK(out(Engine::batch, threads) == ref);
  }
}
