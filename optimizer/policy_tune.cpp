#include "optimizer/policy_tune.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/engine/drive.h"
#include "core/engine/report.h"
#include "core/engine/snapshot.h"
#include "core/io/error.h"
#include "core/model/model.h"
#include "sweep/run/batch.h"

namespace reinit {

namespace {

const char* const kTopKeys[] = {"scenario", "realisations", "seed", "objective", "tune", "optimize"};

// [lower, upper] with lower < upper inside [lo, hi]
void read_bounds(const Json& e, const std::string& at, double lo, double hi, const char* unit, TuneParameter& p) {
  if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
    throw ConfigError(at, "expected bounds [lower, upper] (two numbers), got " + e.dump());
  p.lower = e[0].get<double>();
  p.upper = e[1].get<double>();
  if (!(p.lower < p.upper))
    throw ConfigError(at, "lower bound " + format_number(p.lower) + " is not below the upper " + format_number(p.upper));
  if (p.lower < lo || p.upper > hi)
    throw ConfigError(at, "bounds [" + format_number(p.lower) + ", " + format_number(p.upper) + "] out of range [" +
                              format_number(lo) + ", " + format_number(hi) + "] " + unit);
}

// the scenario with realisations and seed, read as reinit mfpt reads its config
MfptConfig mfpt_part(const Json& doc) {
  if (!doc.contains("scenario")) throw ConfigError("scenario", "missing: the scenario with a push_process and a phi_c_policy");
  const Json& sc = doc["scenario"];
  if (!sc.is_object()) throw ConfigError("scenario", "expected an object, got " + json_type_name(sc));
  for (const char* k : {"realisations", "seed"})
    if (sc.contains(k)) throw ConfigError(std::string("scenario.") + k, "give it at the top level of the optimize config");
  Json m = sc;
  for (const char* k : {"realisations", "seed"})
    if (doc.contains(k)) m[k] = doc[k];
  try {
    return mfpt_from_json(m);
  } catch (const ConfigError& e) {
    if (e.path() == "realisations" || e.path() == "seed") throw;
    throw ConfigError("scenario." + e.path(), e.message());
  }
}

std::string observable_names() {
  std::string s;
  for (const ObservableName& o : kObservables) s += (s.empty() ? "" : ", ") + std::string(o.name);
  return s;
}

std::vector<TuneParameter> linear_params(const Json& t) {
  if (t.contains("phi_c")) throw ConfigError("tune.phi_c", "the scenario's phi_c_policy is linear: tune its gains (tune.gains)");
  if (!t.contains("gains") || !t["gains"].is_object() || t["gains"].empty())
    throw ConfigError("tune.gains", "expected an object of observable: [lower, upper], e.g. {\"xd1\": [-2, 2]}");
  std::vector<TuneParameter> ps;
  for (auto it = t["gains"].begin(); it != t["gains"].end(); ++it) {
    TuneParameter p;
    p.name = "gains." + it.key();
    p.index = -1;
    for (int j = 0; j < kPolicyObservables; ++j)
      if (it.key() == kObservables[j].name) p.index = j;
    if (p.index < 0) throw ConfigError("tune.gains." + it.key(), "unknown observable (one of " + observable_names() + ")");
    read_bounds(it.value(), "tune.gains." + it.key(), -1e6, 1e6, kObservables[p.index].gain_unit, p);
    ps.push_back(p);
  }
  return ps;
}

std::vector<TuneParameter> table_params(const Json& t, const PhiPolicy& pol) {
  if (t.contains("gains")) throw ConfigError("tune.gains", "the scenario's phi_c_policy is a table: tune its values (tune.phi_c)");
  if (!t.contains("phi_c")) throw ConfigError("tune.phi_c", "missing: the bounds [lower, upper] of every table value [rad]");
  TuneParameter b;
  read_bounds(t["phi_c"], "tune.phi_c", -kPi / 2, kPi / 2, "rad", b);
  std::vector<TuneParameter> ps;
  for (size_t i = 0; i < pol.phi_c.size(); ++i) {
    TuneParameter p = b;
    p.name = "phi_c[" + std::to_string(i) + "]";
    p.index = static_cast<int>(i);
    ps.push_back(p);
  }
  return ps;
}

std::vector<TuneParameter> tune_params(const Json& t, const PhiPolicy& pol) {
  if (!t.is_object())
    throw ConfigError("tune", "expected an object ({\"gains\": {...}} or {\"phi_c\": [lower, upper]}), got " + json_type_name(t));
  for (auto it = t.begin(); it != t.end(); ++it)
    if (it.key() != "gains" && it.key() != "phi_c" && it.key().rfind('_', 0) != 0)
      throw ConfigError("tune." + it.key(), "unknown key (tune has gains, for a linear policy, or phi_c, for a table)");
  if (pol.type == PolicyType::linear) return linear_params(t);
  if (pol.type == PolicyType::table) return table_params(t, pol);
  throw ConfigError("scenario.phi_c_policy.type", "value none: tuning needs a table or linear phi_c_policy in the scenario");
}

TuneObjective read_objective(const Json& doc) {
  if (!doc.contains("objective")) return TuneObjective::mfpt;
  const Json& o = doc["objective"];
  if (o == "survival") return TuneObjective::survival;
  if (o == "mfpt") return TuneObjective::mfpt;
  throw ConfigError("objective", "expected \"survival\" or \"mfpt\" for a policy, got " + o.dump());
}

opt::SearchSettings read_search(const Json& doc) {
  opt::SearchSettings s = tune_search_defaults();
  if (doc.contains("optimize")) {
    JsonReader r(doc["optimize"], "optimize");
    opt::visit_fields(s, r);
    r.finish();
  }
  try {
    opt::validate(s);
  } catch (const ConfigError& e) {
    throw ConfigError("optimize." + e.path(), e.message());
  }
  return s;
}

}  // namespace

opt::SearchSettings tune_search_defaults() {
  opt::SearchSettings s;
  s.algorithm = "GN_CRS2_LM";
  s.maxeval = 60;
  s.local_algorithm = "LN_SBPLX";
  s.local_maxeval = 40;
  s.starts = 1;
  return s;
}

bool is_policy_tune(const Json& doc) { return doc.is_object() && doc.contains("tune"); }

PolicyTuneConfig policy_tune_from_json(const Json& doc) {
  if (!doc.is_object()) throw ConfigError("(top level)", "expected an object, got " + json_type_name(doc));
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key().rfind('_', 0) != 0 && std::none_of(std::begin(kTopKeys), std::end(kTopKeys), [&](const char* k) { return it.key() == k; }))
      throw ConfigError(it.key(), "unknown key (a policy tuning config has scenario, realisations, seed, objective, tune, optimize)");
  PolicyTuneConfig c;
  c.mfpt = mfpt_part(doc);
  c.params = tune_params(doc["tune"], c.mfpt.sc.phi_c_policy);
  if (c.params.empty()) throw ConfigError("scenario.phi_c_policy.phi_c", "the table has no values to tune");
  c.objective = read_objective(doc);
  c.search = read_search(doc);
  c.echo = Json{{"scenario", doc["scenario"]},
                {"realisations", c.mfpt.realisations},
                {"seed", c.mfpt.seed},
                {"objective", c.objective == TuneObjective::mfpt ? "mfpt" : "survival"},
                {"tune", doc["tune"]},
                {"optimize", to_json(c.search)}};
  return c;
}

// ---- the objective

PolicyObjective::PolicyObjective(const PolicyTuneConfig& c) : cfg_(c), model_(make_model(c.mfpt.sc.model)) {
  snap_ = make_snapshot(model_, cfg_.mfpt.sc);
  if (!snap_.converged) throw std::runtime_error("no steady gait: the walk to the snapshot did not converge");
  prepared_ = cfg_.mfpt.sc.phi_c_policy;
  prepare_policy(prepared_, model_, snap_, cfg_.mfpt.sc.dt);
}

std::vector<double> PolicyObjective::start() const {
  std::vector<double> x;
  for (const TuneParameter& p : cfg_.params) {
    const double v = prepared_.type == PolicyType::linear ? prepared_.gains.k[p.index] : prepared_.phi_c[p.index];
    x.push_back(std::clamp(v, p.lower, p.upper));
  }
  return x;
}

PhiPolicy PolicyObjective::policy(const std::vector<double>& x) const {
  PhiPolicy p = prepared_;
  for (size_t i = 0; i < cfg_.params.size(); ++i) {
    const int k = cfg_.params[i].index;
    (p.type == PolicyType::linear ? p.gains.k[k] : p.phi_c[static_cast<size_t>(k)]) = x.at(i);
  }
  return p;
}

TuneEvaluation PolicyObjective::evaluate(const std::vector<double>& x, int threads) const {
  MfptConfig c = cfg_.mfpt;
  c.sc.phi_c_policy = policy(x);
  SweepOptions opt;
  opt.threads = threads;
  opt.engine = cfg_.engine;
  return scored(run_mfpt(c, opt, model_, snap_).records);
}

TuneEvaluation PolicyObjective::scored(std::vector<MfptRecord> records) const {
  TuneEvaluation e;
  e.records = std::move(records);
  const int K = cfg_.mfpt.sc.push_process.max_steps;
  e.estimates = mfpt_estimates(e.records, K);
  const double rmst = e.estimates["mfpt_steps"]["estimate"].get<double>();
  if (cfg_.objective == TuneObjective::mfpt) {
    e.objective = -rmst;
  } else {  // the fraction fallen; ties broken by the mean steps, never across a survivor
    const double R = static_cast<double>(e.records.size());
    const double walking = static_cast<double>(e.estimates["fall_classes"]["walking"].get<int>());
    e.objective = (1.0 - walking / R) + (1.0 - std::clamp(rmst / K, 0.0, 1.0)) / (2.0 * R);
  }
  return e;
}

std::vector<opt::RoundValue> PolicyObjective::evaluate_round(const std::vector<std::vector<double>>& xs, int threads,
                                                             const std::function<bool()>& stop) const {
  const size_t R = static_cast<size_t>(cfg_.mfpt.realisations), n = xs.size();
  std::vector<MfptConfig> point(n, cfg_.mfpt);  // as run_mfpt prepares each point's policy
  for (size_t i = 0; i < n; ++i) {
    point[i].sc.phi_c_policy = policy(xs[i]);
    prepare_policy(point[i].sc.phi_c_policy, model_, snap_, point[i].sc.dt);
  }
  std::vector<std::vector<MfptRecord>> recs(n, std::vector<MfptRecord>(R));
  std::vector<size_t> ran(n, 0), first_at(n, R);
  std::vector<opt::RoundValue> v(n);
  stream_scenarios(
      model_, n * R, [&](size_t k) { return realisation_scenario(point[k / R], static_cast<int>(k % R)); }, &snap_,
      threads, RunEngine{cfg_.engine, 0},
      [&](size_t k, const RunResult* r, std::exception_ptr err) {
        const size_t i = k / R, j = k % R;
        if (r) recs[i][j] = mfpt_record(static_cast<int>(j), *r), ++ran[i];
        if (err && j < first_at[i]) v[i].error = err, first_at[i] = j;
      },
      stop);
  for (size_t i = 0; i < n; ++i)
    if (!v[i].error && ran[i] == R) v[i].evaluated = true, v[i].value = scored(std::move(recs[i])).objective;
  return v;
}

Json PolicyObjective::mfpt_config(const std::vector<double>& x) const {
  Json j = cfg_.echo["scenario"];
  Json p = to_json(policy(x));
  if (p["type"] == "linear") p.erase("impulse"), p.erase("phase"), p.erase("phi_c");
  if (p["type"] == "table") p.erase("gains");
  j["phi_c_policy"] = p;
  j["realisations"] = cfg_.mfpt.realisations;
  j["seed"] = cfg_.mfpt.seed;
  return j;
}

// ---- the run

size_t tune_evaluation_budget(const PolicyTuneConfig& c) {
  const opt::SearchSettings& s = c.search;
  const size_t global = s.algorithm.empty() ? 0 : static_cast<size_t>(s.maxeval);
  const size_t local = s.local_algorithm.empty() ? 0 : static_cast<size_t>(s.local_maxeval);
  return static_cast<size_t>(s.starts) * (global + local);
}

namespace {

Json evaluation_json(const PolicyObjective& obj, const std::vector<double>& x, const TuneEvaluation& e) {
  Json j = {{"x", x}, {"objective", e.objective}, {"policy", obj.mfpt_config(x)["phi_c_policy"]}};
  j.update(e.estimates);
  j["walking"] = e.estimates["fall_classes"]["walking"];
  Json recs = Json::array();
  for (const MfptRecord& r : e.records) recs.push_back(record_to_json(r));
  j["records"] = std::move(recs);
  return j;
}

// realisation by realisation (the same pushes): which of the two walked more steps
Json paired(const std::vector<MfptRecord>& a, const std::vector<MfptRecord>& b) {
  int longer = 0, shorter = 0, equal = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i].steps > b[i].steps) ++longer;
    else if (a[i].steps < b[i].steps) ++shorter;
    else ++equal;
  }
  return Json{{"tuned_longer", longer}, {"baseline_longer", shorter}, {"equal", equal}};
}

opt::DriverResult tune_search(const PolicyTuneConfig& c, const PolicyObjective& obj, const std::vector<double>& x0,
                              int threads, const std::atomic<bool>* interrupt, const EvaluationProgress& on_evaluation) {
  opt::DriverSettings ds;
  static_cast<opt::SearchSettings&>(ds) = c.search;
  ds.x0 = x0;
  ds.interrupt = interrupt;
  std::vector<double> lo, hi;
  for (const TuneParameter& p : c.params) lo.push_back(p.lower), hi.push_back(p.upper);
  // a round: the realisations of every start's point as one list on all threads
  const auto round = [&](const std::vector<std::vector<double>>& xs, const opt::StopPredicate& stopped) {
    return obj.evaluate_round(xs, threads, stopped);
  };
  return opt::minimize_rounds_counted(round, lo, hi, ds, tune_evaluation_budget(c), on_evaluation);
}

}  // namespace

PolicyTuneOutput run_policy_tune(const PolicyTuneConfig& c, int threads, const std::atomic<bool>* interrupt,
                                 bool progress, const EvaluationProgress& on_evaluation) {
  const auto t0 = std::chrono::steady_clock::now();
  const PolicyObjective obj(c);
  const std::vector<double> x0 = obj.start();
  const TuneEvaluation base = obj.evaluate(x0, threads);
  if (progress)
    std::fprintf(stderr, "reinit: the starting policy: objective %.6g, MFPT %.4g steps, %d of %d walking\n", base.objective,
                 base.estimates["mfpt_steps"]["estimate"].get<double>(), base.estimates["fall_classes"]["walking"].get<int>(),
                 c.mfpt.realisations);
  const opt::DriverResult res = tune_search(c, obj, x0, threads, interrupt, on_evaluation);
  if (progress)
    std::fprintf(stderr, "reinit: %s after %d evaluations in %.1f s, best objective %.6g\n", res.result.c_str(),
                 res.evaluations, res.wall_time, res.f);
  const TuneEvaluation best = obj.evaluate(res.x, threads);  // run again: the reported one
  PolicyTuneOutput out;
  out.interrupted = res.interrupted;
  out.error = res.error;
  out.found = obj.mfpt_config(res.x);
  Json j;
  j["mode"] = "policy";
  j["objective_kind"] = c.objective == TuneObjective::mfpt ? "mfpt" : "survival";
  Json params = Json::array();
  for (size_t i = 0; i < c.params.size(); ++i)
    params.push_back({{"name", c.params[i].name}, {"lower", c.params[i].lower}, {"upper", c.params[i].upper},
                      {"start", x0[i]}, {"tuned", res.x[i]}});
  j["parameters"] = params;
  j["x"] = res.x;
  j["objective"] = num_or_null(res.f);
  j["policy"] = out.found["phi_c_policy"];
  j["baseline"] = evaluation_json(obj, x0, base);
  j["tuned"] = evaluation_json(obj, res.x, best);
  j["tuned"]["matches_search"] = res.best_start >= 0 && best.objective == res.f;
  j["paired"] = paired(best.records, base.records);
  search_json(res, j);
  j["search_wall_time_s"] = res.wall_time;
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["history"] = res.history;
  j["config"] = c.echo;
  out.json = std::move(j);
  return out;
}

}  // namespace reinit
