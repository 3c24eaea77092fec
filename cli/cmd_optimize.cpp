// reinit optimize: search a phi_c schedule that carries the gait through a series of pushes
// (optimizer/optimize.h, docs/optimizer.md). Ctrl-C (SIGINT) or SIGTERM (scancel, Slurm
// preemption) ends the search with the best so far and still writes the output (exit 130); a
// second signal kills the process.
#include <atomic>
#include <csignal>
#include <cstdio>

#include "cli/commands.h"
#include "optimizer/optimize.h"

namespace reinit::cli {


void add_optimize(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "optimize", "Search a phi_c schedule (one knee target per BSP) that survives a series of pushes");
  static std::string config, out = "-";
  static bool quiet = false;
  sub->add_option("config", config, "optimize JSON: scenario, optimize, objective, verify "
                                    "(see configs/optimize_*.json and docs/optimizer.md)")
      ->required();
  sub->add_option("-o,--output", out, "result JSON path ('-' = stdout)");
  sub->add_flag("-q,--quiet", quiet, "no progress on stderr");
  register_command(sub, [] {
    const OptimizeConfig c = optimize_config_from_json(read_json_file(config));
    check_writable(out, "--output");
    OptimizeOutput o;
    {
      const StopSignals signals;
      o = run_optimize(c, signals.flag(), !quiet);
    }
    Json j = metadata();
    j["config_file"] = config;
    for (auto it = o.json.begin(); it != o.json.end(); ++it) j[it.key()] = std::move(it.value());
    write_output(out, j.dump(2) + "\n");
    if (!quiet) {
      std::fprintf(stderr, "reinit: best schedule [");
      const Json& s = j["schedule"];
      for (size_t i = 0; i < s.size(); ++i) std::fprintf(stderr, "%s%.4f", i ? ", " : "", s[i].get<double>());
      std::fprintf(stderr, "] rad: %s (objective %s); re-simulated: %s; %.0f s run: %s\n",
                   o.recovered ? "survives and recovers" : o.survives ? "survives, not recovered" : "falls",
                   j["objective"].dump().c_str(), j["verified"]["outcome"].get<std::string>().c_str(),
                   c.verify.duration, j["long_run"]["outcome"].get<std::string>().c_str());
      if (j.contains("constant_scan"))
        std::fprintf(stderr, "reinit: constant phi_c surviving ranges: %s\n",
                     j["constant_scan"]["surviving_ranges"].dump().c_str());
    }
    if (!o.error.empty()) {
      std::fprintf(stderr, "reinit: failed: the objective threw: %s (best so far written)\n", o.error.c_str());
      return 1;
    }
    if (o.interrupted) {
      std::fprintf(stderr, "reinit: interrupted: best so far written\n");
      return 130;
    }
    return 0;
  });
}

}  // namespace reinit::cli
