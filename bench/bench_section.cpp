// The jitter floor of the left-BSP Poincare section (docs/model.md quotes it): for each dt, walk
// the default gait from its start, and over strides 60-150 report the stride-to-stride section
// residual (max-norm, all states but x1), the stride period's mean and spread, and the largest
// distance of a section to the snapshot's over 100 strides after the snapshot.
//
//   build/release/bench_section [dt ...]      (default 5e-4 2e-4 1e-4 5e-5)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/engine/simulate.h"

using namespace reinit;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> dts;
  for (int i = 1; i < argc; ++i) dts.push_back(std::atof(argv[i]));
  if (dts.empty()) dts = {5e-4, 2e-4, 1e-4, 5e-5};
  std::printf("[\n");
  for (size_t k = 0; k < dts.size(); ++k) {
    Scenario sc;
    sc.dt = dts[k];
    const Model m = make_model(sc.model);
    Walker w(m, sc.dt);
    w.start_initial(sc.initial);
    std::vector<double> residual, period;
    State prev;
    double prev_t = NAN;
    int stride = 0;
    while (stride < 150) {
      const StepEvents ev = w.advance();
      if (ev.fell || ev.diverged) break;
      if (!ev.left_bsp) continue;
      const State s = w.left_bsp_section();
      const double t = w.bsps().back().t;
      ++stride;
      if (stride > 60) {
        residual.push_back(section_distance(m.params.ground, s, prev));
        period.push_back(t - prev_t);
      }
      prev = s;
      prev_t = t;
    }
    double mean = 0, sd = 0;
    for (double p : period) mean += p;
    mean /= static_cast<double>(period.size());
    for (double p : period) sd += (p - mean) * (p - mean);
    sd = std::sqrt(sd / static_cast<double>(period.size()));
    // distance to the snapshot over 100 strides of unperturbed walking from it
    const Snapshot snap = make_snapshot(m, sc);
    Walker v(m, sc.dt);
    v.start_from(snap);
    double to_snap = 0;
    for (int n = 0; n < 100;) {
      const StepEvents ev = v.advance();
      if (ev.fell || ev.diverged) break;
      if (!ev.left_bsp) continue;
      to_snap = std::max(to_snap, section_distance(m.params.ground, v.left_bsp_section(), snap.section));
      ++n;
    }
    std::printf("  {\"dt\": %g, \"strides\": %zu, \"residual_median\": %.3g, \"residual_max\": %.3g, "
                "\"period_mean\": %.6f, \"period_sd\": %.2g, \"max_distance_to_snapshot\": %.3g}%s\n",
                sc.dt, residual.size(), median(residual),
                *std::max_element(residual.begin(), residual.end()), mean, sd, to_snap,
                k + 1 < dts.size() ? "," : "");
  }
  std::printf("]\n");
  return 0;
}
