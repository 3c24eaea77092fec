#include "sweep/journal.h"

#include <cerrno>
#include <chrono>
#include <cstring>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "core/report.h"

namespace reinit {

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

// the whole file, read through the locked descriptor
std::string read_all(int fd, const std::string& path) {
  std::string text;
  char buf[1 << 16];
  ::lseek(fd, 0, SEEK_SET);
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ConfigError(path, std::string("cannot read journal: ") + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
  }
  return text;
}

}  // namespace

Journal::Journal(const std::string& path, const SweepConfig& cfg, const Shard& shard, bool sharded,
                 std::vector<CellResult>& cells, size_t& loaded)
    : path_(path) {
  loaded = 0;
  const Json want = header(cfg, shard, sharded);
  // open, lock, then read through the same descriptor: no other sweep can change the file
  // between the reading and the writing
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND, 0644);
  if (fd_ < 0) throw ConfigError(path, std::string("cannot open journal: ") + std::strerror(errno));
  // one writer per journal: a second sweep on the same output is refused, not interleaved
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw ConfigError(path, "another reinit sweep is writing this journal (same output path); wait for it or use another -o");
  }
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
  const std::string& path = path_;
  std::string text = read_all(fd_, path);
  size_t good_end = 0;  // bytes of complete, valid lines
  if (!text.empty()) {
    const size_t nl = text.find('\n');
    if (nl == std::string::npos) {
      text.clear();  // not even a whole header: start over
    } else {
      Json h;
      try {
        h = Json::parse(text.substr(0, nl));
      } catch (const Json::parse_error&) {
        throw ConfigError(path, "not a reinit sweep journal (first line is not JSON); remove it or choose another output");
      }
      if (!h.is_object() || !h.contains("journal") || h["journal"] != "reinit-sweep" || !h.contains("config_hash") ||
          !h["config_hash"].is_string())
        throw ConfigError(path, "not a reinit sweep journal (its first line is not a journal header); remove it or choose another output");
      if (h["config_hash"] != want["config_hash"])
        throw ConfigError(path, "journal was written for a different sweep config (hash " +
                                    h["config_hash"].get<std::string>() + ", this config " + cfg.hash +
                                    "); remove it to start over, or use another output path");
      if (!h.contains("shard") || h["shard"] != want["shard"])
        throw ConfigError(path, "journal was written for shard " + field_text(h, "shard") + ", this run is " +
                                    want["shard"].dump());
      // another build may integrate differently: its cells and this build's are not one map
      if (!h.contains("git_commit") || h["git_commit"] != want["git_commit"] || !h.contains("reinit_version") ||
          h["reinit_version"] != want["reinit_version"])
        throw ConfigError(path, "journal was written by reinit " + field_text(h, "reinit_version") + " (commit " +
                                    field_text(h, "git_commit") + "), this is " + want["reinit_version"].dump() +
                                    " (commit " + want["git_commit"].dump() +
                                    "): finish the sweep with that build, or remove the journal to start over");
      good_end = nl + 1;
      size_t pos = nl + 1;
      while (pos < text.size()) {
        const size_t e = text.find('\n', pos);
        if (e == std::string::npos) break;  // torn last line
        size_t idx = 0;
        CellResult c;
        try {
          c = cell_from_json(Json::parse(text.substr(pos, e - pos)), idx);
        } catch (const std::exception&) {
          break;  // a damaged line ends what can be trusted
        }
        if (idx >= cells.size() || !shard.owns(idx)) break;
        if (!cells[idx].done) ++loaded;
        cells[idx] = c;
        pos = e + 1;
        good_end = pos;
      }
    }
  }
  if (text.empty()) {
    if (::ftruncate(fd_, 0) != 0) throw ConfigError(path, "cannot truncate journal");
    write_all(fd_, want.dump() + "\n", path_);
  } else if (::ftruncate(fd_, static_cast<off_t>(good_end)) != 0) {
    throw ConfigError(path, "cannot truncate the journal's torn tail");
  }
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
  write_all(fd_, cell_to_json(index, c).dump() + "\n", path_);
  if (now_s() - last_sync_ > 2.0) sync();
}

void Journal::sync() {
  ::fdatasync(fd_);
  last_sync_ = now_s();
}


}  // namespace reinit
