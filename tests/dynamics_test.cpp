// The right-hand side against the reference vectors (tests/data/rhs-vectors.json), term by
// term; the mass matrix against the segments' kinetic energy written independently; the
// structured solve; the mirror symmetry of the body.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include <Eigen/Dense>

#include "core/model/model.h"
#include "core/physics/dynamics.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

State sample_state(const Json& s) {
  State x;
  for (int i = 0; i < kStateSize; ++i) x[i] = s["state"][i].get<double>();
  return x;
}

// the discrete state of a reference sample (the push is already signed)
Discrete sample_discrete(const Json& s) {
  Discrete d;
  d.contact[0] = s["contact_left"].get<bool>();
  d.contact[1] = s["contact_right"].get<bool>();
  d.anchor[0] = s["anchor_left"].get<double>();
  d.anchor[1] = s["anchor_right"].get<double>();
  d.phi_c = s["phi_c"].get<double>();
  d.push = s["push_force_on_x1"].get<double>();
  return d;
}

double rel_err(double got, double want) {
  return std::fabs(got - want) / std::max(1.0, std::fabs(want));
}

}  // namespace

TEST_CASE("rhs matches the reference vectors term by term", "[dynamics][reference]") {
  const Json ref = read_json_file(test::reference_path("rhs-vectors.json"));
  const Model m = make_model(ModelParams{});
  REQUIRE(ref["samples"].size() == 23);
  double worst = 0;
  for (const Json& s : ref["samples"]) {
    INFO("sample at t = " << s["t"].get<double>() << ": " << s["note"].get<std::string>());
    const State x = sample_state(s);
    const Discrete d = sample_discrete(s);
    State dx;
    Terms t;
    rhs(m, d, x, dx, &t);
    for (int i = 0; i < 6; ++i) {
      INFO("T_r" << i + 1);
      CHECK(rel_err(t.T_r[i], s["T_r"][i].get<double>()) < 1e-9);
      worst = std::max(worst, rel_err(t.T_r[i], s["T_r"][i].get<double>()));
    }
    for (int i = 0; i < 2; ++i) {
      INFO("T_bsp " << i);
      CHECK(rel_err(t.T_bsp[i], s["T_bsp"][i].get<double>()) < 1e-9);
    }
    for (int i = 0; i < 4; ++i) {
      INFO("F_g" << i + 1);
      CHECK(rel_err(t.F_g[i], s["F_g"][i].get<double>()) < 1e-9);
      worst = std::max(worst, rel_err(t.F_g[i], s["F_g"][i].get<double>()));
    }
    for (int i = 0; i < kStateSize; ++i) {
      INFO("derivative[" << i << "]");
      CHECK(rel_err(dx[i], s["derivative"][i].get<double>()) < 1e-9);
      worst = std::max(worst, rel_err(dx[i], s["derivative"][i].get<double>()));
    }
  }
  WARN("largest relative difference to the reference: " << worst);
}

TEST_CASE("mass matrix is symmetric positive definite", "[dynamics]") {
  const Model m = make_model(ModelParams{});
  const Json ref = read_json_file(test::reference_path("rhs-vectors.json"));
  for (const Json& s : ref["samples"]) {
    const State x = sample_state(s);
    const Mat6 P = mass_matrix(m, x);
    CHECK((P - P.transpose()).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::SelfAdjointEigenSolver<Mat6> es(P);
    CHECK(es.eigenvalues().minCoeff() > 0.0);
  }
}

// the kinetic energy summed segment by segment (docs/model.md: a point mass m1 at the hip, four
// uniform rods with their centre of mass at mid-length and I = m l^2 / 12 about it), written
// independently of mass_matrix()
double kinetic_energy_of_segments(const BodyParams& b, const State& x) {
  const double xd1 = x[ix::xd1], xd2 = x[ix::xd2];
  double T = 0.5 * b.m1 * (xd1 * xd1 + xd2 * xd2);
  // one leg: thigh (mass mt, length lt, angle a) from the hip, shank (ms, ls, angle c) from the knee
  auto leg = [&](double mt, double lt, double a, double ad, double ms, double ls, double c, double cd) {
    // velocity of the point at distance s along a rod of angle q from its top, moving at (vx, vy)
    auto v2 = [](double vx, double vy, double s, double q, double qd) {
      const double ux = vx + s * std::cos(q) * qd, uy = vy + s * std::sin(q) * qd;
      return ux * ux + uy * uy;
    };
    double e = 0.5 * mt * v2(xd1, xd2, lt / 2, a, ad) + 0.5 * (mt * lt * lt / 12) * ad * ad;
    const double kx = xd1 + lt * std::cos(a) * ad, ky = xd2 + lt * std::sin(a) * ad;  // knee velocity
    e += 0.5 * ms * v2(kx, ky, ls / 2, c, cd) + 0.5 * (ms * ls * ls / 12) * cd * cd;
    return e;
  };
  T += leg(b.m2, b.l1, x[ix::x3], x[ix::xd3], b.m3, b.l2, x[ix::x4], x[ix::xd4]);
  T += leg(b.m4, b.l3, x[ix::x5], x[ix::xd5], b.m5, b.l4, x[ix::x6], x[ix::xd6]);
  return T;
}

TEST_CASE("the mass matrix is the kinetic energy of the segments, computed independently", "[dynamics]") {
  const Model m = make_model(ModelParams{});
  const Json ref = read_json_file(test::reference_path("rhs-vectors.json"));
  double worst = 0;
  for (const Json& s : ref["samples"]) {
    State x = sample_state(s);
    const Mat6 P = mass_matrix(m, x);
    // T is quadratic in the rates: P(a,a) = 2 T(e_a), P(a,b) = T(e_a + e_b) - T(e_a) - T(e_b)
    auto T = [&](int a, int b) {
      State y = x;
      y.segment<6>(6).setZero();
      y[6 + a] += 1.0;
      if (b >= 0) y[6 + b] += 1.0;
      return kinetic_energy_of_segments(m.params.body, y);
    };
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) {
        const double want = a == b ? 2 * T(a, -1) : T(a, b) - T(a, -1) - T(b, -1);
        INFO("P(" << a << "," << b << ") at sample " << s.value("name", std::string("?")));
        CHECK(std::fabs(P(a, b) - want) < 1e-12 * std::max(1.0, std::fabs(want)));
        worst = std::max(worst, std::fabs(P(a, b) - want));
      }
    // and the energy itself, at the sample's own rates
    CHECK(kinetic_energy(m, x) == Approx(kinetic_energy_of_segments(m.params.body, x)).epsilon(1e-12));
  }
  WARN("largest difference of P to the segments' kinetic energy: " << worst);
}

TEST_CASE("structured solve equals a dense LLT solve", "[dynamics]") {
  const Model m = make_model(ModelParams{});
  const Json ref = read_json_file(test::reference_path("rhs-vectors.json"));
  for (const Json& s : ref["samples"]) {
    const State x = sample_state(s);
    const Discrete d = sample_discrete(s);
    State dx;
    rhs(m, d, x, dx);
    const Vec6 a = mass_matrix(m, x).llt().solve(generalized_forces(m, d, x));
    for (int i = 0; i < 6; ++i) CHECK(std::fabs(dx[6 + i] - a[i]) < 1e-10 * std::max(1.0, std::fabs(a[i])));
  }
}

TEST_CASE("mirroring the legs mirrors the dynamics", "[dynamics][symmetry]") {
  // swapping left and right leg (angles, rates, neurons 1-6 <-> 7-12, p1 <-> p2) must swap the
  // derivatives: a check on every index of the right-leg equations
  const Model m = make_model(ModelParams{});
  const Json ref = read_json_file(test::reference_path("rhs-vectors.json"));
  auto mirror = [](const State& x) {
    State y = x;
    std::swap(y[ix::x3], y[ix::x5]);
    std::swap(y[ix::x4], y[ix::x6]);
    std::swap(y[ix::xd3], y[ix::xd5]);
    std::swap(y[ix::xd4], y[ix::xd6]);
    for (int i = 0; i < 6; ++i) {
      std::swap(y[ix::u(i)], y[ix::u(i + 6)]);
      std::swap(y[ix::v(i)], y[ix::v(i + 6)]);
    }
    std::swap(y[ix::u(12)], y[ix::u(13)]);
    std::swap(y[ix::v(12)], y[ix::v(13)]);
    return y;
  };
  for (const Json& s : ref["samples"]) {
    const State x = sample_state(s);
    const Discrete d = sample_discrete(s);
    Discrete dm = d;
    std::swap(dm.contact[0], dm.contact[1]);
    std::swap(dm.anchor[0], dm.anchor[1]);
    State dx, dxm;
    rhs(m, d, x, dx);
    rhs(m, dm, mirror(x), dxm);
    const State back = mirror(dxm);
    for (int i = 0; i < kStateSize; ++i) {
      INFO("component " << i);
      CHECK(std::fabs(back[i] - dx[i]) < 1e-9 * std::max(1.0, std::fabs(dx[i])));
    }
  }
}
