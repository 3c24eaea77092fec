// reinit calibrate: model parameters searched so that the gait meets the paper's targets
// (optimizer/calibrate.h, docs/calibration.md). Every evaluation is journalled beside the
// output (OUTPUT.journal); a rerun of the same command resumes, replaying it. SIGINT/SIGTERM
// stop between evaluations (exit 130) with the journal kept.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include <omp.h>

#include "cli/api.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "core/engine/snapshot.h"
#include "core/model/model.h"
#include "optimizer/calibrate.h"
#include "sweep/run/estimate.h"

namespace reinit::cli {

namespace {

struct CalibrateArgs {
  std::string config, out, scenario;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false, dry_run = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// the final stage's cost of one candidate: reinit optimize's budget, each evaluation bounded by a
// walk of the successive pushes' stop.duration from the gait
double successive_cost(const CalibrateConfig& c, const std::vector<double>& x) {
  const SuccessiveTarget& t = c.targets.successive;
  if (t.weight <= 0) return 0;
  Scenario sc = candidate_scenario(c, x);
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  if (!snap.converged) return 0;
  sc.stop = t.stop;
  sc.stop.horizon = -1;
  const RunCost e = timed_run(m, sc, &snap, 1.0);
  const opt::SearchSettings& s = t.optimize.search;
  const double evals = s.starts * ((s.algorithm.empty() ? 0 : s.maxeval) + s.local_maxeval);
  const double par = std::max(1, std::min(omp_get_max_threads(), s.starts));
  double cost = e.wall_s * evals / par;
  if (s.maxtime > 0) cost = std::min(cost, s.maxtime);
  return cost;
}

// --dry-run: the search's budget and one timed evaluation of the start point
int dry_run(const CalibrateConfig& c) {
  const size_t budget = calibrate_budget(c);
  const opt::SearchSettings& s = c.search;
  std::printf("calibrate: %zu parameter(s), %d start(s), global %s (%d) then local %s (%d): at most %zu evaluations\n",
              c.parameters.size(), s.starts, s.algorithm.empty() ? "none" : s.algorithm.c_str(), s.maxeval,
              s.local_algorithm.empty() ? "none" : s.local_algorithm.c_str(), s.local_maxeval, budget);
  std::vector<double> x0;
  for (const CalParam& p : c.parameters) x0.push_back(p.start);
  const auto t0 = std::chrono::steady_clock::now();
  const CandidateEval e = evaluate_candidate(c, x0, false);
  const double one = seconds_since(t0);
  std::printf("start point: objective %s%s; one evaluation %.2f s\n", format_number(e.objective).c_str(),
              e.feasible ? "" : (" (lost: " + e.lost + ")").c_str(), one);
  for (const auto& kv : e.terms.items())
    std::printf("  %s: value %s, penalty %s\n", kv.key().c_str(), kv.value()["value"].dump().c_str(),
                format_number(kv.value()["penalty"].get<double>()).c_str());
  const int threads = omp_get_max_threads();
  const double par = std::max(1, std::min(threads, s.starts));
  double search = one * static_cast<double>(budget) / par;
  if (s.maxtime > 0) search = std::min(search, s.maxtime);
  const SuccessiveTarget& t = c.targets.successive;
  const double finals = (t.weight > 0 ? t.candidates : 1) + 1;
  const double final_stage = finals * (one + successive_cost(c, x0));
  std::printf("estimated wall time with %d thread(s): search %s (an evaluation near the start costs the above; one "
              "whose gait is lost costs less), final stage %s (%g candidates)\n",
              threads, fmt_duration(search).c_str(), fmt_duration(final_stage).c_str(), finals);
  return 0;
}

void print_summary(const Json& j) {
  const Json& r = j["result"];
  std::fprintf(stderr, "reinit: calibrated");
  for (const Json& p : j["parameters"])
    std::fprintf(stderr, " %s = %s", p["name"].get<std::string>().c_str(), format_number(p["value"].get<double>()).c_str());
  std::fprintf(stderr, ": objective %s%s\n", format_number(r["objective"].get<double>()).c_str(),
               r["feasible"].get<bool>() ? "" : " (lost)");
  for (const auto& kv : r["terms"].items())
    std::fprintf(stderr, "reinit:   %s: %s (penalty %s)\n", kv.key().c_str(), kv.value()["value"].dump().c_str(),
                 format_number(kv.value()["penalty"].get<double>()).c_str());
}

int calibrate_command(const CalibrateArgs& a) {
  const CalibrateConfig c = calibrate_config_from_json(read_config(a.config, a.sets));
  omp_set_num_threads(thread_count(a.threads));
  if (a.dry_run) return dry_run(c);
  if (a.out.empty()) throw ConfigError("--output", "a calibration path is required");
  check_file_output(a.out, "--output");
  const std::string journal = a.out + ".journal";
  check_distinct(scenario_inputs(a.config, c.scenario),
                 {{"--output", a.out}, {"--output (its journal)", journal}, {"--scenario", a.scenario}});
  check_writable(a.out, "--output");
  check_writable(a.scenario, "--scenario");
  const StopSignals signals;
  Progress bar("evaluations", "calibrate");
  CalibrateOptions o;
  o.journal = journal;
  o.interrupt = signals.flag();
  if (!a.quiet) {
    o.on_evaluation = [&bar](size_t d, size_t t) { bar(d, t); };
    o.log = [&bar](const std::string& s) {
      bar.end();
      std::fprintf(stderr, "reinit: %s\n", s.c_str());
    };
  }
  CalibrateOutput r = run_calibrate(c, o);
  bar.end();
  if (r.interrupted) return stopped_exit("calibration", journal, "finished evaluations");
  Json doc = metadata();
  doc["config_file"] = utf8_or_escaped(a.config);
  for (auto it = r.json.begin(); it != r.json.end(); ++it) doc[it.key()] = std::move(it.value());
  if (!a.scenario.empty()) write_output(a.scenario, to_json(r.preset).dump(2) + "\n");
  write_finished(doc, a.out, "", "", journal);
  if (!a.quiet) print_summary(doc);
  return 0;
}

}  // namespace

Subcommand add_calibrate(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* sub = app.add_subcommand("calibrate", "Search model parameters so that the gait meets the paper's targets "
                                              "(docs/calibration.md)");
  sub->add_option("config", a->config, "calibration JSON: scenario, parameters, targets, search, evaluation")->required();
  sub->add_option("-o,--output", a->out, "calibration JSON path; its journal is OUTPUT.journal");
  sub->add_option("--scenario", a->scenario, "also write the calibrated scenario here (a plain config for reinit simulate)");
  sub->add_option("--threads", a->threads, "starts run in parallel on this many threads (0 = all cores)");
  sub->add_flag("--dry-run", a->dry_run, "print the budget and one timed evaluation of the start point, run no search");
  sub->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  add_set_option(sub, a->sets);
  return {sub, [a] { return calibrate_command(*a); }};
}

}  // namespace reinit::cli
