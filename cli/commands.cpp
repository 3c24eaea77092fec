#include "cli/commands.h"

#include <cstdio>
#include <iostream>
#include <utility>
#include <vector>

namespace reinit::cli {

namespace {
std::vector<std::pair<CLI::App*, std::function<int()>>>& registry() {
  static std::vector<std::pair<CLI::App*, std::function<int()>>> r;
  return r;
}
}  // namespace

void register_command(CLI::App* sub, std::function<int()> run) {
  registry().emplace_back(sub, std::move(run));
}

int run_selected(CLI::App& app) {
  (void)app;
  for (auto& [sub, run] : registry())
    if (sub->parsed()) return run();
  return 2;
}

Scenario load_scenario_file(const std::string& path) {
  return scenario_from_json(read_json_file(path));
}

void write_output(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  } else {
    write_file_atomic(path, text);
  }
}

Json metadata() {
  return Json{{"reinit_version", version()}, {"git_commit", git_commit()}};
}

}  // namespace reinit::cli
