// reinit calibrate's run: the multi-start NLopt search over the unit cube of the parameters,
// every evaluation appended to a journal that a rerun replays (the objective is deterministic,
// so NLopt retraces the same points and the result is the one an uninterrupted run gives), then
// the final stage on the best points (optimizer/calibrate.h, docs/calibration.md).
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <map>
#include <memory>
#include <mutex>

#include "core/engine/report.h"
#include "core/io/error.h"
#include "optimizer/calibrate.h"
#include "sweep/store/journal.h"

namespace reinit {

namespace {

std::vector<double> to_x(const CalibrateConfig& c, const std::vector<double>& u) {
  std::vector<double> x(u.size());
  for (size_t i = 0; i < u.size(); ++i) {
    const CalParam& p = c.parameters.at(i);
    x[i] = p.lower + u[i] * (p.upper - p.lower);
  }
  return x;
}

std::vector<double> to_u(const CalibrateConfig& c, const std::vector<double>& x) {
  std::vector<double> u(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const CalParam& p = c.parameters.at(i);
    u[i] = std::clamp((x[i] - p.lower) / (p.upper - p.lower), 0.0, 1.0);
  }
  return u;
}

// the exact bits of a point: the journal's key
std::string bits_key(const std::vector<double>& u) {
  std::string k;
  for (double v : u) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016" PRIx64 " ", b);
    k += buf;
  }
  return k;
}

// the point whose bits_key is k; false when k is not one
bool from_bits_key(const std::string& k, size_t n, std::vector<double>& u) {
  u.clear();
  std::istringstream in(k);
  std::string word;
  while (in >> word) {
    if (word.size() != 16 || word.find_first_not_of("0123456789abcdef") != std::string::npos) return false;
    const uint64_t b = std::stoull(word, nullptr, 16);
    double v;
    std::memcpy(&v, &b, sizeof v);
    u.push_back(v);
  }
  return u.size() == n && bits_key(u) == k;
}

// "" or why a journal entry cannot be an evaluation of this calibration: another stage, a point
// outside the unit box or whose parameters are not its own, an objective no evaluation gives
std::string entry_problem(const CalibrateConfig& c, const Json& e) {
  if (!e.is_object() || !e.contains("stage") || !e.contains("u_bits") || !e.contains("x") || !e.contains("eval"))
    return "not an evaluation (stage, u_bits, x, eval)";
  if (e["stage"] != "search" && e["stage"] != "final") return "unknown stage " + e["stage"].dump();
  std::vector<double> u;
  if (!e["u_bits"].is_string() || !from_bits_key(e["u_bits"].get<std::string>(), c.parameters.size(), u))
    return "u_bits is not a point of " + std::to_string(c.parameters.size()) + " parameters";
  for (double v : u)
    if (!(v >= 0.0 && v <= 1.0)) return "a point outside the search box";
  if (e["x"] != Json(to_x(c, u))) return "x is not the parameters of its point";
  const Json& ev = e["eval"];
  if (!ev.is_object() || !ev.contains("objective") || !ev["objective"].is_number()) return "eval has no objective";
  const double f = ev["objective"].get<double>();
  if (!(f >= 0.0) || !std::isfinite(f)) return "objective " + format_number(f) + " below 0 (a sum of penalties)";
  // the objective is the sum of its terms' penalties (summed in the terms' order), or the
  // infeasible value of a lost candidate
  double sum = 0;
  if (ev.contains("terms") && ev["terms"].is_object())
    for (const auto& kv : ev["terms"].items())
      if (kv.value().is_object() && kv.value().contains("penalty") && kv.value()["penalty"].is_number())
        sum += kv.value()["penalty"].get<double>();
  if (f != sum && f != c.evaluation.infeasible)
    return "objective " + format_number(f) + " is neither its terms' sum " + format_number(sum) + " nor the infeasible value";
  return "";
}

// the evaluations of this config: read back from the journal, appended as they finish
class EvaluationJournal {
 public:
  EvaluationJournal(const std::string& path, const Json& key, const CalibrateConfig& c) : path_(path) {
    if (path_.empty()) return;
    const std::vector<Json> entries =
        journal_io::checked_entries(path_, "calibrate_journal", key, "not this calibration's journal");
    for (size_t k = 0; k < entries.size(); ++k) {
      const std::string bad = entry_problem(c, entries[k]);
      if (!bad.empty())
        throw ConfigError(path_, "line " + std::to_string(k + 2) + ": " + bad + ": remove that line to evaluate it again");
      const Json& e = entries[k];
      done_[e["stage"].get<std::string>() + e["u_bits"].get<std::string>()] = e["eval"];
    }
    lock_ = std::make_unique<journal_io::Lock>(path_, "calibrate");
  }
  // the journalled evaluation of u at this stage, or null
  Json find(const std::string& stage, const std::vector<double>& u) {
    const std::lock_guard<std::mutex> lock(mu_);
    const auto it = done_.find(stage + bits_key(u));
    if (it == done_.end()) return nullptr;
    ++replayed_;
    return it->second;
  }
  void add(const std::string& stage, const std::vector<double>& u, const std::vector<double>& x, const Json& eval) {
    const std::lock_guard<std::mutex> lock(mu_);
    done_[stage + bits_key(u)] = eval;
    if (path_.empty()) return;
    std::ofstream o(path_, std::ios::app);
    o << journal_io::checked_line(Json{{"stage", stage}, {"u_bits", bits_key(u)}, {"x", x}, {"eval", eval}});
    o.flush();
    if (!o) throw std::runtime_error("cannot append to the journal '" + path_ + "'");
  }
  size_t replayed() const { return replayed_; }
  // every evaluation of a stage, in the order of its points' bits (the same on any thread count)
  std::vector<Json> all(const std::string& stage) {
    const std::lock_guard<std::mutex> lock(mu_);
    std::vector<Json> v;
    for (const auto& [k, e] : done_)
      if (k.rfind(stage, 0) == 0) v.push_back(e);
    return v;
  }

 private:
  std::string path_;
  std::unique_ptr<journal_io::Lock> lock_;  // held while the run appends
  std::mutex mu_;
  std::map<std::string, Json> done_;
  size_t replayed_ = 0;
};

Json eval_json(const CandidateEval& e) {
  return Json{{"objective", e.objective}, {"feasible", e.feasible}, {"lost", e.lost.empty() ? Json(nullptr) : Json(e.lost)},
              {"gait", e.gait}, {"terms", e.terms}};
}

// a candidate's evaluation at a stage ("search" or "final"), from the journal or run and added;
// an exception of the walker (none is expected) makes the candidate lost, not the run
Json evaluate(const CalibrateConfig& c, EvaluationJournal& jr, const std::string& stage, const std::vector<double>& u) {
  Json j = jr.find(stage, u);
  if (!j.is_null()) return j;
  const std::vector<double> x = to_x(c, u);
  try {
    j = eval_json(evaluate_candidate(c, x, stage == "final"));
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& ex) {
    CandidateEval e;
    e.objective = c.evaluation.infeasible;
    e.lost = std::string("the evaluation failed: ") + ex.what();
    j = eval_json(e);
  }
  j["x"] = x;
  jr.add(stage, u, x, j);
  return j;
}

opt::DriverResult search(const CalibrateConfig& c, EvaluationJournal& jr, const CalibrateOptions& o) {
  const size_t n = c.parameters.size();
  opt::DriverSettings ds;
  static_cast<opt::SearchSettings&>(ds) = c.search;
  ds.bad_value = c.evaluation.infeasible;
  std::vector<double> x0(n);
  for (size_t i = 0; i < n; ++i) x0[i] = c.parameters[i].start;
  ds.x0 = to_u(c, x0);
  ds.interrupt = o.interrupt;
  std::mutex mu;
  size_t done = 0;
  const size_t budget = calibrate_budget(c);
  const auto f = [&](const std::vector<double>& u) {
    const double v = evaluate(c, jr, "search", u)["objective"].get<double>();
    if (o.on_evaluation) {
      const std::lock_guard<std::mutex> lock(mu);
      o.on_evaluation(std::min(++done, budget), budget);
    }
    return v;
  };
  return opt::minimize(f, std::vector<double>(n, 0.0), std::vector<double>(n, 1.0), ds);
}

// the final stage's points: each start's best, distinct, feasible, best first (ties: lower start)
std::vector<std::vector<double>> finalists(const CalibrateConfig& c, const opt::DriverResult& r) {
  std::vector<size_t> order;
  for (size_t k = 0; k < r.starts.size(); ++k)
    if (r.starts[k].ran && r.starts[k].evaluations > 0 && r.starts[k].f < c.evaluation.infeasible) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return r.starts[a].f < r.starts[b].f; });
  const size_t want = c.targets.successive.weight > 0 ? static_cast<size_t>(c.targets.successive.candidates) : 1;
  std::vector<std::vector<double>> out;
  for (size_t k : order) {
    if (out.size() >= want) break;
    if (std::find(out.begin(), out.end(), r.starts[k].x) == out.end()) out.push_back(r.starts[k].x);
  }
  return out;
}

Json search_json(const opt::DriverResult& r, const CalibrateConfig& c) {
  Json starts = Json::array();
  for (const opt::StartResult& s : r.starts)
    starts.push_back({{"ran", s.ran}, {"x0", to_x(c, s.x0)}, {"x", to_x(c, s.x)}, {"objective", num_or_null(s.f)},
                      {"global_result", s.global_result.empty() ? Json(nullptr) : Json(s.global_result)},
                      {"local_result", s.local_result.empty() ? Json(nullptr) : Json(s.local_result)},
                      {"evaluations", s.evaluations}});
  return Json{{"result", r.result}, {"evaluations", r.evaluations}, {"best_start", r.best_start},
              {"objective", num_or_null(r.f)}, {"starts", starts}, {"history", r.history}};
}

// each search evaluation in brief: the point, the objective and each term's value and penalty
Json evaluations_json(EvaluationJournal& jr) {
  Json a = Json::array();
  for (const Json& e : jr.all("search")) {
    Json terms = Json::object();
    for (const auto& kv : e["terms"].items())
      terms[kv.key()] = {{"value", kv.value()["value"]}, {"penalty", kv.value()["penalty"]}};
    a.push_back({{"x", e["x"]}, {"objective", e["objective"]}, {"lost", e["lost"]}, {"terms", std::move(terms)}});
  }
  return a;
}

Json parameters_json(const CalibrateConfig& c, const std::vector<double>& x) {
  Json a = Json::array();
  for (size_t i = 0; i < c.parameters.size(); ++i) {
    const CalParam& p = c.parameters[i];
    a.push_back({{"name", p.name}, {"path", p.path}, {"scale", p.scale}, {"value", x[i]}, {"lower", p.lower},
                 {"upper", p.upper}, {"start", p.start}});
  }
  return a;
}

}  // namespace

size_t calibrate_budget(const CalibrateConfig& c) {
  const opt::SearchSettings& s = c.search;
  const size_t g = s.algorithm.empty() ? 0 : static_cast<size_t>(s.maxeval);
  const size_t l = s.local_algorithm.empty() ? 0 : static_cast<size_t>(s.local_maxeval);
  return static_cast<size_t>(s.starts) * (g + l);
}

CalibrateOutput run_calibrate(const CalibrateConfig& c, const CalibrateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  EvaluationJournal jr(o.journal, calibrate_config_to_json(c), c);
  CalibrateOutput out;
  const auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  const opt::DriverResult res = search(c, jr, o);
  if (res.interrupted || (o.interrupt && o.interrupt->load())) {
    out.interrupted = true;
    return out;
  }
  if (!res.error.empty()) throw std::runtime_error("the calibration's objective failed: " + res.error);
  log("search: " + res.result + " after " + std::to_string(res.evaluations) + " evaluations, best objective " +
      format_number(res.f));
  std::vector<std::vector<double>> fin = finalists(c, res);
  const std::vector<double> u0 = res.starts[0].x0;
  Json finals = Json::array();
  size_t best = 0;
  double best_f = HUGE_VAL;
  for (size_t i = 0; i < fin.size(); ++i) {
    if (o.interrupt && o.interrupt->load()) {
      out.interrupted = true;
      return out;
    }
    log("final stage: candidate " + std::to_string(i + 1) + " of " + std::to_string(fin.size()));
    Json e = evaluate(c, jr, c.targets.successive.weight > 0 ? "final" : "search", fin[i]);
    const double f = e["objective"].get<double>();
    if (f < best_f) best_f = f, best = i;
    finals.push_back({{"x", to_x(c, fin[i])}, {"search_objective", e["objective"]}, {"eval", std::move(e)}});
  }
  log("the start point, for comparison");
  const Json start = evaluate(c, jr, c.targets.successive.weight > 0 ? "final" : "search", u0);
  Json j;
  j["format"] = "reinit-calibration";
  const std::vector<double> xb = fin.empty() ? to_x(c, u0) : to_x(c, fin[best]);
  j["found"] = !fin.empty();
  j["parameters"] = parameters_json(c, xb);
  j["x"] = xb;
  j["result"] = fin.empty() ? start : finals[best]["eval"];
  j["start_point"] = {{"x", to_x(c, u0)}, {"eval", start}};
  j["final_stage"] = finals;
  j["search"] = search_json(res, c);
  j["evaluations"] = evaluations_json(jr);
  out.preset = candidate_scenario(c, xb);
  j["scenario"] = to_json(out.preset);
  out.replayed = jr.replayed();
  j["run"] = {{"evaluations_cached", out.replayed},
              {"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  j["config"] = calibrate_config_to_json(c);
  out.json = std::move(j);
  return out;
}

}  // namespace reinit
