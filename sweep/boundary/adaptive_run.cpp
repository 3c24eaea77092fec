#include "sweep/boundary/adaptive_run.h"

#include <chrono>
#include <memory>

#include <omp.h>

#include "sweep/run/cell_loop.h"

namespace reinit {

namespace {

// what the stages share: the cells run so far (from the journal too), and the work counters
struct Stages {
  const SweepConfig& cfg;
  const SweepOptions& opt;
  const SnapshotSet& snaps;
  int threads;
  SurvivalMap known;
  std::unique_ptr<Journal> journal;
  long steps = 0;
  size_t cells_run = 0;

  // run the cells not known yet; false when stopped
  bool run(const std::vector<size_t>& cells) {
    std::vector<size_t> todo;
    for (size_t c : cells)
      if (!known.cells[c].done) todo.push_back(c);
    const std::unique_ptr<PrefixCache> prefixes = opt.share_prefixes ? plan_prefixes(cfg, todo) : nullptr;
    CellLoop loop(cfg, snaps, opt, known, journal.get(), prefixes.get(), cells.size());
    loop.done = cells.size() - todo.size();
    loop.run(todo, threads);
    loop.finish();
    steps += loop.cell_steps + (prefixes ? prefixes->steps() : 0);
    cells_run += loop.done - (cells.size() - todo.size());
    return loop.done == cells.size();
  }
};

// the map's cells: those this run owns, run (or verified) from `known`, filled from the fill
void compose(const AdaptiveFill& fill, const std::vector<size_t>& verified, const SurvivalMap& known, AdaptiveRun& out) {
  const size_t n = known.cells.size();
  out.state.assign(n, CellState::open);
  out.verified.assign(n, 0);
  out.fill.assign(n, CellOutcome::walking);
  for (size_t c : verified) out.verified[c] = 1;
  for (size_t c = 0; c < n; ++c) {
    if (!fill.owns_cell(c) || fill.state(c) == CellState::open) continue;
    out.state[c] = fill.state(c);
    CellResult& slot = out.sweep.map.cells[c];
    if (fill.state(c) == CellState::run || out.verified[c]) {
      slot = known.cells[c];
      out.fill[c] = fill.outcome(c);
    } else {
      slot = CellResult{};
      slot.done = true;
      slot.outcome = fill.outcome(c);
    }
  }
}

}  // namespace

AdaptiveRun run_adaptive(const AdaptiveSweep& s, const SweepOptions& opt, const std::function<void(const std::string&)>& on_stage) {
  const auto t0 = std::chrono::steady_clock::now();
  const SweepConfig& cfg = s.cfg;
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  const Refinement ref(cfg.shape(), s.spec.initial);
  std::function<bool(size_t)> owns;
  if (opt.sharded) owns = [shard = opt.shard](size_t box) { return shard.owns(box); };
  AdaptiveFill fill(ref, owns);
  validate_cells(cfg, Shard{}, threads);  // which cells run depends on results: check them all
  const SnapshotSet snaps = make_snapshots(cfg, threads, Shard{}, opt.stop);
  Stages st{cfg, opt, snaps, threads, SurvivalMap{}, nullptr};
  st.known.cells.assign(cfg.cells(), CellResult{});
  size_t loaded = 0;
  // cells are cells of the grid whatever the shard, so the journal is not tied to one
  if (!opt.journal_path.empty()) st.journal = std::make_unique<Journal>(opt.journal_path, cfg, Shard{}, false, st.known.cells, loaded);

  AdaptiveRun out;
  bool finished = true;
  for (int level = 0; level <= ref.levels() && finished; ++level) {
    const std::vector<size_t> todo = fill.decide(level);
    if (on_stage) on_stage("level " + std::to_string(level) + "/" + std::to_string(ref.levels()) + ": ");
    finished = st.run(todo);
    if (finished)
      for (size_t c : todo) fill.set_run(c, st.known.cells[c].outcome);
  }
  std::vector<size_t> verified;
  if (finished && s.spec.verify > 0) {
    verified = verify_sample(fill, cfg.cells(), s.spec.verify);
    if (on_stage) on_stage("verify: ");
    finished = st.run(verified);
  }
  out.sweep.interrupted = !finished;
  SurvivalMap& map = out.sweep.map;
  map.cells.assign(cfg.cells(), CellResult{});
  map.shard = opt.shard;
  map.sharded = opt.sharded;
  for (size_t k = 0; k < snaps.snaps.size(); ++k)
    map.snapshots.push_back(snaps.computed[k] ? snapshot_summary(snaps.snaps[k]) : Json(nullptr));
  if (finished) compose(fill, verified, st.known, out);
  map.run.threads = threads;
  map.run.cells_resumed = loaded;
  map.run.cells_run = st.cells_run;
  map.run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  map.run.peak_rss_mb = peak_rss_mb();
  map.run.rk4_steps = st.steps + snapshot_steps(snaps);
  return out;
}

}  // namespace reinit
