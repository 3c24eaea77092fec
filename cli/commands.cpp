#include "cli/commands.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/lanes.h"

namespace reinit::cli {

namespace {
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal flag must be lock-free");

extern "C" void on_stop_signal(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second signal ends the process
  std::signal(SIGTERM, SIG_DFL);
}
}  // namespace

StopSignals::StopSignals() {
  g_stop = false;
  previous_int_ = std::signal(SIGINT, on_stop_signal);
  previous_term_ = std::signal(SIGTERM, on_stop_signal);
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

const std::atomic<bool>* StopSignals::flag() const { return &g_stop; }

int run_selected(const std::vector<Subcommand>& subs) {
  for (const Subcommand& s : subs)
    if (s.app->parsed()) return s.run();
  return 2;
}

Shard parse_shard(const std::string& s) {
  const size_t slash = s.find('/');
  int i = -1, n = -1;
  try {
    if (slash != std::string::npos) {
      size_t p1 = 0, p2 = 0;
      i = std::stoi(s.substr(0, slash), &p1);
      n = std::stoi(s.substr(slash + 1), &p2);
      if (p1 != slash || p2 != s.size() - slash - 1) i = -1;
    }
  } catch (const std::exception&) {
    i = -1;
  }
  if (i < 0 || n < 1 || i >= n) throw ConfigError("--shard", "expected I/N with 0 <= I < N, got '" + s + "'");
  return Shard{i, n};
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

void check_writable(const std::string& path, const std::string& option) {
  if (path.empty() || path == "-") return;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw ConfigError(option, "'" + path + "' is a directory; give a file path");
  const std::string probe = path + ".probe." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) throw ConfigError(option, "cannot write '" + path + "': " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

void write_finished(const Json& doc, const std::string& out, const std::string& csv_path, const std::string& csv,
                    const std::string& journal) {
  write_file_atomic(out, doc.dump() + "\n");
  if (!csv_path.empty()) write_file_atomic(csv_path, csv);
  ::unlink(journal.c_str());
}

Json metadata() {
  return Json{{"reinit_version", version()}, {"git_commit", git_commit()}, {"simd", simd_target()}};
}

}  // namespace reinit::cli
