// The lanes (core/physics/lanes.h): a walker's numbers do not depend on its lane, the batch width or
// the instruction set. sin/cos of every width and instruction set against SLEEF's scalar
// function; the right-hand side and the RK4 step of each reference state in every lane
// position of widths 2, 4 and 8 against width 1, bit for bit, on every instruction set the
// machine has; width 1 is the scalar engine (rhs(), Walker).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "core/engine/simulate.h"
#include "core/physics/lanes.h"
#include "core/physics/sleef_decl.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// gait states over two strides with their discrete states
void gait_states(const Model& m, const Scenario& sc, std::vector<State>& xs, std::vector<Discrete>& ds) {
  const Snapshot snap = make_snapshot(m, sc);
  Walker w(m, sc.dt);
  w.start_from(snap);
  for (int i = 0; i < 4000; ++i) {
    w.disc().push = i % 7 == 0 ? -40.0 : 0.0;
    w.disc().phi_c = i % 5 == 0 ? 0.05 : -0.1;
    w.advance();
    if (i % 250 == 0) xs.push_back(w.state()), ds.push_back(w.disc());
  }
}

struct TargetGuard {
  ~TargetGuard() { force_simd_target(""); }
};

}  // namespace

TEST_CASE("sin and cos of the lanes equal SLEEF's scalar function on every width and instruction set",
          "[lanes]") {
  TargetGuard guard;
  std::vector<double> a;
  for (int i = 0; i < 4096; ++i) a.push_back(-4.0 + 8.0 * i / 4096.0 + 1e-7 * (i % 13));
  for (const std::string& t : simd_targets_available()) {
    REQUIRE(force_simd_target(t));
    for (int w : {1, 2, 4, 8}) {
      INFO(t << " width " << w);
      std::vector<double> s(a.size()), c(a.size());
      sincos_lanes(w, a.data(), s.data(), c.data(), a.size());
      int bad = 0;
      for (size_t i = 0; i < a.size(); ++i) {
        const sleef::D1x2 r = Sleef_cinz_sincosd1_u10purec(a[i]);
        bad += !same_bits(s[i], r.x) || !same_bits(c[i], r.y);
      }
      CHECK(bad == 0);
    }
  }
}

TEST_CASE("a walker's right-hand side and RK4 step do not depend on its lane, the width or the instruction set",
          "[lanes]") {
  TargetGuard guard;
  Scenario sc;
  const Model m = make_model(sc.model);
  std::vector<State> xs;
  std::vector<Discrete> ds;
  gait_states(m, sc, xs, ds);
  REQUIRE(xs.size() >= 8);
  // the scalar engine's numbers, on the best instruction set
  std::vector<State> d1(xs.size()), x1(xs.size());
  for (size_t k = 0; k < xs.size(); ++k) {
    rhs(m, ds[k], xs[k], d1[k]);
    Walker w(m, sc.dt);
    Snapshot s;
    s.x = xs[k];
    s.disc = ds[k];
    w.start_from(s);
    w.advance();
    x1[k] = w.state();
  }
  for (const std::string& t : simd_targets_available()) {
    REQUIRE(force_simd_target(t));
    for (int w : {1, 2, 4, 8}) {
      for (size_t first = 0; first < xs.size(); ++first) {  // reference state k in lane (k - first) mod w
        INFO(t << " width " << w << " first " << first);
        std::vector<double> x(kStateSize * w), dx(kStateSize * w), work(rk4_work_size(w)), dt(w, sc.dt);
        LaneDiscrete ld;
        for (int j = 0; j < w; ++j) {
          const size_t k = (first + j) % xs.size();
          for (int i = 0; i < kStateSize; ++i) x[i * w + j] = xs[k][i];
          ld.set(j, ds[k]);
        }
        rhs_lanes(w, m, ld, x.data(), dx.data(), nullptr);
        rk4_lanes(w, m, ld, x.data(), dt.data(), work.data(), nullptr);
        int bad = 0;
        for (int j = 0; j < w; ++j) {
          const size_t k = (first + j) % xs.size();
          for (int i = 0; i < kStateSize; ++i)
            bad += !same_bits(dx[i * w + j], d1[k][i]) || !same_bits(x[i * w + j], x1[k][i]);
        }
        CHECK(bad == 0);
      }
    }
  }
}
