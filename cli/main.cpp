// reinit: the one executable, with subcommands. Exit codes: 0 ok, 1 run failed, 2 bad input.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "core/engine/report.h"
#include "core/io/error.h"
#include "core/physics/lanes.h"

int main(int argc, char** argv) {
  CLI::App app{"reinit: batch simulation of the Ohgane & Ei walker under pushes, with per-step "
               "knee-target (phi_c) reinitialization"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(reinit::version()) + " (" + reinit::git_commit() + "), SIMD " + reinit::simd_target());
  namespace cli = reinit::cli;
  const std::vector<cli::Subcommand> subs = {cli::add_simulate(app), cli::add_snapshot(app), cli::add_defaults(app),
                                             cli::add_sweep(app),    cli::add_merge(app),    cli::add_critical(app), cli::add_convert(app),
                                             cli::add_shock(app),
                                             cli::add_optimize(app), cli::add_branch(app),   cli::add_mfpt(app),
                                             cli::add_policy(app),   cli::add_calibrate(app),
                                             cli::add_report(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    return cli::run_selected(subs);
  } catch (const reinit::ConfigError& e) {
    std::fprintf(stderr, "reinit: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reinit: failed: %s\n", e.what());
    return 1;
  }
}
