// reinit optimize: search a phi_c schedule that carries the gait through a series of pushes
// (optimizer/optimize.h, docs/optimizer.md). Ctrl-C (SIGINT) or SIGTERM (scancel, Slurm
// preemption) ends the search with the best so far and still writes the output (exit 130); a
// second signal kills the process.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "optimizer/optimize.h"

namespace reinit::cli {

namespace {

struct OptimizeArgs {
  std::string config;
  std::string out = "-";
  bool quiet = false;
};

// the one-line result on stderr
void print_summary(const OptimizeConfig& c, const OptimizeOutput& o, const Json& j) {
  std::fprintf(stderr, "reinit: best schedule [");
  const Json& s = j["schedule"];
  for (size_t i = 0; i < s.size(); ++i) std::fprintf(stderr, "%s%.4f", i ? ", " : "", s[i].get<double>());
  std::fprintf(stderr, "] rad: %s (objective %s); re-simulated: %s; %.0f s run: %s\n",
               o.recovered ? "survives and recovers" : o.survives ? "survives, not recovered" : "falls",
               j["objective"].dump().c_str(), j["verified"]["outcome"].get<std::string>().c_str(), c.verify.duration,
               j["long_run"]["outcome"].get<std::string>().c_str());
  if (j.contains("constant_scan"))
    std::fprintf(stderr, "reinit: constant phi_c surviving ranges: %s\n",
                 j["constant_scan"]["surviving_ranges"].dump().c_str());
}

int optimize_command(const OptimizeArgs& a) {
  const OptimizeConfig c = optimize_config_from_json(read_json_file(a.config));
  check_writable(a.out, "--output");
  OptimizeOutput o;
  {
    const StopSignals signals;
    o = run_optimize(c, signals.flag(), !a.quiet);
  }
  Json j = metadata();
  j["config_file"] = a.config;
  for (auto it = o.json.begin(); it != o.json.end(); ++it) j[it.key()] = std::move(it.value());
  write_output(a.out, j.dump(2) + "\n");
  if (!a.quiet) print_summary(c, o, j);
  if (!o.error.empty()) {
    std::fprintf(stderr, "reinit: failed: the objective threw: %s (best so far written)\n", o.error.c_str());
    return 1;
  }
  if (o.interrupted) {
    std::fprintf(stderr, "reinit: interrupted: best so far written\n");
    return 130;
  }
  return 0;
}

}  // namespace

Subcommand add_optimize(CLI::App& app) {
  auto a = std::make_shared<OptimizeArgs>();
  auto* sub = app.add_subcommand(
      "optimize", "Search a phi_c schedule (one knee target per BSP) that survives a series of pushes");
  sub->add_option("config", a->config, "optimize JSON: scenario, optimize, objective, verify "
                                       "(see configs/optimize_*.json and docs/optimizer.md)")
      ->required();
  sub->add_option("-o,--output", a->out, "result JSON path ('-' = stdout)");
  sub->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  return {sub, [a] { return optimize_command(*a); }};
}

}  // namespace reinit::cli
