// reinit mfpt's run: the journal of finished realisations (header, one checksummed record per
// line; a torn last line dropped) and this shard's realisations streamed through the engine's
// lanes (stream_scenarios, sweep/run/batch.h).
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <omp.h>
#include <sys/file.h>
#include <unistd.h>

#include "core/engine/drive.h"
#include "core/engine/report.h"
#include "core/engine/snapshot.h"
#include "core/model/model.h"
#include "sweep/config/grid.h"
#include "sweep/random/mfpt.h"
#include "sweep/run/batch.h"
#include "sweep/run/snapshot_set.h"
#include "sweep/store/journal.h"

namespace reinit {

namespace {

class MfptJournal {
 public:
  MfptJournal(const std::string& path, const MfptConfig& cfg, const Shard& shard, bool sharded,
              std::vector<MfptRecord>& recs, size_t& loaded);
  ~MfptJournal() {
    ::fsync(fd_);
    ::close(fd_);
  }
  MfptJournal(const MfptJournal&) = delete;
  MfptJournal& operator=(const MfptJournal&) = delete;
  void append(const MfptRecord& r) {
    const std::string body = record_to_json(r).dump();
    write_all(fd_, body.substr(0, body.size() - 1) + ",\"c\":\"" + fnv1a_hex(body) + "\"}\n", path_);
  }
  void sync() { ::fdatasync(fd_); }

 private:
  void load(const Json& want, const MfptConfig& cfg, const Shard& shard, std::vector<MfptRecord>& recs, size_t& loaded);
  std::string path_;
  int fd_ = -1;
};

const char* const kRemedy = ": delete that line to run its realisation again, or the journal to start over";

MfptJournal::MfptJournal(const std::string& path, const MfptConfig& cfg, const Shard& shard, bool sharded,
                         std::vector<MfptRecord>& recs, size_t& loaded)
    : path_(path) {
  const Json want{{"journal", "reinit-mfpt"},          {"config_hash", cfg.hash},
                  {"realisations", cfg.realisations},  {"shard", sharded ? Json{shard.index, shard.count} : Json(nullptr)},
                  {"reinit_version", version()},       {"git_commit", git_commit()}};
  fd_ = journal_io::open_or_create(path, want.dump() + "\n");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw ConfigError(path, "another reinit mfpt is writing this journal (same output path); wait for it or use another -o");
  }
  try {
    load(want, cfg, shard, recs, loaded);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

void MfptJournal::load(const Json& want, const MfptConfig& cfg, const Shard& shard, std::vector<MfptRecord>& recs,
                       size_t& loaded) {
  const std::string text = journal_io::read_all(fd_, path_);
  const size_t nl = text.find('\n');
  const Json h = Json::parse(nl == std::string::npos ? std::string() : text.substr(0, nl), nullptr, false);
  if (h.is_discarded() || !h.is_object() || !h.contains("journal") || h["journal"] != "reinit-mfpt")
    throw ConfigError(path_, "exists and is not a reinit mfpt journal; it is left as it is: remove it or choose another output");
  if (h != want)
    throw ConfigError(path_, "journal was written for another config, shard or build (" + h.dump() + ", this run " +
                                 want.dump() + "): remove it to start over, or use another output path");
  size_t good_end = nl + 1, line_no = 2;
  for (size_t pos = nl + 1; pos < text.size(); ++line_no) {
    const size_t e = text.find('\n', pos);
    if (e == std::string::npos) break;  // a torn last line: a kill during its write
    const std::string where = "line " + std::to_string(line_no);
    Json j = Json::parse(text.substr(pos, e - pos), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("c") || !j["c"].is_string())
      throw ConfigError(path_, where + ": not a checksummed record" + kRemedy);
    const std::string sum = j["c"].get<std::string>();
    j.erase("c");
    if (fnv1a_hex(j.dump()) != sum) throw ConfigError(path_, where + ": checksum mismatch (the line was edited or damaged)" + kRemedy);
    MfptRecord r;
    try {
      r = record_from_json(j);
    } catch (const std::exception& ex) {
      throw ConfigError(path_, where + ": " + ex.what() + kRemedy);
    }
    if (r.index >= static_cast<int>(recs.size()) || !shard.owns(static_cast<size_t>(r.index)))
      throw ConfigError(path_, where + ": realisation " + std::to_string(r.index) + " is not one of this run" + kRemedy);
    const std::string bad = record_problem(r, cfg);
    if (!bad.empty()) throw ConfigError(path_, where + ": a value no run of this config gives (" + bad + ")" + kRemedy);
    if (!recs[static_cast<size_t>(r.index)].done) ++loaded;
    recs[static_cast<size_t>(r.index)] = r;
    pos = good_end = e + 1;
  }
  if (good_end < text.size() && ::ftruncate(fd_, static_cast<off_t>(good_end)) != 0)
    throw IoError(path_, "cannot truncate the journal's torn tail: " + std::string(std::strerror(errno)));
  ::lseek(fd_, 0, SEEK_END);
}

// the realisations still to run, streamed through the engine's lanes: each is journalled as
// soon as it ends, and a stop signal keeps further ones from starting; the first failing
// realisation's error (by index) is thrown after the others have ended
void run_realisations(const MfptConfig& cfg, const Model& m, const Snapshot& snap, const std::vector<int>& todo,
                      const SweepOptions& opt, MfptJournal* journal, MfptRun& out, size_t mine) {
  size_t done = out.resumed;
  if (opt.progress) opt.progress(done, mine);
  std::exception_ptr first, io_error;
  size_t first_at = todo.size();
  const auto make = [&](size_t k) { return realisation_scenario(cfg, todo[k]); };
  const auto finished = [&](size_t k, const RunResult* res, std::exception_ptr err) {
    if (!res) {
      if (k < first_at) first = err, first_at = k;
      return;
    }
    const MfptRecord r = mfpt_record(todo[k], *res);
    out.records[static_cast<size_t>(r.index)] = r;
    out.rk4_steps += res->rk4_steps;
    try {
      if (journal) journal->append(r);
    } catch (...) {  // the journal cannot be written: no further realisation starts
      if (!io_error) io_error = std::current_exception();
      return;
    }
    ++out.run;
    if (opt.progress) opt.progress(++done, mine);
  };
  const auto stop = [&] { return io_error || (opt.stop && opt.stop->load()); };
  stream_scenarios(m, todo.size(), make, &snap, out.threads, RunEngine{opt.engine, opt.width}, finished, stop);
  if (io_error) std::rethrow_exception(io_error);
  if (first) std::rethrow_exception(first);
  out.interrupted = out.run < todo.size();
}

}  // namespace

MfptRun run_mfpt(const MfptConfig& cfg, const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const Model m = make_model(cfg.sc.model);
  const Snapshot snap = make_snapshot(m, cfg.sc);
  if (!snap.converged) throw std::runtime_error("no steady gait: the walk to the snapshot did not converge");
  MfptRun out = run_mfpt(cfg, opt, m, snap);
  out.rk4_steps += std::lround(snap.time / cfg.sc.dt);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

MfptRun run_mfpt(const MfptConfig& cfg, const SweepOptions& opt, const Model& m, const Snapshot& snap) {
  const auto t0 = std::chrono::steady_clock::now();
  MfptRun out;
  out.threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  out.engine = engine_name(opt.engine);
  out.shard = opt.shard;
  out.sharded = opt.sharded;
  out.records.resize(static_cast<size_t>(cfg.realisations));
  out.snapshot = snapshot_summary(snap);
  Scenario prepared = cfg.sc;
  prepare_policy(prepared.phi_c_policy, m, snap, prepared.dt);  // y* once for every realisation
  MfptConfig run_cfg = cfg;
  run_cfg.sc = prepared;
  std::unique_ptr<MfptJournal> journal;
  if (!opt.journal_path.empty())
    journal = std::make_unique<MfptJournal>(opt.journal_path, cfg, opt.shard, opt.sharded, out.records, out.resumed);
  std::vector<int> todo;
  size_t mine = 0;
  for (int i = 0; i < cfg.realisations; ++i) {
    if (!opt.shard.owns(static_cast<size_t>(i))) continue;
    ++mine;
    if (!out.records[static_cast<size_t>(i)].done) todo.push_back(i);
  }
  run_realisations(run_cfg, m, snap, todo, opt, journal.get(), out, mine);
  if (journal) journal->sync();
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace reinit
