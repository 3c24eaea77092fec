// reinit: the one executable, with subcommands. Exit codes: 0 ok, 1 run failed, 2 bad input.
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "core/report.h"

int main(int argc, char** argv) {
  CLI::App app{"reinit: batch simulation of the Ohgane & Ei walker under pushes, with per-step "
               "knee-target (phi_c) reinitialization"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(reinit::version()) + " (" + reinit::git_commit() + ")");
  reinit::cli::add_simulate(app);
  reinit::cli::add_snapshot(app);
  reinit::cli::add_defaults(app);
  reinit::cli::add_sweep(app);
  reinit::cli::add_merge(app);
  reinit::cli::add_critical(app);
  reinit::cli::add_optimize(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    return reinit::cli::run_selected(app);
  } catch (const reinit::ConfigError& e) {
    std::fprintf(stderr, "reinit: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reinit: failed: %s\n", e.what());
    return 1;
  }
}
