// Each printed reading of the equations (docs/model.md), switched on alone, changes the term it
// names and nothing else, by the amount the printed equation gives. The expected values are
// written out here from the paper's equations, independently of core/physics/dynamics.cpp, at states
// chosen so that the term is active.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/model/model.h"
#include "core/physics/dynamics.h"

using namespace reinit;

namespace {

// a swing-phase state: both ankles well above the ground, every neuron silent (u < 0)
State quiet_state() {
  State x = State::Zero();
  x[ix::x2] = 1.2;
  for (int i = 0; i < kNeurons; ++i) x[ix::u(i)] = -1.0;
  return x;
}

Terms terms_of(const ModelParams& p, const State& x, const Discrete& d = Discrete{}) {
  Terms t;
  generalized_forces(make_model(p), d, x, &t);
  return t;
}

ModelParams with(void (*set)(Readings&)) {
  ModelParams p;
  set(p.readings);
  return p;
}

}  // namespace

TEST_CASE("limiter signs: printed flips the hip limiter's stiffness and the knee limiter's damping",
          "[readings]") {
  const ModelParams def;
  const ModelParams pr = with([](Readings& r) { r.limiter_signs = LimiterSigns::printed; });
  const JointParams& j = def.joints;
  State x = quiet_state();
  // left hip spread s = x3 - x5 past x_h and left knee flexion x3 - x4 past x_k, neuron 1 on
  x[ix::x3] = 0.3, x[ix::x5] = -0.2, x[ix::x4] = -0.8;
  x[ix::xd3] = 0.7, x[ix::xd5] = -0.1, x[ix::xd4] = 0.2;
  x[ix::u(0)] = 0.5;
  const double eh = 0.5 - j.x_h, sd = 0.8, ek = 1.1 - j.x_k, kd = 0.5;
  const Terms a = terms_of(def, x), b = terms_of(pr, x);
  // eq 2.2 with the restoring reading: -g(u1) g(e)(p_e1 e + p_v1 sd); printed: +p_e1 e - p_v1 sd
  CHECK(a.T_r[0] == Approx(j.p1 * 0.5 - (j.p_e1 * eh + j.p_v1 * sd)).epsilon(1e-14));
  CHECK(b.T_r[0] == Approx(j.p1 * 0.5 + (j.p_e1 * eh - j.p_v1 * sd)).epsilon(1e-14));
  // knee: restoring g(u1) g(e)(p_e2 e + p_v2 kd); printed p_e2 e - p_v2 kd
  CHECK(a.T_r[1] == Approx(j.p_e2 * ek + j.p_v2 * kd).epsilon(1e-14));
  CHECK(b.T_r[1] == Approx(j.p_e2 * ek - j.p_v2 * kd).epsilon(1e-14));
  // the right leg's limiters are off (its spread is negative, its knee straight, neuron 7 off)
  CHECK(a.T_r[3] == b.T_r[3]);
  CHECK(a.T_r[4] == b.T_r[4]);

  // the mirror image: right hip spread x5 - x3 past x_h and right knee past x_k, neuron 7 on
  State y = quiet_state();
  y[ix::x5] = 0.3, y[ix::x3] = -0.2, y[ix::x6] = -0.8;
  y[ix::xd5] = 0.7, y[ix::xd3] = -0.1, y[ix::xd6] = 0.2;
  y[ix::u(6)] = 0.5;
  const Terms c = terms_of(def, y), e = terms_of(pr, y);
  // here sd = xd3 - xd5 = -0.8 and the right limiter's damping enters with +p_v1 sd
  CHECK(c.T_r[3] == Approx(j.p1 * 0.5 - (j.p_e1 * eh - j.p_v1 * (-sd))).epsilon(1e-14));
  CHECK(e.T_r[3] == Approx(j.p1 * 0.5 + (j.p_e1 * eh + j.p_v1 * (-sd))).epsilon(1e-14));
  CHECK(c.T_r[4] == Approx(j.p_e2 * ek + j.p_v2 * kd).epsilon(1e-14));
  CHECK(e.T_r[4] == Approx(j.p_e2 * ek - j.p_v2 * kd).epsilon(1e-14));
}

TEST_CASE("passive knee: printed is k_r f(h) - b_r f(h), damped k_r f(h) + b_r g(h) hd", "[readings]") {
  const ModelParams def;
  const ModelParams pr = with([](Readings& r) { r.passive_knee = PassiveKnee::printed; });
  const JointParams& j = def.joints;
  State x = quiet_state();
  x[ix::x3] = 0.1, x[ix::x4] = 0.2;    // left knee hyperextended: h = x4 - x3 = 0.1
  x[ix::xd3] = 0.3, x[ix::xd4] = 0.9;  // hd = 0.6
  const double h = 0.1, hd = 0.6;
  const double damping = -j.b * (0.3 - 0.0) - j.b * (0.3 - 0.9);  // joint damping of T_rp1
  const Terms a = terms_of(def, x), b = terms_of(pr, x);
  CHECK(a.T_p[0] == Approx(j.k_r * h + j.b_r * hd + damping).epsilon(1e-12));
  CHECK(b.T_p[0] == Approx(j.k_r * h - j.b_r * h + damping).epsilon(1e-12));
  CHECK(a.T_p[1] == Approx(-(j.k_r * h + j.b_r * hd) - j.b * (0.9 - 0.3) - j.b * 0.9).epsilon(1e-12));
  CHECK(b.T_p[1] == Approx(-(j.k_r * h - j.b_r * h) - j.b * (0.9 - 0.3) - j.b * 0.9).epsilon(1e-12));
  CHECK(a.T_p[2] == b.T_p[2]);  // the right knee is not hyperextended
}

TEST_CASE("antagonist: always on as printed, gated to swing with the knee straighter than phi_c",
          "[readings]") {
  const ModelParams def;
  const ModelParams pr = with([](Readings& r) { r.antagonist = Antagonist::always; });
  const PostureParams& pp = def.posture;
  State x = quiet_state();
  x[ix::x2] = 0.85;       // the left ankle below the ground: stance, so the PD part is off
  x[ix::up1] = 0.4;       // posture neuron p1 on
  Discrete d;
  d.contact[kLeft] = true;
  d.phi_c = -0.1;         // knee straight (0) is more flexed than phi_c: e = 0.1 > 0
  const Terms a = terms_of(def, x, d), b = terms_of(pr, x, d);
  CHECK(a.T_bsp[0] == 0.0);
  CHECK(b.T_bsp[0] == Approx(-pp.alpha * 0.4).epsilon(1e-14));
  // in swing with the knee straighter than phi_c both readings apply the antagonist
  State y = quiet_state();
  y[ix::up1] = 0.4;
  Discrete e;
  e.phi_c = 0.3;          // e = 0 - 0.3 < 0
  CHECK(terms_of(def, y, e).T_bsp[0] == Approx(-pp.alpha * 0.4).epsilon(1e-14));
  CHECK(terms_of(pr, y, e).T_bsp[0] == Approx(-pp.alpha * 0.4).epsilon(1e-14));
}

TEST_CASE("posture damping: printed -p_b2 kd, the damping reading +p_b2 kd", "[readings]") {
  const ModelParams def;
  const ModelParams pr = with([](Readings& r) { r.posture_damping = PostureDamping::printed; });
  const PostureParams& pp = def.posture;
  State x = quiet_state();
  x[ix::x3] = 0.05;            // left knee flexion 0.05, above phi_c = 0: e = 0.05
  x[ix::xd3] = 0.5;            // kd = 0.5
  x[ix::up1] = 0.4;
  Discrete d;
  d.phi_c = 0.0;
  const double pd = pp.p_b1 * 0.05, dd = pp.p_b2 * 0.5;
  REQUIRE(pd + dd < pp.delta);  // inside the clip
  CHECK(terms_of(def, x, d).T_bsp[0] == Approx(pd + dd).epsilon(1e-14));
  CHECK(terms_of(pr, x, d).T_bsp[0] == Approx(pd - dd).margin(1e-12));
}

TEST_CASE("T_r2 neuron: printed u2 drives the knee flexor instead of u3", "[readings]") {
  const ModelParams def;
  const ModelParams pr = with([](Readings& r) { r.t_r2_neuron = Tr2Neuron::u2; });
  State x = quiet_state();
  x[ix::u(1)] = 0.4, x[ix::u(2)] = 0.9;  // neurons 2 and 3
  const double p2 = def.joints.p2, p3 = def.joints.p3;
  const Terms a = terms_of(def, x), b = terms_of(pr, x);
  CHECK(a.T_r[1] == Approx(p3 * 0.9).epsilon(1e-14));
  CHECK(b.T_r[1] == Approx(p3 * 0.4).epsilon(1e-14));
  CHECK(a.T_r[0] == Approx(-p2 * 0.4).epsilon(1e-14));  // u2 drives the hip extensor in both
  CHECK(b.T_r[0] == a.T_r[0]);
}

TEST_CASE("inertia: printed about the rod's end (m l^2/3) instead of its centre (m l^2/12)", "[readings]") {
  const ModelParams def;
  const ModelParams pr = with([](Readings& r) { r.inertia = Inertia::end; });
  const BodyParams& b = def.body;
  const State x = quiet_state();
  const Mat6 Pa = mass_matrix(make_model(def), x), Pb = mass_matrix(make_model(pr), x);
  // thigh: point shank mass at the knee, thigh mass at its centre, the rod's own inertia
  CHECK(Pa(2, 2) == Approx(b.m2 * b.l1 * b.l1 / 4 + b.m3 * b.l1 * b.l1 + b.m2 * b.l1 * b.l1 / 12).epsilon(1e-14));
  CHECK(Pb(2, 2) == Approx(b.m2 * b.l1 * b.l1 / 4 + b.m3 * b.l1 * b.l1 + b.m2 * b.l1 * b.l1 / 3).epsilon(1e-14));
  CHECK(Pb(3, 3) - Pa(3, 3) == Approx(b.m3 * b.l2 * b.l2 * (1.0 / 3 - 1.0 / 12)).epsilon(1e-12));
  CHECK(Pb(0, 2) == Pa(0, 2));  // the couplings do not involve the rods' own inertia
}

TEST_CASE("BVP slow variable: printed tau' vd = (u + a - b v) with tau' = 10/3, the rate reading vd = r(...)",
          "[readings]") {
  const ModelParams def;
  const ModelParams pr = with([](Readings& r) { r.bvp_slow = BvpSlow::time_constant; });
  State x = quiet_state();
  x[ix::u(0)] = 0.3, x[ix::v(0)] = 0.2;
  const NeuralParams& n = def.neural;
  const double s = n.time_scale, slow = 0.3 + n.a - n.b * 0.2;
  State da, db;
  rhs(make_model(def), Discrete{}, x, da);
  rhs(make_model(pr), Discrete{}, x, db);
  CHECK(da[ix::v(0)] == Approx(n.r / s * slow).epsilon(1e-14));
  CHECK(db[ix::v(0)] == Approx(slow / (n.r * s)).epsilon(1e-14));
  CHECK(da[ix::u(0)] == db[ix::u(0)]);  // the fast variable is the same in both
}

TEST_CASE("weight direction: printed w_ab feeds a from b, posture inputs keep the direction of eq 2.3",
          "[readings]") {
  ModelParams def;
  def.neural.feedback = false;
  def.neural.weights = {{"1", "5", -1.0}, {"4", "p1", -1.0}};
  ModelParams pr = def;
  pr.readings.weight_direction = WeightDirection::to_from;
  State x = quiet_state();
  x[ix::x2] = 0.05;  // below Gamma: no tonic input, only the weights drive the neurons
  x[ix::u(0)] = 0.6;  // neuron 1
  x[ix::u(4)] = 0.5;  // neuron 5
  x[ix::u(3)] = 0.7;  // neuron 4
  State da, db;
  const Model ma = make_model(def), mb = make_model(pr);
  rhs(ma, Discrete{}, x, da);
  rhs(mb, Discrete{}, x, db);
  auto fast = [&](const Model& m, int i, double input) {
    const double u = x[ix::u(i)], v = x[ix::v(i)];
    return m.inv_tau[i] * (u - v - u * u * u / 3.0 + input);
  };
  CHECK(da[ix::u(4)] == Approx(fast(ma, 4, -0.6)).epsilon(1e-14));  // 5 receives -f(u1)
  CHECK(da[ix::u(0)] == Approx(fast(ma, 0, 0.0)).epsilon(1e-14));
  CHECK(db[ix::u(0)] == Approx(fast(mb, 0, -0.5)).epsilon(1e-14));  // 1 receives -f(u5)
  CHECK(db[ix::u(4)] == Approx(fast(mb, 4, 0.0)).epsilon(1e-14));
  CHECK(da[ix::up1] == Approx(fast(ma, 12, -0.7)).epsilon(1e-14));  // p1 receives -f(u4) in both
  CHECK(db[ix::up1] == da[ix::up1]);
}

TEST_CASE("w_7_12: printed keeps the connection 7 -> 12, the symmetric reading moves it to 7 -> 11",
          "[readings]") {
  ModelParams def;
  def.neural.feedback = false;
  def.neural.weights = {{"7", "12", -1.0}};
  ModelParams pr = def;
  pr.readings.w_7_12 = W712::printed;
  State x = quiet_state();
  x[ix::x2] = 0.05;
  x[ix::u(6)] = 0.8;  // neuron 7
  State da, db;
  rhs(make_model(def), Discrete{}, x, da);
  rhs(make_model(pr), Discrete{}, x, db);
  const Model m = make_model(def);
  auto fast = [&](int i, double input) {
    const double u = x[ix::u(i)], v = x[ix::v(i)];
    return m.inv_tau[i] * (u - v - u * u * u / 3.0 + input);
  };
  CHECK(da[ix::u(10)] == Approx(fast(10, -0.8)).epsilon(1e-14));  // neuron 11
  CHECK(da[ix::u(11)] == Approx(fast(11, 0.0)).epsilon(1e-14));
  CHECK(db[ix::u(11)] == Approx(fast(11, -0.8)).epsilon(1e-14));  // neuron 12
  CHECK(db[ix::u(10)] == Approx(fast(10, 0.0)).epsilon(1e-14));
}
