// reinit branch: the steady gait followed along one model parameter (docs/stability.md)
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli/api.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "core/engine/snapshot_io.h"
#include "sweep/boundary/branch.h"
#include "sweep/store/journal.h"

namespace reinit::cli {

namespace {

struct BranchArgs {
  std::string config, out, param;
  std::vector<std::string> sets;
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

int run(const BranchArgs& a) {
  const Scenario base = load_scenario_file(a.config, a.sets);
  const BranchSpec s = spec_of(a);
  check_branch_spec(base, s);
  if (a.out.empty()) throw ConfigError("--output", "a branch path is required");
  check_file_output(a.out, "--output");
  check_writable(a.out, "--output");
  const std::string journal = a.out + ".journal";
  check_distinct(scenario_inputs(a.config, base), {{"--output", a.out}, {"--output (its journal)", journal}});
  const StopSignals signals;
  Progress bar("values", "branch");
  const Documented d = branch_document(base, s, a.config, journal, signals.flag(), [&](size_t done, size_t total, const Json& row) {
    print_value(s, row);
    bar(done, total);
  });
  if (d.interrupted) return stopped_exit("branch", journal, "finished values");
  write_finished(d.doc, a.out, "", "", journal);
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
  add_set_option(sub, a->sets);
  return {sub, [a] { return run(*a); }};
}

}  // namespace reinit::cli
