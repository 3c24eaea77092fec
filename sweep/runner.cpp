#include "sweep/runner.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <memory>
#include <mutex>

#include <omp.h>
#include <sys/resource.h>

#include "core/report.h"
#include "sweep/journal.h"

namespace reinit {

double peak_rss_mb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

size_t SnapshotSet::index_of(const SweepConfig& cfg, size_t cell) const {
  const std::vector<size_t> c = cfg.coords(cell);
  size_t k = 0;
  for (int a : axes) k = k * cfg.axes[static_cast<size_t>(a)].values.size() + c[static_cast<size_t>(a)];
  return k;
}

Json snapshot_summary(const Snapshot& s) {
  return Json{{"converged", s.converged}, {"strides", s.strides}, {"residual", num_or_null(s.residual)},
              {"period", num_or_null(s.period)}, {"time", s.time}};
}

SnapshotSet make_snapshots(const SweepConfig& cfg, int threads, const Shard& shard,
                           const std::atomic<bool>* stop) {
  SnapshotSet set;
  const Scenario base = scenario_from_json(cfg.base);
  if (base.start != StartKind::snapshot) return set;
  set.axes = cfg.snapshot_axes();
  size_t n = 1;
  for (int a : set.axes) n *= cfg.axes[static_cast<size_t>(a)].values.size();
  set.snaps.resize(n);
  set.computed.assign(n, 0);
  // the combinations this shard's cells use
  std::vector<char> used(n, 0);
  for (size_t cell = 0; cell < cfg.cells(); ++cell)
    if (shard.owns(cell)) used[set.index_of(cfg, cell)] = 1;
  std::vector<size_t> todo;
  for (size_t k = 0; k < n; ++k)
    if (used[k]) todo.push_back(k);
  std::string error;
  size_t error_k = n;  // the first failing combination's message, whatever the timing
  // each combination: the base with those axes set (other axes do not touch the snapshot)
  #pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long i = 0; i < static_cast<long>(todo.size()); ++i) {
    if (stop && stop->load()) continue;
    const size_t k = todo[static_cast<size_t>(i)];
    try {
      Json doc = cfg.base;
      size_t rest = k;
      for (size_t a = set.axes.size(); a-- > 0;) {
        const Axis& ax = cfg.axes[static_cast<size_t>(set.axes[a])];
        set_path(doc, ax.path, ax.values[rest % ax.values.size()], "axes");
        rest /= ax.values.size();
      }
      const Scenario sc = scenario_from_json(doc);
      set.snaps[k] = make_snapshot(make_model(sc.model), sc);
      set.computed[k] = 1;
    } catch (const std::exception& e) {
      #pragma omp critical(reinit_snapshot_error)
      if (k < error_k) error_k = k, error = e.what();
    }
  }
  if (!error.empty()) throw ConfigError("snapshot", error);
  return set;
}

void validate_cells(const SweepConfig& cfg, const Shard& shard, int threads) {
  size_t first = cfg.cells();
  std::string msg;
  #pragma omp parallel for schedule(dynamic, 256) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long i = 0; i < static_cast<long>(cfg.cells()); ++i) {
    const size_t cell = static_cast<size_t>(i);
    if (!shard.owns(cell)) continue;
    try {
      cfg.cell_scenario(cell);
    } catch (const ConfigError& e) {
      #pragma omp critical(reinit_cell_error)
      if (cell < first) first = cell, msg = e.what();
    }
  }
  if (first < cfg.cells()) throw ConfigError("", msg);
}

namespace {

// an axis whose field acts only from the first push's onset on
bool acts_from_onset(const std::string& path, bool push_schedule) {
  const auto ends_with = [&](const char* tail) {
    const size_t n = std::strlen(tail);
    return path.size() >= n && path.compare(path.size() - n, n, tail) == 0;
  };
  if (path.rfind("pushes[", 0) == 0 && path.find('.') == path.find("].") + 1 &&
      (ends_with("].force") || ends_with("].duration")))
    return true;
  return push_schedule && path.rfind("phi_c_schedule.values[", 0) == 0 && path.back() == ']';
}

}  // namespace

struct PrefixCache::Group {
  size_t first = 0;  // the group's lowest cell: its prefix is walked, its key decides who shares
  size_t size = 0;
  std::string key_hash;  // of the first cell's key (a few bytes per group, however many groups)
  std::once_flag walked;
  std::shared_ptr<const RunPrefix> prefix;
  std::atomic<size_t> left{0};  // cells not done yet
};

PrefixCache::PrefixCache(const SweepConfig& cfg, const std::vector<size_t>& cells) : cfg_(&cfg) {
  const bool push_schedule = scenario_from_json(cfg.base).phi_c_schedule.reference == ScheduleRef::push;
  for (size_t a = 0; a < cfg.axes.size(); ++a)
    if (!acts_from_onset(cfg.axes[a].path, push_schedule)) axes_.push_back(static_cast<int>(a));
  for (size_t cell : cells) {
    std::unique_ptr<Group>& g = groups_[group_of(cell)];
    if (!g) {
      g = std::make_unique<Group>();
      g->first = cell;
    }
    g->first = std::min(g->first, cell);
    ++g->size;
    ++g->left;
  }
}

PrefixCache::~PrefixCache() = default;

size_t PrefixCache::group_of(size_t cell) const {
  const std::vector<size_t> c = cfg_->coords(cell);
  size_t k = 0;
  for (int a : axes_) k = k * cfg_->axes[static_cast<size_t>(a)].values.size() + c[static_cast<size_t>(a)];
  return k;
}

std::string PrefixCache::key(const Json& cell_doc, const Scenario& sc) {
  Json key = cell_doc;
  for (Json& p : key["pushes"]) {
    p.erase("force");
    p.erase("duration");
    p.erase("shape");
  }
  if (sc.phi_c_schedule.reference == ScheduleRef::push) key["phi_c_schedule"].erase("values");
  return key.dump();
}

std::shared_ptr<const RunPrefix> PrefixCache::get(size_t cell, const Json& cell_doc, const Scenario& sc,
                                                  const Snapshot* start) {
  const auto it = groups_.find(group_of(cell));
  if (it == groups_.end() || it->second->size < 2) return nullptr;
  Group& g = *it->second;
  // walked once, from the group's first cell whichever cell asks first (the others wait);
  // the steps are counted once
  std::call_once(g.walked, [&] {
    const Scenario sc0 = cfg_->cell_scenario(g.first);
    g.key_hash = fnv1a_hex(key(cfg_->cell_json(g.first), sc0));
    g.prefix = run_prefix(make_model(sc0.model), sc0, start);
    if (g.prefix) steps_ += prefix_steps(*g.prefix);
  });
  if (fnv1a_hex(key(cell_doc, sc)) != g.key_hash) return nullptr;  // not the same run up to the onset
  return g.prefix;
}

void PrefixCache::done(size_t cell) {
  const auto it = groups_.find(group_of(cell));
  if (it != groups_.end() && --it->second->left == 0) it->second->prefix.reset();
}

CellResult run_cell(const SweepConfig& cfg, const SnapshotSet& snaps, size_t cell, PrefixCache* cache,
                    long* steps) {
  const Json doc = cfg.cell_json(cell);
  const Scenario sc = cfg.cell_scenario(cell);
  const Model m = make_model(sc.model);
  const Snapshot* start = nullptr;
  if (sc.start == StartKind::snapshot) {
    start = &snaps.snaps[snaps.index_of(cfg, cell)];
    if (!start->converged) {
      CellResult c;
      c.done = true;
      c.outcome = CellOutcome::no_gait;
      return c;
    }
  }
  if (cache) {
    const std::shared_ptr<const RunPrefix> p = cache->get(cell, doc, sc, start);
    if (p) {
      const RunResult r = simulate_from(*p, m, sc);
      if (steps) *steps = r.rk4_steps - prefix_steps(*p);
      return cell_result_from(r, cfg.horizon);
    }
  }
  const RunResult r = simulate(m, sc, start);
  if (steps) *steps = r.rk4_steps;
  return cell_result_from(r, cfg.horizon);
}

SweepOutcome run_sweep(const SweepConfig& cfg, const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  SweepOutcome out;
  SurvivalMap& map = out.map;
  const size_t n = cfg.cells();
  map.cells.assign(n, CellResult{});  // preallocated slots, one per cell
  map.shard = opt.shard;
  map.sharded = opt.sharded;

  validate_cells(cfg, opt.shard, threads);  // nothing is written for a config that cannot run
  std::unique_ptr<Journal> journal;
  size_t loaded = 0;
  if (!opt.journal_path.empty())
    journal = std::make_unique<Journal>(opt.journal_path, cfg, opt.shard, opt.sharded, map.cells, loaded);

  std::vector<size_t> todo;
  size_t mine = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!opt.shard.owns(i)) continue;
    ++mine;
    if (!map.cells[i].done) todo.push_back(i);
  }
  const SnapshotSet snaps = make_snapshots(cfg, threads, opt.shard, opt.stop);
  for (size_t k = 0; k < snaps.snaps.size(); ++k)
    map.snapshots.push_back(snaps.computed[k] ? snapshot_summary(snaps.snaps[k]) : Json(nullptr));

  std::unique_ptr<PrefixCache> prefixes;
  if (opt.share_prefixes) {
    prefixes = std::make_unique<PrefixCache>(cfg, todo);
    // a group's cells one after another, so that few prefixes are kept at a time
    std::stable_sort(todo.begin(), todo.end(),
                     [&](size_t a, size_t b) { return prefixes->group_of(a) < prefixes->group_of(b); });
  }
  std::mutex mu;
  long cell_steps = 0;  // under mu
  size_t done = mine - todo.size();
  std::string first_error, io_error;
  size_t first_error_cell = n;
  std::atomic<bool> failed{false};  // the journal cannot be written: stop taking cells
  if (opt.progress) opt.progress(done, mine);
  // dynamic schedule: cells end early when the walker falls or recovers, so their costs
  // differ by 10x; each cell builds its own walker (the per-thread Data) from the const Model
  #pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long k = 0; k < static_cast<long>(todo.size()); ++k) {
    if ((opt.stop && opt.stop->load()) || failed.load()) continue;
    const size_t cell = todo[static_cast<size_t>(k)];
    CellResult c;
    std::string err;
    long steps = 0;
    try {
      c = run_cell(cfg, snaps, cell, prefixes.get(), &steps);
    } catch (const std::exception& e) {
      err = e.what();
    }
    if (prefixes) prefixes->done(cell);
    std::lock_guard<std::mutex> lock(mu);
    if (!err.empty()) {
      if (cell < first_error_cell) first_error_cell = cell, first_error = err;
      continue;
    }
    map.cells[cell] = c;
    cell_steps += steps;
    try {  // nothing may leave the parallel region
      if (journal) journal->append(cell, c);
      ++done;
      if (opt.progress) opt.progress(done, mine);
    } catch (const std::exception& e) {
      if (io_error.empty()) io_error = e.what();
      failed = true;
    }
  }
  if (!io_error.empty())
    throw std::runtime_error(io_error + " (the journal keeps the cells written before; free the space and rerun to resume)");
  if (journal) journal->sync();
  if (!first_error.empty()) throw ConfigError("cell " + std::to_string(first_error_cell), first_error);
  out.interrupted = done < mine;
  map.run.threads = threads;
  map.run.cells_resumed = loaded;
  map.run.cells_run = done - (mine - todo.size());
  map.run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  map.run.peak_rss_mb = peak_rss_mb();
  map.run.rk4_steps = cell_steps + (prefixes ? prefixes->steps() : 0);
  for (size_t k = 0; k < snaps.snaps.size(); ++k)  // a snapshot's time is its walk from the start
    if (snaps.computed[k] && std::isfinite(snaps.snaps[k].time) && snaps.snaps[k].dt > 0)
      map.run.rk4_steps += std::lround(snaps.snaps[k].time / snaps.snaps[k].dt);
  if (!out.interrupted && journal) journal.reset();
  return out;
}

}  // namespace reinit
