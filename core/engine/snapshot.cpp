#include "core/engine/snapshot.h"

#include "core/engine/snapshot_io.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace reinit {

namespace {

// walk on until successive left-BSP sections repeat within the tolerance
Snapshot converge(Walker& w, const SnapshotParams& sp, double t_offset) {
  Snapshot best;
  State prev_section;
  double prev_t = NAN;
  int strides = 0;
  const double t_max = 1e4;
  while (w.t() < t_max) {
    const StepEvents ev = w.advance();
    if (ev.diverged || ev.fell) break;
    if (!ev.left_bsp) continue;
    const double t_bsp = w.bsps().back().t;
    const State sec = w.left_bsp_section();
    ++strides;
    if (strides > 1) {
      const double res = section_distance(w.model().params.ground, sec, prev_section);
      Snapshot s = w.snapshot();
      s.section = sec;
      s.strides = strides;
      s.residual = res;
      s.period = t_bsp - prev_t;
      s.time = t_offset + w.t();
      s.converged = strides >= sp.min_strides && res < sp.tolerance;
      best = s;
      if (s.converged || strides >= sp.max_strides) return best;
    }
    prev_section = sec;
    prev_t = t_bsp;
  }
  best.converged = false;
  best.time = t_offset + w.t();
  best.strides = strides;
  if (strides < 2) best.residual = NAN;
  return best;
}

// a visitor of the numeric fields and connection lists only (Self supplies num() and list());
// flags, names and choices are left as they are
template <class Self>
struct NumbersOnly {
  void integer(const char*, int&, int, int) {}
  void flag(const char*, bool&) {}
  void text(const char*, std::string&) {}
  template <class E>
  void choice(const char*, E&, std::initializer_list<std::pair<const char*, E>>) {}
  void numbers(const char*, std::vector<double>&, const char*, Range) {}
  template <class T>
  void object(const char*, T& sub) {
    visit_fields(sub, static_cast<Self&>(*this));
  }
};

// the numeric fields and connection lists of a parameter set, in field order
struct Collect : NumbersOnly<Collect> {
  std::vector<double> nums;
  std::vector<const std::vector<Weight>*> weights;
  void num(const char*, double& v, const char*, Range) { nums.push_back(v); }
  void list(const char*, std::vector<Weight>& l) { weights.push_back(&l); }
};

bool same_pair(const Weight& a, const Weight& b) { return a.from == b.from && a.to == b.to; }

// b's connections, each weight ramped from a's weight of the same (from, to) pair (0 if a has
// none), then a's connections that b lacks, fading out
std::vector<Weight> lerp_weights(const std::vector<Weight>& a, const std::vector<Weight>& b, double t) {
  std::vector<Weight> out;
  for (const Weight& wb : b) {
    double w0 = 0.0;
    for (const Weight& wa : a)
      if (same_pair(wa, wb)) w0 = wa.w;
    Weight e = wb;
    e.w = (1 - t) * w0 + t * wb.w;
    out.push_back(e);
  }
  for (const Weight& wa : a)
    if (std::none_of(b.begin(), b.end(), [&](const Weight& wb) { return same_pair(wa, wb); })) {
      Weight e = wa;
      e.w = (1 - t) * wa.w;
      out.push_back(e);
    }
  return out;
}

// moves every number of the visited (target) parameters from the collected start values
struct Lerp : NumbersOnly<Lerp> {
  Lerp(const Collect& from, double frac) : a(from), t(frac) {}
  const Collect& a;
  double t;
  size_t num_i = 0, list_i = 0;
  void num(const char*, double& v, const char*, Range) { v = (1 - t) * a.nums[num_i++] + t * v; }
  void list(const char*, std::vector<Weight>& l) { l = lerp_weights(*a.weights[list_i++], l, t); }
};

}  // namespace

ModelParams lerp_params(const ModelParams& a, const ModelParams& b, double t) {
  ModelParams pa = a, out = b;
  Collect from;
  visit_fields(pa, from);
  Lerp lerp{from, t};
  visit_fields(out, lerp);
  return out;
}

// the gait of sc's model reached from the default model's steady gait s0: every numeric model
// parameter moved linearly over ramp_time (piecewise constant, 50 ms pieces), then on to a
// steady gait of this model
Snapshot continue_snapshot(const Model& m, const Scenario& sc, const Model& m0, const Snapshot& s0) {
  Walker w(m0, sc.dt);
  w.start_from(s0);
  const long ramp = std::lround(sc.snapshot.ramp_time / sc.dt);
  const long piece = std::max(1L, std::lround(0.05 / sc.dt));
  Model cur = m0;
  for (long n = 0; n < ramp; ++n) {
    if (n % piece == 0) {
      const double t = std::min(1.0, (static_cast<double>(n) + 0.5 * static_cast<double>(piece)) / static_cast<double>(ramp));
      cur = make_model(lerp_params(m0.params, sc.model, t));
      w.set_model(cur);
      w.disc().phi_c = cur.params.posture.phi_c_normal;
    }
    const StepEvents ev = w.advance();
    if (ev.diverged || ev.fell) {
      Snapshot bad;
      bad.time = s0.time + w.t();
      bad.residual = NAN;
      return bad;  // not converged: the gait was lost on the way
    }
  }
  w.set_model(m);
  w.disc().phi_c = sc.model.posture.phi_c_normal;
  return converge(w, sc.snapshot, s0.time);  // converge adds this walker's clock (ramp included)
}

Snapshot make_snapshot(const Model& m, const Scenario& sc) {
  if (!sc.snapshot.file.empty()) return load_snapshot_file(sc.snapshot.file, m, sc.dt, sc.snapshot.file_checksum);
  if (!sc.snapshot.continuation) {
    Walker w(m, sc.dt);
    w.start_initial(sc.initial);
    w.disc().phi_c = sc.model.posture.phi_c_normal;
    return converge(w, sc.snapshot, 0.0);
  }
  Scenario base = sc;
  base.model = ModelParams{};
  base.snapshot.continuation = false;
  const Model m0 = make_model(base.model);
  const Snapshot s0 = make_snapshot(m0, base);
  if (!s0.converged) return s0;
  return continue_snapshot(m, sc, m0, s0);
}

}  // namespace reinit
