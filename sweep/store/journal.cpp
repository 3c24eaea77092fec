#include "sweep/store/journal.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/engine/report.h"
#include "sweep/config/grid.h"
#include "sweep/store/cell_check.h"

namespace reinit {

namespace journal_io {

// the whole file, read through the locked descriptor
std::string read_all(int fd, const std::string& path) {
  std::string text;
  char buf[1 << 16];
  ::lseek(fd, 0, SEEK_SET);
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path, std::string("cannot read journal: ") + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
  }
  return text;
}

// the journal, opened read-write; a new one is created with its header in place (written
// beside it, then linked), so that a journal is never seen without its header
int open_or_create(const std::string& path, const std::string& head) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) {
      struct stat st {};
      if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw ConfigError(path, "exists and is not a regular file (a journal is one); choose another output");
      }
      return fd;
    }
    if (errno != ENOENT) throw IoError(path, std::string("cannot open journal: ") + std::strerror(errno));
    const std::string tmp = path + ".new." + std::to_string(::getpid());
    const int t = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (t < 0) throw IoError(path, std::string("cannot create journal: ") + std::strerror(errno));
    try {
      write_all(t, head, path);
      if (::fsync(t) != 0) throw IoError(path, std::string("cannot write journal: ") + std::strerror(errno));
    } catch (...) {
      ::close(t);
      ::unlink(tmp.c_str());
      throw;
    }
    ::close(t);
    const int linked = ::link(tmp.c_str(), path.c_str());  // fails if the path appeared meanwhile
    const int e = errno;
    ::unlink(tmp.c_str());
    if (linked != 0 && e != EEXIST) throw IoError(path, std::string("cannot create journal: ") + std::strerror(e));
  }
  throw IoError(path, "cannot open journal: it keeps appearing and vanishing");
}

std::vector<std::string> keyed_lines(const std::string& path, const std::string& tag, const Json& key,
                                     const std::string& other) {
  const int fd = open_or_create(path, Json{{tag, key}}.dump() + "\n");
  std::string text;
  try {
    text = read_all(fd, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  Json head;
  try {
    head = Json::parse(line);
  } catch (const Json::exception&) {
  }
  if (!head.is_object() || head.value(tag, Json()) != key)
    throw ConfigError("--output", "'" + path + "' is " + other + ": give the same arguments or remove it");
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string checked_line(const Json& entry) {
  Json e = entry;
  e["c"] = fnv1a_hex(entry.dump());
  return e.dump() + "\n";
}

std::vector<Json> checked_entries(const std::string& path, const std::string& tag, const Json& key,
                                  const std::string& other) {
  const std::vector<std::string> lines = keyed_lines(path, tag, key, other);
  std::vector<Json> out;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string where = "line " + std::to_string(i + 2) + ": ";
    Json e = Json::parse(lines[i], nullptr, false);
    if (e.is_discarded()) {
      if (i + 1 == lines.size()) break;  // torn by a kill: its work is done again
      throw ConfigError(path, where + "not a journal entry (the journal was damaged): remove that line to redo its work");
    }
    if (!e.is_object() || !e.contains("c") || !e["c"].is_string())
      throw ConfigError(path, where + "no checksum: not written by this version of reinit; remove the journal to start over");
    const std::string sum = e["c"].get<std::string>();
    e.erase("c");
    if (fnv1a_hex(e.dump()) != sum)
      throw ConfigError(path, where + "checksum mismatch (the line was edited or damaged): remove that line to redo its work");
    out.push_back(std::move(e));
  }
  return out;
}

Lock::Lock(const std::string& path, const std::string& command) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw IoError(path, std::string("cannot open the journal to lock it: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw ConfigError(path, "another reinit " + command + " is writing this journal (same output path); wait for it or use another -o");
  }
}

Lock::~Lock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace journal_io

using journal_io::open_or_create;
using journal_io::read_all;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Json header(const SweepConfig& cfg, const Shard& shard, bool sharded) {
  return Json{{"journal", "reinit-sweep"},
              {"config_hash", cfg.hash},
              {"cells", cfg.cells()},
              {"shard", sharded ? Json{shard.index, shard.count} : Json(nullptr)},
              {"reinit_version", version()},
              {"git_commit", git_commit()}};
}

std::string field_text(const Json& h, const char* key) {
  return h.contains(key) ? h[key].dump() : std::string("none");
}



const char* const kRemedy =
    ": delete that line to run its cell again, or the journal to start over";

// a cell as one line: its JSON with a checksum of that JSON text appended
std::string line_text(size_t index, const CellResult& c) {
  const std::string body = cell_to_json(index, c).dump();
  return body.substr(0, body.size() - 1) + ",\"c\":\"" + fnv1a_hex(body) + "\"}\n";
}

// one line back: JSON, the checksum of the rest, the values as this build writes them, and
// values a run can give; ConfigError naming the line otherwise
CellResult read_line(const std::string& path, const std::string& where, const std::string& line, size_t& idx) {
  Json j = Json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw ConfigError(path, where + ": not a JSON object" + kRemedy);
  const auto sum = j.find("c");
  if (sum == j.end() || !sum->is_string()) throw ConfigError(path, where + ": no checksum" + kRemedy);
  const std::string want = sum->get<std::string>();
  j.erase("c");
  const std::string body = j.dump();
  if (fnv1a_hex(body) != want)
    throw ConfigError(path, where + ": checksum mismatch (the line was edited or damaged)" + kRemedy);
  CellResult c;
  try {
    c = cell_from_json(j, idx);
  } catch (const std::exception& e) {
    throw ConfigError(path, where + ": not a cell (" + e.what() + ")" + kRemedy);
  }
  if (cell_to_json(idx, c).dump() != body)
    throw ConfigError(path, where + ": values of the wrong type: " + body.substr(0, 120) + kRemedy);
  const std::string problem = cell_value_problem(c);
  if (!problem.empty()) throw ConfigError(path, where + ": cell " + std::to_string(idx) + ": " + problem + kRemedy);
  return c;
}

// the first line must be this sweep's header; anything else is not this sweep's journal and
// is left as it is
void check_header(const std::string& path, const std::string& first, const Json& want, const SweepConfig& cfg) {
  const Json h = Json::parse(first, nullptr, false);
  if (h.is_discarded() || !h.is_object() || !h.contains("journal") || h["journal"] != "reinit-sweep" ||
      !h.contains("config_hash") || !h["config_hash"].is_string())
    throw ConfigError(path, "exists and is not a reinit sweep journal; it is left as it is: remove it or choose another output");
  if (h["config_hash"] != want["config_hash"])
    throw ConfigError(path, "journal was written for a different sweep config (hash " +
                                h["config_hash"].get<std::string>() + ", this config " + cfg.hash +
                                "); remove it to start over, or use another output path");
  if (!h.contains("shard") || h["shard"] != want["shard"])
    throw ConfigError(path, "journal was written for shard " + field_text(h, "shard") + ", this run is " +
                                want["shard"].dump());
  // another build may integrate differently: its cells and this build's are not one map
  if (h != want)
    throw ConfigError(path, "journal was written by reinit " + field_text(h, "reinit_version") + " (commit " +
                                field_text(h, "git_commit") + "), this is " + want["reinit_version"].dump() +
                                " (commit " + want["git_commit"].dump() +
                                "): finish the sweep with that build, or remove the journal to start over");
}


}  // namespace

bool is_sweep_journal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat st {};
  char buf[32] = {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  const ssize_t n = regular ? ::read(fd, buf, sizeof buf - 1) : 0;
  ::close(fd);
  return n > 0 && std::string(buf).rfind("{\"journal\":\"reinit-sweep\"", 0) == 0;
}

Journal::Journal(const std::string& path, const SweepConfig& cfg, const Shard& shard, bool sharded,
                 std::vector<CellResult>& cells, size_t& loaded)
    : path_(path) {
  loaded = 0;
  const Json want = header(cfg, shard, sharded);
  fd_ = open_or_create(path, want.dump() + "\n");
  // one writer per journal: a second sweep on the same output is refused, not interleaved
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw ConfigError(path, "another reinit sweep is writing this journal (same output path); wait for it or use another -o");
  }
  // read through the locked descriptor: no other sweep can change the file between the
  // reading and the writing
  try {
    open_locked(want, cfg, shard, cells, loaded);
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

void Journal::open_locked(const Json& want, const SweepConfig& cfg, const Shard& shard,
                          std::vector<CellResult>& cells, size_t& loaded) {
  const std::string text = read_all(fd_, path_);
  const size_t nl = text.find('\n');
  // no whole first line: not a journal this sweep wrote (it writes its header whole)
  check_header(path_, nl == std::string::npos ? std::string() : text.substr(0, nl), want, cfg);
  size_t good_end = nl + 1;  // bytes of complete lines
  size_t line_no = 2;
  for (size_t pos = nl + 1; pos < text.size(); ++line_no) {
    const size_t e = text.find('\n', pos);
    if (e == std::string::npos) break;  // a torn last line: a kill during its write
    const std::string where = "line " + std::to_string(line_no);
    size_t idx = 0;
    const CellResult c = read_line(path_, where, text.substr(pos, e - pos), idx);
    if (idx >= cells.size() || !shard.owns(idx))
      throw ConfigError(path_, where + ": cell " + std::to_string(idx) + " is not a cell of this " +
                                   (shard.count > 1 ? "shard" : "sweep") + kRemedy);
    if (!cells[idx].done) ++loaded;
    cells[idx] = c;
    pos = good_end = e + 1;
  }
  if (good_end < text.size() && ::ftruncate(fd_, static_cast<off_t>(good_end)) != 0)
    throw IoError(path_, "cannot truncate the journal's torn tail: " + std::string(std::strerror(errno)));
  ::lseek(fd_, 0, SEEK_END);
  ::fsync(fd_);
  last_sync_ = now_s();
}

Journal::~Journal() {
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
  }
}

void Journal::append(size_t index, const CellResult& c) {
  write_all(fd_, line_text(index, c), path_);
  if (now_s() - last_sync_ > 2.0) sync();
}

void Journal::sync() {
  ::fdatasync(fd_);
  last_sync_ = now_s();
}


}  // namespace reinit
