// Whole-gait properties: the default walks, converges in dt, agrees with the reference
// snapshot, starts independent of rounding, continues exactly from a snapshot, and falls the
// right way when pushed hard.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/engine/simulate.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

struct Gait {
  Snapshot snap;
  RunResult run;
};

Gait walk(double dt, double seconds) {
  Scenario sc;
  sc.dt = dt;
  sc.stop.duration = seconds;
  const Model m = make_model(sc.model);
  Gait g;
  g.snap = make_snapshot(m, sc);
  REQUIRE(g.snap.converged);
  g.run = simulate(m, sc, &g.snap);
  return g;
}

}  // namespace

TEST_CASE("the default model walks 30 s, and speed and step period converge in dt", "[walker]") {
  const Gait a = walk(5e-4, 30.0), b = walk(2e-4, 30.0);
  INFO("dt 5e-4: speed " << a.run.mean_speed << " period " << a.run.step_period);
  INFO("dt 2e-4: speed " << b.run.mean_speed << " period " << b.run.step_period);
  REQUIRE(a.run.outcome == Outcome::walking);
  REQUIRE(b.run.outcome == Outcome::walking);
  CHECK(a.run.t_end == Approx(30.0));
  CHECK(a.run.n_bsps >= 55);
  // measured: 7.0e-5 (speed) and 6.4e-5 (period) from dt 5e-4 to 2e-4; the bounds are 3x that.
  // The gap is the events' (touchdowns and BSPs are taken at the step that crosses them), not
  // the RK4's: a planted lower-order stage (k3 from k1) leaves it at 7.2e-5. The order itself is
  // tested through the lanes' kernel in tests/rk4_test.cpp, which that plant fails
  CHECK(std::fabs(a.run.mean_speed / b.run.mean_speed - 1) < 2e-4);
  CHECK(std::fabs(a.run.step_period / b.run.step_period - 1) < 2e-4);
  // the neighbourhood docs/model.md reports for this reading (0.824 m/s, 0.516 s, 0.425 m)
  CHECK(a.run.mean_speed == Approx(0.824).epsilon(0.03));
  CHECK(a.run.step_period == Approx(0.516).epsilon(0.03));
  CHECK(a.run.step_length == Approx(0.425).epsilon(0.03));
  CHECK(a.run.min_hip_height > 0.8);
  WARN("dt 5e-4: speed " << a.run.mean_speed << " m/s, period " << a.run.step_period
       << " s; dt 2e-4: speed " << b.run.mean_speed << " m/s, period " << b.run.step_period << " s");
}

TEST_CASE("the snapshot agrees with the reference implementation's", "[walker][reference]") {
  const Json ref = read_json_file(test::reference_path("rhs-vectors.json"));
  Scenario sc;
  sc.dt = 2e-4;  // the reference's step
  const Model m = make_model(sc.model);
  const Snapshot s = make_snapshot(m, sc);
  REQUIRE(s.converged);
  const Json& r = ref["samples"][0];
  INFO("snapshot at " << s.time << " s, reference left BSP at " << ref["left_bsp_time"].get<double>());
  // both take their 20th left BSP (phase-matched); a different transient shows only as the
  // touchdown's position within a step
  // measured gaps (docs/model.md): 0.4 ms (two steps), angles 1.0e-4 rad at most, x1 0.47 mm,
  // x2 8e-6 m; each bound about 2.5-3x its gap, so a real change of the gait fails it
  CHECK(std::fabs(s.time - ref["left_bsp_time"].get<double>()) < 1e-3);
  for (int i = ix::x3; i <= ix::x6; ++i) CHECK(std::fabs(s.x[i] - r["state"][i].get<double>()) < 3e-4);
  CHECK(std::fabs(s.x[ix::x1] - r["state"][0].get<double>()) < 1.5e-3);
  CHECK(std::fabs(s.x[ix::x2] - r["state"][1].get<double>()) < 3e-5);
}

TEST_CASE("the start does not depend on the last bit of cos()", "[walker][start]") {
  // for start angles a few ulps apart the feet start anchored, neither penetrates, and no
  // ground force (in particular no foot damping) acts at t = 0
  const Model m = make_model(ModelParams{});
  StartParams sp;
  double x3 = sp.x3;
  for (int k = 0; k < 200; ++k, x3 = std::nextafter(x3, 1.0)) {
    StartParams s = sp;
    s.x3 = x3;
    s.x4 = x3;
    Walker w(m, 5e-4);
    w.start_initial(s);
    INFO("x3 = x4 = " << x3);
    REQUIRE(w.disc().contact[kLeft]);
    REQUIRE(w.disc().contact[kRight]);
    REQUIRE(clearance(m, w.state(), kLeft) >= 0.0);
    REQUIRE(clearance(m, w.state(), kRight) >= 0.0);
    REQUIRE(std::min(clearance(m, w.state(), kLeft), clearance(m, w.state(), kRight)) < 1e-14);
    State dx;
    Terms t;
    rhs(m, w.disc(), w.state(), dx, &t);
    for (double f : t.F_g) REQUIRE(f == 0.0);
  }
  // and no BSP is counted for a foot that is already down at t = 0
  Walker d(m, 5e-4);
  d.start_initial(sp);
  for (int i = 0; i < 20; ++i) d.advance();
  CHECK(d.bsps().empty());
}

TEST_CASE("a run from a snapshot continues the run it was taken from, bit for bit",
          "[walker][snapshot]") {
  const Model m = make_model(ModelParams{});
  Walker w(m, 5e-4);
  w.start_initial(StartParams{});
  int left = 0;
  for (long n = 0; left < 5 && n < 40000; ++n) left += w.advance().left_bsp ? 1 : 0;  // 20 s at most
  REQUIRE(left == 5);
  const Snapshot s = w.snapshot();
  const size_t before = w.bsps().size();
  const double t_snap = w.t();
  Walker v(m, 5e-4);
  v.start_from(s);
  for (int i = 0; i < 4000; ++i) {
    w.advance();
    v.advance();
  }
  CHECK((w.state() - v.state()).cwiseAbs().maxCoeff() == 0.0);
  // the discrete state and the BSP records continue too (times relative to the snapshot)
  for (Leg leg : {kLeft, kRight}) {
    CHECK(w.disc().contact[leg] == v.disc().contact[leg]);
    CHECK(w.disc().anchor[leg] == v.disc().anchor[leg]);
  }
  REQUIRE(v.bsps().size() >= 3);
  REQUIRE(w.bsps().size() == before + v.bsps().size());
  for (size_t k = 0; k < v.bsps().size(); ++k) {
    const BspRecord &a = w.bsps()[before + k], &b = v.bsps()[k];
    INFO("BSP " << k << " after the snapshot");
    CHECK(a.leg == b.leg);
    CHECK(a.phi == b.phi);
    CHECK(a.hip_speed == b.hip_speed);
    CHECK(a.phi_c == b.phi_c);
    CHECK(a.step_length == Approx(b.step_length).margin(1e-12));
    CHECK(a.t - t_snap == Approx(b.t).margin(1e-9));
    CHECK(std::isfinite(b.t1) == std::isfinite(a.t1));
    if (std::isfinite(a.t1)) {
      CHECK(a.t1 - t_snap == Approx(b.t1).margin(1e-9));
      CHECK(a.phi1 == b.phi1);
    }
  }
}

TEST_CASE("pushes: a small one is survived, a hard backward one falls backward, a hard forward "
          "one falls forward", "[walker][push]") {
  Scenario sc;
  sc.stop.duration = 8.0;
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  REQUIRE(snap.converged);
  Push p = test::push_after(OnsetRef::left_bsp, 2, 0.2);
  auto run = [&](double F) {
    Scenario s = sc;
    p.force = F;
    s.pushes = {p};
    return simulate(m, s, &snap);
  };
  const RunResult small = run(20.0), back = run(1500.0), fwd = run(-1500.0);
  CHECK(small.outcome == Outcome::walking);
  CHECK(back.outcome == Outcome::fell_backward);
  CHECK(fwd.outcome == Outcome::fell_forward);
  // the backward push slows the hip before the fall
  CHECK(back.fall_time < 8.0);
  CHECK(back.min_hip_height < 0.5);
}

TEST_CASE("too large a step diverges and is reported, not crashed", "[walker][diverge]") {
  Scenario sc;
  sc.start = StartKind::initial;
  sc.dt = 3e-3;
  sc.stop.duration = 2.0;
  const Model m = make_model(sc.model);
  const RunResult r = simulate(m, sc, nullptr);
  CHECK(r.outcome == Outcome::diverged);
  CHECK(r.fall_time < 2.0);
}

TEST_CASE("the posture controller sets the knee at the BSP by phi_c", "[walker][posture]") {
  // the knee angle at the scheduled BSP rises monotonically with phi_c, and the posture neuron
  // starts firing (t1) a fraction of a step before that BSP
  Scenario sc;
  sc.stop.duration = 2.0;
  sc.phi_c_schedule.reference = ScheduleRef::start;
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  double prev = -kInf;
  for (double phi : {-0.25, -0.15, -0.05, 0.05, 0.15}) {
    sc.phi_c_schedule.values = {-0.1, phi};
    const RunResult r = simulate(m, sc, &snap);
    REQUIRE(r.bsps.size() >= 2);
    const BspRecord& b = r.bsps[1];
    INFO("phi_c " << phi << ": knee at BSP " << b.phi << ", t2 - t1 " << b.t - b.t1);
    CHECK(b.phi_c == phi);
    CHECK(b.phi > prev);
    CHECK(b.t1 < b.t);
    CHECK(b.t - b.t1 < 0.3);
    prev = b.phi;
  }
}

TEST_CASE("a continuation start reaches gaits the fixed start cannot", "[walker][continuation]") {
  // time scale 1.2 falls from the fixed start but walks when reached from the default gait
  Scenario sc;
  sc.model.neural.time_scale = 1.2;
  sc.stop.duration = 10.0;
  const Model m = make_model(sc.model);
  const Snapshot fixed = make_snapshot(m, sc);
  CHECK(!fixed.converged);
  sc.snapshot.continuation = true;
  const Snapshot cont = make_snapshot(m, sc);
  REQUIRE(cont.converged);
  CHECK(cont.time > sc.snapshot.ramp_time);
  const RunResult r = simulate(m, sc, &cont);
  CHECK(r.outcome == Outcome::walking);
  // a faster CPG (1.2 < 1.25) walks with a shorter step period than the default's 0.516 s
  CHECK(r.step_period < 0.51);
  // and at the default parameters the ramp is a no-op: the same gait as the plain snapshot
  Scenario d;
  d.snapshot.continuation = true;
  d.stop.duration = 10.0;
  const Model md = make_model(d.model);
  const Snapshot sd = make_snapshot(md, d);
  REQUIRE(sd.converged);
  CHECK(simulate(md, d, &sd).step_period == Approx(0.516).epsilon(0.01));
}

TEST_CASE("scenario forms that must agree do, bit for bit", "[walker][scenario]") {
  Scenario sc;
  sc.stop.duration = 6.0;
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  REQUIRE(snap.converged);
  const RunResult plain = simulate(m, sc, &snap);
  auto same = [](const RunResult& a, const RunResult& b) {
    if (a.bsps.size() != b.bsps.size()) return false;
    for (size_t i = 0; i < a.bsps.size(); ++i)
      if (a.bsps[i].t != b.bsps[i].t || a.bsps[i].phi != b.bsps[i].phi) return false;
    return a.outcome == b.outcome && a.distance == b.distance && a.min_hip_height == b.min_hip_height;
  };
  // a push of 0 N changes nothing
  Scenario zero = sc;
  zero.pushes = {test::push_after(OnsetRef::left_bsp, 1, 0.0)};
  CHECK(same(plain, simulate(m, zero, &snap)));
  // a schedule of phi_c_normal values changes nothing
  Scenario normal = zero;
  normal.phi_c_schedule.values = {-0.1, -0.1, -0.1};
  CHECK(same(plain, simulate(m, normal, &snap)));
  // the same push by absolute time or as a delay after the BSP at that time
  Scenario by_bsp = sc;
  const Push p = test::push_after(OnsetRef::left_bsp, 1, 0.2, 40.0);
  by_bsp.pushes = {p};
  const RunResult rb = simulate(m, by_bsp, &snap);
  REQUIRE(std::isfinite(rb.first_push_time));
  Scenario by_time = sc;
  Push q = p;
  q.onset.after = OnsetRef::time;
  q.onset.time = rb.first_push_time;
  by_time.pushes = {q};
  const RunResult rt = simulate(m, by_time, &snap);
  CHECK(rt.first_push_time == rb.first_push_time);
  CHECK(same(rb, rt));
  CHECK(!same(plain, rb));  // and the push did something
  // the posture controller switched off equals one whose gains are all zero
  Scenario off = sc, zero_gain = sc;
  off.model.posture.enabled = false;
  zero_gain.model.posture.p_b1 = zero_gain.model.posture.p_b2 = zero_gain.model.posture.alpha = 0.0;
  off.start = zero_gain.start = StartKind::initial;
  CHECK(same(simulate(make_model(off.model), off, nullptr),
             simulate(make_model(zero_gain.model), zero_gain, nullptr)));
}

TEST_CASE("a run resumed from a shared prefix equals the run from the start, bit for bit",
          "[walker][prefix]") {
  Scenario sc = test::scenario_until(10.0, 12);
  Push p = test::push_after(OnsetRef::any_bsp, 0, 0.15);
  for (int k = 0; k < 3; ++k) {
    p.onset.index = 2 + k;
    sc.pushes.push_back(p);
  }
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  REQUIRE(snap.converged);
  const std::shared_ptr<const RunPrefix> prefix = run_prefix(m, sc, &snap);
  REQUIRE(prefix);
  // cells that differ from the prefix's scenario only from the first onset on
  int walked = 0, fell = 0;
  for (double F : {10.0, 40.0, 90.0})
    for (double dur : {0.1, 0.05})
      for (double phi : {-0.15, 0.05}) {
        Scenario c = sc;
        for (Push& q : c.pushes) q.force = F, q.duration = dur;
        c.pushes[1].shape = PushShape::half_sine;
        c.phi_c_schedule.values = {phi, -0.1, phi};
        const RunResult a = simulate(m, c, &snap), b = simulate_from(*prefix, m, c);
        INFO("F " << F << " duration " << dur << " phi_c " << phi);
        CHECK(a.outcome == b.outcome);
        CHECK(a.t_end == b.t_end);
        CHECK(a.distance == b.distance);
        CHECK(a.min_hip_height == b.min_hip_height);
        CHECK(a.steps_to_recover == b.steps_to_recover);
        CHECK(a.peak_torque.knee == b.peak_torque.knee);
        REQUIRE(a.bsps.size() == b.bsps.size());
        for (size_t i = 0; i < a.bsps.size(); ++i) CHECK(a.bsps[i].phi == b.bsps[i].phi);
        (a.outcome == Outcome::walking ? walked : fell)++;
      }
  CHECK(walked > 0);  // the cases span survival and falls
  CHECK(fell > 0);
}

TEST_CASE("on a slope: the section distance ignores the climb, the start puts the lower foot on "
          "the ground", "[walker][slope]") {
  ModelParams p;
  p.ground.terrain = TerrainKind::slope;
  p.ground.slope = 0.05;
  const Model m = make_model(p);
  // the same state one stride further up the slope is the same section
  State a = State::Zero();
  a[ix::x1] = 0.3;
  a[ix::x2] = 0.9;
  a[ix::u(3)] = 0.4;
  State b = a;
  b[ix::x1] += 0.845;
  b[ix::x2] += 0.05 * 0.845;
  CHECK(section_distance(m.params.ground, a, b) < 1e-12);
  b[ix::u(3)] += 0.25;
  CHECK(section_distance(m.params.ground, a, b) == Approx(0.25));
  // an asymmetric start: the lower ankle touches the terrain under it, the other is above
  StartParams s;
  s.x3 = s.x4 = 0.3;
  s.x5 = s.x6 = -0.2;
  Walker w(m, 5e-4);
  w.start_initial(s);
  const double cl = clearance(m, w.state(), kLeft), cr = clearance(m, w.state(), kRight);
  CHECK(std::min(cl, cr) >= 0.0);
  CHECK(std::min(cl, cr) < 1e-12);
  CHECK(std::max(cl, cr) > 0.0);
  CHECK((w.disc().contact[kLeft] || w.disc().contact[kRight]));
}

TEST_CASE("a run that goes on after its fall reports the gait's BSPs, not the ground's",
          "[walker][fall]") {
  Scenario sc;
  sc.stop.duration = 8.0;
  sc.pushes = {test::push_after(OnsetRef::left_bsp, 2, 0.2, 1500)};
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  REQUIRE(snap.converged);
  const RunResult stopped = simulate(m, sc, &snap);
  sc.stop.stop_on_fall = false;
  const RunResult on = simulate(m, sc, &snap);
  REQUIRE(stopped.outcome != Outcome::walking);
  CHECK(on.outcome == stopped.outcome);
  CHECK(on.fall_time == stopped.fall_time);
  CHECK(on.t_end > stopped.t_end);
  CHECK(on.fall_step == stopped.fall_step);
  CHECK(on.step_period == stopped.step_period);
  CHECK(on.step_length == stopped.step_length);
}

TEST_CASE("a continuation snapshot's time is the default gait's, the ramp and its own walk",
          "[walker][snapshot]") {
  Scenario sc;
  sc.model.joints.k_r = 2500;
  sc.snapshot.continuation = true;
  sc.snapshot.ramp_time = 4.0;
  const Snapshot s = make_snapshot(make_model(sc.model), sc);
  REQUIRE(s.converged);
  Scenario base;
  const Snapshot s0 = make_snapshot(make_model(base.model), base);
  // its own walk: `strides` left BSPs of about one period each, from wherever the ramp ended
  const double own = s.time - s0.time - sc.snapshot.ramp_time;
  CHECK(own > (s.strides - 1) * s.period);
  CHECK(own < (s.strides + 1) * s.period);
}
