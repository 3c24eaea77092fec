// The located stride map's smoothness and the gait's multipliers (docs/stability.md quotes it):
// for each dt, the located fixed point (Newton from the fixed-step snapshot), its distance to
// the snapshot's section, period and speed, and the dominant multiplier's modulus from FD
// Jacobians at steps 1e-3 .. 1e-8, beside the same FD of the fixed-step walker's section map
// (first-order events: it does not converge).
//
//   build/release/bench_stability [dt ...]      (default 5e-4 2.5e-4 1.25e-4)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/engine/simulate.h"
#include "core/stability/gait_stability.h"

using namespace reinit;

namespace {

// the fixed-step walker's left-BSP section map in the same coordinates
SectionMap fixed_step_map(const Model& m, const SectionCoords& c, const Snapshot& s) {
  return [&m, c, s](const Eigen::VectorXd& y, Eigen::VectorXd& next, Eigen::VectorXd& out) {
    Snapshot start = s;
    c.expand(m, y, 0.0, s.disc.phi_c, start.x, start.disc);
    Walker w(m, s.dt);
    w.start_from(start);
    while (w.t() < 5.0) {
      const StepEvents ev = w.advance();
      if (ev.fell || ev.diverged) return false;
      if (!ev.left_bsp || w.t() < 0.1) continue;
      next = c.reduce(w.left_bsp_section(), w.disc());
      out = Eigen::VectorXd::Zero(2);
      return true;
    }
    return false;
  };
}

double dominant(const SectionMap& f, const Eigen::VectorXd& y, double h) {
  const Linearisation L = fd_jacobian(f, y, h);
  return L.ok ? std::abs(multipliers_of(L.A)[0]) : NAN;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> dts;
  for (int i = 1; i < argc; ++i) dts.push_back(std::atof(argv[i]));
  if (dts.empty()) dts = {5e-4, 2.5e-4, 1.25e-4};
  const double hs[] = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  std::printf("[\n");
  for (size_t k = 0; k < dts.size(); ++k) {
    Scenario sc;
    sc.dt = dts[k];
    const Model m = make_model(sc.model);
    const Snapshot snap = make_snapshot(m, sc);
    const auto t0 = std::chrono::steady_clock::now();
    const GaitStability g = gait_stability(m, snap, sc.dt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    SectionCoords c;
    c.right_contact = snap.disc.contact[kRight];
    const SectionMap located = located_section_map(m, c, sc.dt), fixed = fixed_step_map(m, c, snap);
    std::printf("  {\"dt\": %g, \"ok\": %s, \"stability_wall_s\": %.2f, \"newton_iterations\": %d, \"residual\": %.2g,\n",
                sc.dt, g.ok ? "true" : "false", wall, g.fixed.iterations, g.fixed.residual);
    std::printf("   \"start_residual\": %.3g, \"distance_to_snapshot\": %.3g, \"period\": %.6f, \"speed\": %.5f,\n",
                g.start_residual, g.distance_to_snapshot, g.period, g.speed);
    std::printf("   \"chosen_h\": %g, \"agreement\": %.2g, \"dominant\": [%.5f, %.5f], \"gsn\": %.5g,\n", g.floquet.h,
                g.floquet.agreement, g.ok ? g.floquet.multipliers[0].real() : NAN,
                g.ok ? g.floquet.multipliers[0].imag() : NAN, g.gsn);
    std::printf("   \"dominant_modulus_by_h\": [");
    for (double h : hs) std::printf("{\"h\": %g, \"located\": %.6f, \"fixed_step\": %.4g}%s", h, dominant(located, g.fixed.y, h),
                                    dominant(fixed, g.fixed.y, h), h == hs[5] ? "" : ", ");
    std::printf("]}%s\n", k + 1 < dts.size() ? "," : "");
    std::fflush(stdout);
  }
  std::printf("]\n");
  return 0;
}
