// reinit report: one self-contained HTML page for any outputs (scripts/report.py, docs/figures.md
// "Report pages"); the page is made by the plot scripts' own code, so this runs that script
// with the arguments as given
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "cli/commands.h"

#ifndef REINIT_SCRIPTS_DIR
#define REINIT_SCRIPTS_DIR "scripts"
#endif

namespace reinit::cli {

namespace {

bool is_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// exec the script: its exit code becomes ours (0 written, 2 bad input, 1 not written)
int report(const CLI::App* sub) {
  const char* dir = std::getenv("REINIT_SCRIPTS");  // another checkout's scripts/
  const std::string script = std::string(dir && *dir ? dir : REINIT_SCRIPTS_DIR) + "/report.py";
  if (!is_file(script))
    throw std::runtime_error("report: " + script + " is missing (set REINIT_SCRIPTS to the scripts/ folder of a checkout)");
  const std::string python = is_file("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> args{python, script};
  for (const std::string& a : sub->remaining()) args.push_back(a);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::setenv("MPLBACKEND", "Agg", 0);
  ::execvp(argv[0], argv.data());
  throw std::runtime_error("report: cannot run " + python + ": " + std::string(std::strerror(errno)));
}

}  // namespace

Subcommand add_report(CLI::App& app) {
  auto* sub = app.add_subcommand("report", "One self-contained HTML page for outputs: maps, critical curves, mfpt reports, "
                                           "optimize outputs, branches, calibrations (docs/figures.md)");
  sub->footer("usage: reinit report OUTPUT... -o report.html [--title T] [--labels L...] [--estimate DRYRUN.txt|-]...\n"
              "(scripts/report.py --help lists every option)");
  sub->prefix_command();
  return {sub, [sub] { return report(sub); }};
}

}  // namespace reinit::cli
