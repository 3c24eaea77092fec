// The walker's events against crossings found independently, through the production walker:
// from the state before a step in which an event fires, the crossing is located by bisection on
// the substep h (the walker stepped once with dt = h, its own RK4 kernel), so the event's true
// time and values within the step are known; the walker's linear interpolation must agree to
// O(dt^2), while the step's end (no interpolation) is off by up to dt. Touchdown (the BSP time
// t2, phi_2, the anchor) and the posture-neuron onset (t1, phi_1). The fall is
// taken at the end of its step: against the same run at dt / 20 it lies within one step after.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/engine/simulate.h"
#include "core/engine/walker.h"
#include "core/physics/dynamics.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// the state after one RK4 step of h from (x, d): the production walker stepped once at dt = h
State stepped(const Model& m, const Snapshot& base, const State& x, const Discrete& d, double h) {
  Walker v(m, h);
  Snapshot s = base;
  s.x = x;
  s.disc = d;
  v.start_from(s);
  v.advance();
  return v.state();
}

// the h in (0, dt] where g of the stepped state changes sign (g(x) at h = 0 and g at dt differ in sign)
double crossing(const std::function<double(double)>& g_at, double dt) {
  double lo = 0, hi = dt;
  const bool rising = g_at(dt) > g_at(0);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    ((g_at(mid) > 0) == rising ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Worst {
  double t2 = 0, phi2 = 0, hip = 0, anchor = 0, t1 = 0, phi1 = 0;
  double end_t2 = 0;  // how far the step's end lies from the crossing (what no interpolation gives)
  int bsps = 0, onsets = 0;
};

}  // namespace

TEST_CASE("touchdown and posture-onset events agree with crossings located within their step", "[events]") {
  const test::SteadyGait& g = test::steady_gait(4.0);
  const Model& m = g.m;
  const double dt = g.sc.dt;
  REQUIRE(dt == 5e-4);
  Walker w(m, dt);
  w.start_from(g.snap);
  Worst worst;
  double want_t1[2] = {NAN, NAN}, want_phi1[2] = {NAN, NAN};  // the reference onsets, kept to the leg's BSP
  while (worst.bsps < 6 && w.t() < 4.0) {
    const State x0 = w.state();
    const Discrete d0 = w.disc();
    const double t0 = w.t();
    const size_t before = w.bsps().size();
    const StepEvents ev = w.advance();
    const auto at = [&](double h) { return stepped(m, g.snap, x0, d0, h); };
    for (Leg leg : {kLeft, kRight}) {
      if (!ev.t1[leg]) continue;  // the leg's posture neuron u_p crossed 0 in this step
      const int iu = leg == kLeft ? ix::up1 : ix::up2;
      const double h = crossing([&](double hh) { return at(hh)[iu]; }, dt);
      want_t1[leg] = t0 + h;
      want_phi1[leg] = knee_angle(at(h), leg);
    }
    if (w.bsps().size() == before) continue;
    const BspRecord& r = w.bsps().back();
    const double h = crossing([&](double hh) { return clearance(m, at(hh), r.leg); }, dt);
    const State xs = at(h);
    worst.t2 = std::max(worst.t2, std::fabs(r.t - (t0 + h)));
    worst.end_t2 = std::max(worst.end_t2, std::fabs(w.t() - (t0 + h)));
    worst.phi2 = std::max(worst.phi2, std::fabs(r.phi - knee_angle(xs, r.leg)));
    worst.hip = std::max(worst.hip, std::fabs(r.hip_speed - xs[ix::xd1]));
    worst.anchor = std::max(worst.anchor, std::fabs(w.disc().anchor[r.leg] - ankle(m, xs, r.leg).x));
    if (std::isfinite(want_t1[r.leg])) {
      worst.t1 = std::max(worst.t1, std::fabs(r.t1 - want_t1[r.leg]));
      worst.phi1 = std::max(worst.phi1, std::fabs(r.phi1 - want_phi1[r.leg]));
      ++worst.onsets;
    }
    want_t1[r.leg] = want_phi1[r.leg] = NAN;
    ++worst.bsps;
  }
  REQUIRE(worst.bsps == 6);
  INFO("worst gaps over 6 BSPs: t2 " << worst.t2 << " s (the step's end: " << worst.end_t2 << " s), phi2 " << worst.phi2
                                     << " rad, hip speed " << worst.hip << " m/s, anchor " << worst.anchor << " m; over "
                                     << worst.onsets << " onsets: t1 " << worst.t1 << " s, phi1 " << worst.phi1 << " rad");
  // measured: t2 1.0e-6 s against 3.9e-4 s for the step's end, phi2 4.2e-6 rad, anchor 1.1e-6 m,
  // t1 1.0e-6 s, phi1 2.6e-5 rad (the knee turns faster at the onset); bounds 10x those. The hip
  // speed at the BSP is interpolated too, but the stiff ground springs of the stance foot make
  // it curve within a step (1.3e-3 m/s measured): no bound that would tell interpolation apart
  CHECK(worst.end_t2 > 1e-4);  // the case can tell: no interpolation would be this far off
  CHECK(worst.t2 < 1e-5);
  CHECK(worst.phi2 < 4e-5);
  CHECK(worst.anchor < 1e-5);
  REQUIRE(worst.onsets >= 4);
  CHECK(worst.t1 < 1e-5);
  CHECK(worst.phi1 < 2.5e-4);
}

TEST_CASE("a fall is taken at the end of the step in which the hip crosses its threshold", "[events]") {
  const test::SteadyGait& g = test::steady_gait(4.0);
  const Model& m = g.m;
  const double dt = g.sc.dt;
  // a backward jump of the hip speed at t = 0 (a state perturbation): the walker falls
  Scenario sc = g.sc;
  Perturbation p;
  p.onset.after = OnsetRef::time;
  p.onset.time = 0.0;
  p.delta.v[ix::xd1] = -1.5;
  sc.perturb = {p};
  const RunResult r = simulate(m, sc, &g.snap);
  REQUIRE(r.outcome != Outcome::walking);
  REQUIRE(r.outcome != Outcome::diverged);
  // the same jump on the production walker, stepped to the fall, the crossing located in that step
  Walker w(m, dt);
  w.start_from(g.snap);
  w.kick(perturbation_jump(p));
  const double threshold = m.params.fall.hip_height;
  const auto above = [&](const State& x) { return x[ix::x2] - terrain_height(m.params.ground, x[ix::x1]) - threshold; };
  State x0 = w.state();
  Discrete d0 = w.disc();
  double t0 = 0;
  bool first = true;
  for (;;) {
    x0 = w.state();  // after the kick: advance() added it to the state before this step's start
    d0 = w.disc();
    t0 = w.t();
    const StepEvents ev = w.advance();
    if (first) {
      x0 = w.state();  // the kicked start is not readable before the step; the first step cannot fall
      first = false;
      REQUIRE_FALSE(ev.fell);
      continue;
    }
    if (ev.fell) break;
    REQUIRE(w.t() < 4.0);
  }
  CHECK(r.fall_time == w.t());  // simulate's fall is the walker's
  const double h = crossing([&](double hh) { return above(stepped(m, g.snap, x0, d0, hh)); }, dt);
  REQUIRE(above(x0) > 0);  // the step began above the threshold
  const double lag = r.fall_time - (t0 + h);
  INFO("hip below " << threshold << " m at " << t0 + h << " s (located), fall recorded at " << r.fall_time << " s");
  CHECK(lag >= 0);
  CHECK(lag < dt);
}
