#include "core/engine/batch.h"

#include <algorithm>
#include <optional>

#include "core/engine/run.h"
#include "core/io/config_io.h"
#include "core/io/error.h"
#include "core/physics/lanes.h"

namespace reinit {

const char* engine_name(Engine e) { return e == Engine::batch ? "batch" : "scalar"; }

namespace {

struct Lane {
  BatchJob job;
  std::optional<Run> run;
  bool active = false;
};

// the lanes and their structure-of-arrays state; lane j of the batch is column j
class Batch {
 public:
  Batch(int width, const BatchNext& next, const BatchDone& done)
      : w_(width), next_(next), done_(done), lanes_(static_cast<size_t>(width)),
        x_(static_cast<size_t>(kStateSize * width)), terms_(static_cast<size_t>(kTermsSize * width)),
        x0_(x_.size()), work_(rk4_work_size(width)), dt_(static_cast<size_t>(width)), fire_(dt_.size()) {}

  void run() {
    for (int j = 0; j < w_; ++j) refill(j);
    while (any_active() || waiting_) step();
  }

 private:
  bool any_active() const {
    return std::any_of(lanes_.begin(), lanes_.end(), [](const Lane& l) { return l.active; });
  }
  const Model& model() const {
    for (const Lane& l : lanes_)
      if (l.active) return l.job.m;
    return lanes_[0].job.m;
  }

  void step();
  void refill(int j);
  bool start(int j);
  void finish(int j);
  void fail(int j, std::exception_ptr e);
  void fill_idle(int j);

  const int w_;
  const BatchNext& next_;
  const BatchDone& done_;
  std::vector<Lane> lanes_;
  std::vector<double> x_, terms_, x0_, work_, dt_, fire_;
  LaneDiscrete disc_;
  LaneTrack track_;  // the lanes' peaks and lowest hip heights (a run's, while it is in the lane)
  std::optional<BatchJob> waiting_;  // a job with another model, until the lanes are free
  Json model_json_;                  // the running lanes' model parameters
  int n_active_ = 0;
  bool exhausted_ = false;  // next() had no job left
};

// one lockstep step: each lane's drive, the batch RK4 step, the lanes' event guards and
// bookkeeping as vectors (guards_lanes), then the events and rules of the lanes whose guard fired
// (the others only count the step; the stop rules need an event or the step count)
void Batch::step() {
  for (int j = 0; j < w_; ++j) {
    Lane& l = lanes_[static_cast<size_t>(j)];
    if (!l.active && (!exhausted_ || waiting_)) refill(j);
    while (l.active && !l.run->begin_step()) finish(j);  // finish() refills the lane
    if (!l.active) continue;
    Walker& wk = l.run->walker();
    wk.begin_lane_step();
    wk.take_kick(x_.data(), j, w_);
    disc_.set(j, wk.disc());
  }
  if (n_active_ == 0) return;
  for (int j = 0; j < w_; ++j)
    if (!lanes_[static_cast<size_t>(j)].active) fill_idle(j);
  const Model& m = model();
  x0_ = x_;
  rk4_lanes(w_, m, disc_, x_.data(), dt_.data(), work_.data(), terms_.data());
  guards_lanes(w_, m, disc_, x0_.data(), x_.data(), terms_.data(), track_, fire_.data());
  for (int j = 0; j < w_; ++j) {
    Lane& l = lanes_[static_cast<size_t>(j)];
    if (!l.active) continue;
    Walker& wk = l.run->walker();
    StepEvents ev;
    if (fire_[static_cast<size_t>(j)] != 0.0) {
      wk.stepped_from(x0_.data(), x_.data(), j, w_);
      ev = wk.events();
    } else {
      wk.counted();
    }
    if (!l.run->end_step(ev, true)) finish(j);
  }
}

// an idle lane steps a copy of an active lane (finite numbers), its results unused
void Batch::fill_idle(int j) {
  int src = 0;
  while (!lanes_[static_cast<size_t>(src)].active) ++src;
  for (int i = 0; i < kStateSize; ++i) x_[static_cast<size_t>(i * w_ + j)] = x_[static_cast<size_t>(i * w_ + src)];
  disc_.set(j, lanes_[static_cast<size_t>(src)].run->walker().disc());
  dt_[static_cast<size_t>(j)] = dt_[static_cast<size_t>(src)];
}

void Batch::finish(int j) {
  Lane& l = lanes_[static_cast<size_t>(j)];
  l.active = false;
  --n_active_;
  l.run->walker().sync(x_.data(), j, w_);
  double peak[6];
  for (int k = 0; k < 6; ++k) peak[k] = track_.peak[k][j];
  l.run->set_track(peak, track_.min_h[j]);
  try {
    const RunResult r = l.run->finish();
    done_(l.job, &r, nullptr);
  } catch (...) {
    done_(l.job, nullptr, std::current_exception());
  }
  l.run.reset();
  refill(j);
}

void Batch::fail(int j, std::exception_ptr e) {
  Lane& l = lanes_[static_cast<size_t>(j)];
  l.run.reset();
  done_(l.job, nullptr, e);
}

// the next job into lane j, if there is one its model allows
void Batch::refill(int j) {
  Lane& l = lanes_[static_cast<size_t>(j)];
  for (;;) {
    if (waiting_) {
      if (n_active_ > 0) return;  // the running lanes' model first
      l.job = std::move(*waiting_);
      waiting_.reset();
      model_json_ = to_json(l.job.m.params);
    } else {
      if (exhausted_ || !next_(l.job)) {
        exhausted_ = true;
        return;
      }
      Json mj = to_json(l.job.m.params);
      if (n_active_ == 0) {
        model_json_ = std::move(mj);
      } else if (mj != model_json_) {
        waiting_ = std::move(l.job);
        return;
      }
    }
    if (start(j)) return;
  }
}

// the lane's run from its job; false (the job reported) if it cannot start
bool Batch::start(int j) {
  Lane& l = lanes_[static_cast<size_t>(j)];
  try {
    if (l.job.prefix) {
      l.run.emplace(*l.job.prefix->run, l.job.m, l.job.sc);
      if (l.run->rk4_steps() > l.run->max_steps()) throw ConfigError("stop.duration", "shorter than the shared prefix");
    } else {
      l.run.emplace(l.job.m, l.job.sc, l.job.start, nullptr);
    }
  } catch (...) {
    fail(j, std::current_exception());
    return false;
  }
  const State& x = l.run->walker().state();
  for (int i = 0; i < kStateSize; ++i) x_[static_cast<size_t>(i * w_ + j)] = x[i];
  double peak[6];
  l.run->get_track(peak, track_.min_h[j]);
  for (int k = 0; k < 6; ++k) track_.peak[k][j] = peak[k];
  dt_[static_cast<size_t>(j)] = l.job.sc.dt;
  l.active = true;
  ++n_active_;
  return true;
}

}  // namespace

void run_batch(int width, const BatchNext& next, const BatchDone& done) {
  if (width <= 0) width = simd_lanes();
  width = std::clamp(width, 1, kMaxLanes);
  while (width & (width - 1)) --width;  // 1, 2, 4 or 8
  Batch b(width, next, done);
  b.run();
}

int width_for(size_t jobs, int threads, int width) {
  int w = width > 0 ? width : simd_lanes();
  const size_t share = (jobs + static_cast<size_t>(std::max(threads, 1)) - 1) / static_cast<size_t>(std::max(threads, 1));
  while (w > 1 && static_cast<size_t>(w / 2) >= share) w /= 2;
  return w;
}

std::vector<RunResult> run_jobs(std::vector<BatchJob> jobs, Engine engine, int width) {
  std::vector<RunResult> out(jobs.size());
  std::exception_ptr first;
  size_t first_at = jobs.size(), k = 0;
  for (size_t i = 0; i < jobs.size(); ++i) jobs[i].id = i;
  auto next = [&](BatchJob& job) {
    if (k >= jobs.size()) return false;
    job = std::move(jobs[k++]);
    return true;
  };
  auto done = [&](const BatchJob& job, const RunResult* r, std::exception_ptr e) {
    if (r) out[job.id] = *r;
    if (e && job.id < first_at) first = e, first_at = job.id;
  };
  if (engine == Engine::batch) {
    run_batch(width, next, done);
  } else {
    BatchJob job;
    while (next(job)) {
      try {
        const RunResult r = job.prefix ? simulate_from(*job.prefix, job.m, job.sc) : simulate(job.m, job.sc, job.start);
        done(job, &r, nullptr);
      } catch (...) {
        done(job, nullptr, std::current_exception());
      }
    }
  }
  if (first) std::rethrow_exception(first);
  return out;
}

}  // namespace reinit
