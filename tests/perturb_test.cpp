// State perturbations (scenario field "perturb", docs/perturbations.md): the jump's formula and
// norm, the fields refused by name, a jump placed on its step in both engines and through shared
// prefixes, and the physics: a short push on the hip is, in the limit of short pushes, the jump
// of the velocities by P(x)^-1 Q_push (the impulse through the mass matrix), so the runs after
// the push and after the jump converge as the push shortens, at first order.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/engine/batch.h"
#include "core/engine/report.h"
#include "core/engine/simulate.h"
#include "core/engine/snapshot.h"
#include "core/engine/trajectory.h"
#include <Eigen/Cholesky>

#include "core/physics/dynamics.h"
#include "sweep/random/mfpt.h"
#include "sweep/run/runner.h"
#include "tests/sweep_util.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

namespace {

std::string error_of(const std::string& text) {
  try {
    const Scenario sc = scenario_from_json(Json::parse(text));
    validate(sc);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// the scenario from the steady gait with a perturbation `jump` at time t (absolute)
Scenario kicked_at(const Scenario& base, double t, const State& jump) {
  Scenario sc = base;
  Perturbation p;
  p.onset.after = OnsetRef::time;
  p.onset.time = t;
  for (int i = 0; i < kStateSize; ++i) p.delta.v[i] = jump[i];
  sc.perturb.push_back(p);
  return sc;
}

// the state at the end of a run stopped at time t_end
State state_at_end(const test::SteadyGait& g, const Scenario& sc, double t_end) {
  Scenario s = sc;
  s.stop.duration = t_end;
  s.output.every = 1;
  Trajectory traj;
  simulate(g.m, s, &g.snap, &traj);
  REQUIRE(!traj.rows.empty());
  State x = State::Zero();
  const std::vector<double>& row = traj.rows.back();
  for (int i = 0; i < 12; ++i) x[i] = row[static_cast<size_t>(1 + i)];  // t, x1..x6, xd1..xd6
  return x;
}

// the body state (x1..x6, xd1..xd6) at time t of the unperturbed run: the trajectory's row
State unperturbed_at(const test::SteadyGait& g, double t) { return state_at_end(g, g.sc, t); }

}  // namespace

TEST_CASE("a perturbation's jump is delta plus size along the direction, of length size in the scale's norm",
          "[perturb]") {
  Perturbation p;
  p.delta.v[ix::x2] = 0.01;
  p.direction.v[ix::xd1] = 3.0;
  p.direction.v[ix::xd3] = -4.0;
  p.scale.v[ix::xd1] = 0.5;
  p.scale.v[ix::xd3] = 2.0;
  p.size = 0.2;
  const State e = perturbation_jump(p);
  CHECK(e[ix::x2] == 0.01);
  CHECK(e[ix::xd1] == Approx(0.2 * 0.5 * 3.0 / 5.0));
  CHECK(e[ix::xd3] == Approx(0.2 * 2.0 * -4.0 / 5.0));
  double norm2 = 0;  // the direction's part, in the scale's norm
  for (int i : {ix::xd1, ix::xd3}) norm2 += (e[i] / p.scale.v[i]) * (e[i] / p.scale.v[i]);
  CHECK(std::sqrt(norm2) == Approx(0.2));
  for (int i = 0; i < kStateSize; ++i)
    if (i != ix::x2 && i != ix::xd1 && i != ix::xd3) CHECK(e[i] == 0.0);
}

TEST_CASE("perturbation fields are refused by name: unknown coordinates, sizes without a direction, bad scales",
          "[perturb][config]") {
  CHECK_THAT(error_of(R"({"perturb": [{"delta": {"xd9": 0.1}}]})"), Contains("perturb[0].delta") && Contains("xd9"));
  CHECK_THAT(error_of(R"({"perturb": [{"size": 0.3}]})"),
             Contains("perturb[0].size") && Contains("0.3") && Contains("direction"));
  CHECK_THAT(error_of(R"({"perturb": [{"scale": {"xd1": 0}}]})"), Contains("perturb[0].scale.xd1"));
  CHECK_THAT(error_of(R"({"perturb": [{"delta": {"x3": 1e4}}]})"), Contains("perturb[0].delta.x3"));
  CHECK_THAT(error_of(R"({"start": "initial", "perturb": [{"onset": {"after": "left_bsp", "phase": 0.5}}]})"),
             Contains("perturb[0].onset.phase"));
  CHECK(error_of(R"({"perturb": [{"delta": {"u_p1": 0.1, "v12": -0.2}, "onset": {"after": "any_bsp", "index": 3}}]})")
            .empty());
}

TEST_CASE("a jump lands on its step: the run equals the unperturbed one before it and jumps by delta there",
          "[perturb]") {
  const test::SteadyGait& g = test::steady_gait(2.0);
  const double t = 0.3;
  State jump = State::Zero();
  jump[ix::x2] = 1e-3;
  jump[ix::x4] = -2e-3;
  const Scenario sc = kicked_at(g.sc, t, jump);
  const long n = std::lround(t / g.sc.dt);
  const State before = unperturbed_at(g, t);
  CHECK(state_at_end(g, sc, t) == before);  // nothing moved before the onset
  // one step after it: the positions jumped by delta, up to one step's drift of the change
  const double t1 = static_cast<double>(n + 1) * g.sc.dt;
  const State a = unperturbed_at(g, t1), b = state_at_end(g, sc, t1);
  CHECK(b[ix::x2] - a[ix::x2] == Approx(1e-3).epsilon(0.02));
  CHECK(b[ix::x4] - a[ix::x4] == Approx(-2e-3).epsilon(0.02));
  CHECK(std::fabs(b[ix::x5] - a[ix::x5]) < 1e-4);  // a coordinate not kicked moves far less
}

// the steady gait at a fine dt, where the stance foot's ground transient (a few ms: the ground
// damper on the leg) is resolved; made once
const test::SteadyGait& fine_gait() {
  static const test::SteadyGait g = [] {
    test::SteadyGait f;
    f.sc.dt = 2.5e-5;
    f.sc.stop.duration = 2.0;
    f.m = make_model(f.sc.model);
    f.snap = make_snapshot(f.m, f.sc);
    return f;
  }();
  REQUIRE(g.snap.converged);
  return g;
}

TEST_CASE("a short push converges to its impulse through the mass matrix as a jump of the velocities",
          "[perturb][physics]") {
  // at dt = 2.5e-5 the gap between a push of impulse J over tau and the jump
  // P(x)^-1 (-J e1) halves with tau (measured: 2.3e-4, 1.2e-4, 5.8e-5 at tau = 1, 0.5, 0.25 ms,
  // of a change of 6e-2 the push makes). At the default dt = 5e-4 the gap stays near 1.6e-3
  // whatever tau: the ground transient of the stance leg is faster than the step (docs/perturbations.md)
  const test::SteadyGait& g = fine_gait();
  const double t0 = 0.3, J = 3.0;   // a 3 N s backward impulse mid single stance
  const double t_end = t0 + 0.06;  // after the push, before the next contact event
  const State x0 = unperturbed_at(g, t0);
  Vec6 q = Vec6::Zero();
  q[0] = -J;
  const Vec6 dqd = mass_matrix(g.m, x0).ldlt().solve(q);
  State jump = State::Zero();
  for (int i = 0; i < 6; ++i) jump[6 + i] = dqd[i];
  CHECK(dqd[0] < 0.0);
  CHECK(std::fabs(dqd[0]) < J / g.m.params.body.m1);  // the legs share the impulse: heavier than m1 alone
  const State kicked = state_at_end(g, kicked_at(g.sc, t0, jump), t_end);
  std::vector<double> gap;
  for (int k : {40, 20, 10}) {  // pushes of 1, 0.5 and 0.25 ms, whole steps
    Scenario sc = g.sc;
    Push p;
    p.onset.after = OnsetRef::time;
    p.onset.time = t0;
    p.duration = k * g.sc.dt;
    p.force = J / p.duration;
    sc.pushes.push_back(p);
    const State pushed = state_at_end(g, sc, t_end);
    gap.push_back((pushed.head<12>() - kicked.head<12>()).cwiseAbs().maxCoeff());
  }
  INFO("gaps " << gap[0] << " " << gap[1] << " " << gap[2]);
  for (size_t i = 1; i < gap.size(); ++i) {
    const double order = std::log2(gap[i - 1] / gap[i]);
    CHECK(order > 0.9);
    CHECK(order < 1.1);
  }
  // the jump is the push's effect: without it the gap is the whole change the push made
  const State plain = state_at_end(g, g.sc, t_end);
  CHECK(gap.back() < 0.002 * (plain.head<12>() - kicked.head<12>()).cwiseAbs().maxCoeff());
}

TEST_CASE("a sweep over a jump: the batch engine and shared prefixes give the scalar engine's map bit for bit",
          "[perturb][batch]") {
  const SweepConfig cfg = sweep_from_json(Json::parse(R"({
    "base": {"perturb": [{"onset": {"after": "left_bsp", "index": 0, "delay": 0.2},
                          "direction": {"xd1": 1, "xd3": -2}, "scale": {"xd3": 4}}],
             "stop": {"duration": 8}},
    "axes": [{"path": "perturb[0].size", "linspace": {"start": -0.6, "stop": 0.6, "count": 7}},
             {"path": "perturb[0].delta.x2", "values": [0, 0.01]}],
    "horizon": 6})"));
  SweepOptions scalar;
  scalar.engine = Engine::scalar;
  scalar.threads = 1;
  scalar.share_prefixes = false;
  const SweepOutcome ref = run_sweep(cfg, scalar);
  SweepOptions batch;
  batch.threads = 2;
  const SweepOutcome b = run_sweep(cfg, batch);
  CHECK(test::differing_cells(ref.map, b.map) == 0);
  CHECK(b.map.run.rk4_steps < ref.map.run.rk4_steps);  // the prefix before the jump walked once
  // the jump decides: the largest kicks fall, the unkicked cell walks
  size_t walking = 0;
  for (const CellResult& c : ref.map.cells) walking += c.outcome == CellOutcome::walking;
  CHECK(walking > 0);
  CHECK(walking < ref.map.cells.size());
}

TEST_CASE("a kick process: random jumps of the state after BSPs, the same realisations in both engines",
          "[perturb][mfpt]") {
  const auto config = [](double lo, double hi) {
    Json j = Json::parse(R"({"start": "snapshot", "realisations": 40, "seed": 3, "stop": {"duration": 20},
      "push_process": {"kind": "kick", "probability": 0.5, "after": "any_bsp", "phase": {"uniform": [0.1, 0.5]},
                       "direction": "both", "kick": {"direction": {"xd1": 1}}, "max_steps": 12}})");
    j["push_process"]["force"] = {{"uniform", {lo, hi}}};
    return mfpt_from_json(j);
  };
  const MfptConfig mild = config(0.0, 0.03), hard = config(0.05, 0.15);
  SweepOptions scalar, batch;
  scalar.engine = Engine::scalar;
  scalar.threads = 1;
  batch.threads = 2;
  const MfptRun a = run_mfpt(hard, scalar), b = run_mfpt(hard, batch);
  REQUIRE(a.records.size() == 40);
  size_t kicks = 0;
  for (size_t i = 0; i < a.records.size(); ++i) {
    CHECK(record_to_json(a.records[i]) == record_to_json(b.records[i]));
    for (const ProcessPush& p : a.records[i].pushes) {
      CHECK(p.duration == 0.0);  // a jump, not a push
      CHECK(std::fabs(p.force) >= 0.05);
      CHECK(std::fabs(p.force) <= 0.15);
      ++kicks;
    }
  }
  CHECK(kicks > 20);
  // the size matters: kicks of at most 0.03 m/s are walked through more often than 0.05-0.15
  const MfptRun m = run_mfpt(mild, batch);
  const auto walking = [](const MfptRun& r) {
    size_t n = 0;
    for (const MfptRecord& x : r.records) n += x.outcome == Outcome::walking;
    return n;
  };
  INFO("walking: mild " << walking(m) << ", hard " << walking(a));
  CHECK(walking(m) > walking(a));
}

TEST_CASE("a kick process is refused without a direction or a size distribution", "[perturb][mfpt][config]") {
  const auto error_of_process = [](const char* text) {
    try {
      Json j = Json::parse(R"({"start": "snapshot", "realisations": 4})");
      j["push_process"] = Json::parse(text);
      mfpt_from_json(j);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error_of_process(R"({"kind": "kick", "probability": 0.5, "force": {"uniform": [0, 1]}})"),
             Contains("push_process.kick.direction"));
  CHECK_THAT(error_of_process(R"({"kind": "kick", "probability": 0.5, "kick": {"direction": {"xd1": 1}}})"),
             Contains("push_process.force") && Contains("size"));
  CHECK_THAT(error_of_process(R"({"kind": "kik", "probability": 0.5})"), Contains("push_process.kind"));
}
