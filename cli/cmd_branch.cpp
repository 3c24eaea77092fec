// reinit branch: the steady gait followed along one model parameter (docs/stability.md)
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/progress.h"
#include "core/engine/snapshot_io.h"
#include "sweep/boundary/branch.h"
#include "sweep/store/journal.h"

namespace reinit::cli {

namespace {

struct BranchArgs {
  std::string config, out, param;
  double from = 0, to = 0;
  int steps = 0;
  double duration = 10.0;
  CLI::Option* phase_opt = nullptr;
  double critical_phase = 0.5, critical_max = 400, critical_tolerance = 1, critical_duration = 0.1;
};

BranchSpec spec_of(const BranchArgs& a) {
  BranchSpec s;
  s.param = parse_field_path(a.param, "--param");
  s.from = a.from, s.to = a.to, s.steps = a.steps;
  s.summary_duration = a.duration;
  s.critical = a.phase_opt && a.phase_opt->count() > 0;
  s.critical_phase = a.critical_phase;
  s.critical_max = a.critical_max, s.critical_tolerance = a.critical_tolerance;
  s.critical_duration = a.critical_duration;
  return s;
}

// what a journal must match to be resumed
Json run_key(const Scenario& base, const BranchSpec& s) {
  Json k{{"param", s.param.text}, {"from", s.from}, {"to", s.to}, {"steps", s.steps}, {"duration", s.summary_duration},
         {"config", to_json(base)}};
  if (s.critical)
    k["critical"] = {{"phase", s.critical_phase}, {"max", s.critical_max}, {"tolerance", s.critical_tolerance},
                     {"duration", s.critical_duration}};
  return k;
}

struct Journalled {
  std::vector<Json> rows;
  std::vector<Json> snaps;  // the "snapshot" block of each row (null when lost)
};

// the finished values of an interrupted run of the same branch; a torn last line is dropped
Journalled read_journal(const std::string& path, const Json& key) {
  Journalled j;
  for (const std::string& line : journal_io::keyed_lines(path, "branch_journal", key, "not this branch run's journal")) {
    try {
      Json e = Json::parse(line);
      if (e.at("index").get<size_t>() != j.rows.size()) break;
      j.rows.push_back(e.at("row"));
      j.snaps.push_back(e.at("snapshot"));
    } catch (const Json::exception&) {
      break;
    }
  }
  return j;
}

void append_journal(const std::string& path, const Json& e) {
  std::ofstream o(path, std::ios::app);
  o << e.dump() << "\n";
  o.flush();
  if (!o) throw std::runtime_error("cannot append to the journal '" + path + "'");
}

void print_value(const BranchSpec& s, const Json& row) {
  std::fprintf(stderr, "reinit: %s = %g: ", s.param.text.c_str(), row["value"].get<double>());
  if (row.contains("walking") && row["walking"].contains("speed"))
    std::fprintf(stderr, "speed %.3f m/s, ", row["walking"]["speed"].get<double>());
  if (row.contains("stability") && row["stability"].contains("dominant_modulus"))
    std::fprintf(stderr, "|mu| %.4f, ", row["stability"]["dominant_modulus"].get<double>());
  if (row.contains("critical") && row["critical"]["survived_N"].is_number())
    std::fprintf(stderr, "critical push %g N, ", row["critical"]["survived_N"].get<double>());
  std::fprintf(stderr, "%s\n", row.contains("lost") ? ("LOST: " + row["lost"].get<std::string>()).c_str() : "ok");
}

Json branch_doc(const BranchArgs& a, const BranchSpec& s, const Scenario& base, const Journalled& j, size_t resumed,
                double wall) {
  Json doc = metadata();
  doc["format"] = "reinit-branch";
  doc["param"] = s.param.text;
  doc["from"] = s.from, doc["to"] = s.to, doc["steps"] = s.steps;
  doc["values"] = j.rows;
  doc["lost"] = nullptr;  // the first value where the period-1 gait is lost
  for (const Json& r : j.rows)
    if (r.contains("lost")) {
      doc["lost"] = {{"value", r["value"]}, {"reason", r["lost"]}};
      break;
    }
  doc["ended"] = nullptr;  // where no gait was reached (the last value then)
  if (!j.rows.empty() && j.snaps.back().is_null())
    doc["ended"] = {{"value", j.rows.back()["value"]}, {"reason", j.rows.back()["lost"]}};
  doc["run"] = {{"config_file", utf8_or_escaped(a.config)}, {"values_resumed", resumed}, {"wall_time_s", wall}};
  doc["config"] = to_json(base);
  return doc;
}

int run(const BranchArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scenario base = load_scenario_file(a.config);
  const BranchSpec s = spec_of(a);
  check_branch_spec(base, s);
  if (a.out.empty()) throw ConfigError("--output", "a branch path is required");
  check_file_output(a.out, "--output");
  check_writable(a.out, "--output");
  const std::string journal = a.out + ".journal";
  check_distinct(scenario_inputs(a.config, base), {{"--output", a.out}, {"--output (its journal)", journal}});
  const Json key = run_key(base, s);
  Journalled j = read_journal(journal, key);
  const size_t resumed = j.rows.size();
  const StopSignals signals;
  Progress bar("values", "branch");
  bar(resumed, static_cast<size_t>(s.steps) + 1);
  Snapshot prev;
  bool have_prev = false;
  if (resumed > 0 && !j.snaps.back().is_null()) {
    prev = snapshot_from_json(j.snaps.back(), base.dt);
    have_prev = true;
  }
  for (int i = static_cast<int>(resumed); i <= s.steps && (i == 0 || have_prev); ++i) {
    if (signals.flag()->load()) return stopped_exit("branch", journal, "finished values");
    const BranchPoint p = branch_point(base, s, i, have_prev ? &prev : nullptr);
    const Json snap = p.ended ? Json(nullptr) : snapshot_to_json(p.snap, branch_scenario(base, s, i).model);
    append_journal(journal, Json{{"index", i}, {"row", p.row}, {"snapshot", snap}});
    j.rows.push_back(p.row);
    j.snaps.push_back(snap);
    print_value(s, p.row);
    bar(static_cast<size_t>(i) + 1, static_cast<size_t>(s.steps) + 1);
    prev = p.snap;
    have_prev = !p.ended;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_finished(branch_doc(a, s, base, j, resumed, wall), a.out, "", "", journal);
  return 0;
}

}  // namespace

Subcommand add_branch(CLI::App& app) {
  auto a = std::make_shared<BranchArgs>();
  auto* sub = app.add_subcommand("branch", "Follow the steady gait along one model parameter (docs/stability.md)");
  sub->add_option("config", a->config, "scenario JSON: the model, dt, start and snapshot settings of the first value")->required();
  sub->add_option("--param", a->param, "the model parameter, e.g. model.joints.k_r")->required();
  sub->add_option("--from", a->from, "first value")->required();
  sub->add_option("--to", a->to, "last value")->required();
  sub->add_option("--steps", a->steps, "intervals between them (steps + 1 values)")->required();
  sub->add_option("-o,--output", a->out, "branch JSON path; its journal is OUTPUT.journal")->required();
  sub->add_option("--duration", a->duration, "walking from each snapshot for speed, period and torques [s] (default 10)");
  a->phase_opt = sub->add_option("--critical-phase", a->critical_phase,
                  "also the critical push at phi_c_normal, this fraction of a step after the third left BSP");
  sub->add_option("--critical-max", a->critical_max, "critical push searched on [0, this] N (default 400)");
  sub->add_option("--critical-tolerance", a->critical_tolerance, "critical push tolerance [N] (default 1)");
  sub->add_option("--critical-duration", a->critical_duration, "push duration [s] (default 0.1)");
  return {sub, [a] { return run(*a); }};
}

}  // namespace reinit::cli
