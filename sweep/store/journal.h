// Checkpoint journal of a sweep: finished cells appended as JSON lines beside the output, so a
// killed run (kill -9 included) loses no finished cell and a rerun redoes only the rest.
// The first line names the config hash, shard and build; a journal of another sweep, shard or
// build of reinit is refused, and so is any other file at that path (left as it is). Each cell
// line carries a checksum of its text; a line edited or damaged, or holding values no run
// gives, is refused naming the line.
#pragma once

#include <string>
#include <vector>

#include "sweep/store/survival_map.h"

namespace reinit {

class Journal {
 public:
  // open or create path for this config and shard; loads finished cells into `cells`
  // (sized to the grid) and returns how many were loaded. A torn last line (a kill during a
  // write) is dropped. ConfigError if the file is not this sweep's journal (another sweep,
  // shard or build, or no journal at all) or a line is not a cell this sweep wrote.
  Journal(const std::string& path, const SweepConfig& cfg, const Shard& shard, bool sharded,
          std::vector<CellResult>& cells, size_t& loaded);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // append one finished cell (callers serialise); data reaches the OS at once, the disk
  // at least every sync_interval seconds
  void append(size_t index, const CellResult& c);
  void sync();

 private:
  void open_locked(const Json& want, const SweepConfig& cfg, const Shard& shard, std::vector<CellResult>& cells,
                   size_t& loaded);
  std::string path_;
  int fd_ = -1;
  double last_sync_ = 0;
};

// the file handling every journal shares (sweeps, reinit mfpt)
namespace journal_io {
// the whole file, read through the (locked) descriptor
std::string read_all(int fd, const std::string& path);
// the journal opened read-write for appending; a new one is created with its header in place
// (written beside it, then linked), so that a journal is never seen without its header
int open_or_create(const std::string& path, const std::string& head);
// the lines after the header of the journal at path whose first line is {tag: key}, the file
// created with that header when there is none (as open_or_create: a file that is not regular
// is refused, none is truncated); a first line that is anything else (another run's journal, an
// empty file, a note) is refused with ConfigError naming --output and `other`, the file kept
std::vector<std::string> keyed_lines(const std::string& path, const std::string& tag, const Json& key,
                                     const std::string& other);
// an entry as a journal line: its JSON with "c", the FNV-1a checksum of the rest (newline ended)
std::string checked_line(const Json& entry);
// keyed_lines' entries, each against its checksum ("c" removed): a last line that does not parse
// (torn by a kill) is dropped; any other line that does not parse or whose checksum does not
// match (an edit) is ConfigError naming the journal and the line
std::vector<Json> checked_entries(const std::string& path, const std::string& tag, const Json& key,
                                  const std::string& other);
// an exclusive lock on the journal for the life of a run: ConfigError when another run holds it
class Lock {
 public:
  Lock(const std::string& path, const std::string& command);
  ~Lock();
  Lock(const Lock&) = delete;
  Lock& operator=(const Lock&) = delete;

 private:
  int fd_ = -1;
};
}  // namespace journal_io

// path begins with a sweep journal's header (an output must not replace one, live or not)
bool is_sweep_journal(const std::string& path);

}  // namespace reinit
