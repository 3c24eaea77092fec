// The evidence behind the sweep's early exit on recovery (docs/sweep.md quotes it). For every
// cell of each sweep config, run the cell WITHOUT early exit on recovery, to `--strides` left
// BSPs after the last push (or a fall), and keep the distance of each left-BSP Poincare section
// to the snapshot. Then, for recovery rules "k successive sections within tol":
//   - false recoveries: cells that met the rule and still fell: within the sweep's own horizon
//     (early exit would change the cell's outcome) and at any time up to --strides;
//   - unconfirmed: walking cells that never met it (they cost the full horizon);
//   - strides to decide: mean left-BSP sections until a walking cell met it (the cost).
// Also the two sides of the gap a tolerance must sit in: the section floor of walking cells
// (largest distance over their last 10 sections) and, for falling cells, the smallest value of
// "largest of k successive sections" (how close a falling run ever came to looking recovered).
//
//   build/release/bench_recovery [--strides N] [-j THREADS] CONFIG.json...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <omp.h>

#include "core/config_io.h"
#include "core/dynamics.h"
#include "core/simulate.h"
#include "sweep/grid.h"
#include "sweep/runner.h"

using namespace reinit;

namespace {

struct Cell {
  bool fell = false;
  bool fell_in_horizon = false;  // before the sweep's horizon: the outcome early exit must keep
  std::vector<double> d;  // left-BSP section distances after the pushes
};

// index of the section at which "k successive within tol" is first met (-1: never)
int decided_at(const std::vector<double>& d, int k, double tol) {
  int streak = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    streak = d[i] < tol ? streak + 1 : 0;
    if (streak >= k) return static_cast<int>(i);
  }
  return -1;
}

// smallest over windows of k successive sections of the window's largest distance
double closest_window(const std::vector<double>& d, int k) {
  double best = INFINITY;
  for (size_t i = 0; i + static_cast<size_t>(k) <= d.size(); ++i)
    best = std::min(best, *std::max_element(d.begin() + static_cast<long>(i), d.begin() + static_cast<long>(i) + k));
  return best;
}

std::string state_name(int i) {
  static const char* body[] = {"x1", "x2", "x3", "x4", "x5", "x6", "xd1", "xd2", "xd3", "xd4", "xd5", "xd6"};
  if (i < ix::neurons) return body[i];
  const int n = (i - ix::neurons) / 2;
  const char uv = (i - ix::neurons) % 2 ? 'v' : 'u';
  return n < 12 ? std::string(1, uv) + std::to_string(n + 1) : std::string(1, uv) + "_p" + std::to_string(n - 11);
}

}  // namespace

int main(int argc, char** argv) {
  int strides = 30, threads = omp_get_max_threads();
  std::vector<std::string> configs;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--strides") && i + 1 < argc) strides = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "-j") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else configs.push_back(argv[i]);
  }
  if (configs.empty()) {
    std::fprintf(stderr, "usage: %s [--strides N] [-j THREADS] CONFIG.json...\n", argv[0]);
    return 2;
  }
  const double tols[] = {0.15, 0.3, 0.5, 1.0, 2.0};
  std::printf("[\n");
  for (size_t c = 0; c < configs.size(); ++c) {
    const SweepConfig cfg = sweep_from_json(read_json_file(configs[c]));
    if (cfg.cells() == 0 || cfg.cell_scenario(0).start != StartKind::snapshot) {
      std::fprintf(stderr, "%s: base.start must be \"snapshot\" (distances are to the snapshot)\n", configs[c].c_str());
      return 2;
    }
    const SnapshotSet snaps = make_snapshots(cfg, threads);
    std::vector<Cell> cells(cfg.cells());
    #pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < static_cast<long>(cfg.cells()); ++i) {
      const size_t cell = static_cast<size_t>(i);
      Scenario sc = cfg.cell_scenario(cell);
      const Snapshot& start = snaps.snaps[snaps.index_of(cfg, cell)];
      if (!start.converged) continue;
      sc.stop.stop_on_recovery = false;
      sc.stop.stop_on_fall = true;
      sc.stop.horizon = 2 * strides;  // BSPs of both legs
      sc.stop.duration = 1e4;         // the horizon ends the run
      const Model m = make_model(sc.model);
      const RunResult r = simulate(m, sc, &start);
      cells[cell].fell = r.outcome != Outcome::walking;
      cells[cell].fell_in_horizon = cells[cell].fell && (cfg.horizon < 0 || r.bsps_after_push < cfg.horizon);
      cells[cell].d = r.section_distances;
    }
    size_t walking = 0, falling = 0;
    double floor_max = 0;
    std::vector<double> late;
    for (const Cell& x : cells) {
      if (x.fell) {
        ++falling;
        continue;
      }
      ++walking;
      for (size_t i = x.d.size() > 10 ? x.d.size() - 10 : 0; i < x.d.size(); ++i) {
        floor_max = std::max(floor_max, x.d[i]);
        late.push_back(x.d[i]);
      }
    }
    std::sort(late.begin(), late.end());
    const double floor_p99 = late.empty() ? NAN : late[static_cast<size_t>(0.99 * static_cast<double>(late.size() - 1))];
    std::printf("  {\"config\": \"%s\", \"cells\": %zu, \"walking\": %zu, \"falling\": %zu, \"strides_after_push\": %d,\n",
                configs[c].c_str(), cells.size(), walking, falling, strides);
    std::printf("   \"walking_floor\": {\"max\": %.4f, \"p99\": %.4f},\n", floor_max, floor_p99);
    if (!snaps.snaps.empty() && snaps.snaps.front().converged) {
      // the fastest-moving components at the base snapshot's section: a timing offset of
      // dt seconds shows in them as |dx/dt| dt
      const Snapshot& s0 = snaps.snaps[snaps.index_of(cfg, 0)];  // cell 0's
      const Model m0 = make_model(cfg.cell_scenario(0).model);
      State dx;
      Discrete d = s0.disc;
      rhs(m0, d, s0.section, dx);
      std::vector<int> order(kStateSize - 1);
      for (int i = 1; i < kStateSize; ++i) order[static_cast<size_t>(i - 1)] = i;
      std::sort(order.begin(), order.end(), [&](int a, int b) { return std::fabs(dx[a]) > std::fabs(dx[b]); });
      std::printf("   \"fastest_section_components\": {");
      for (int k = 0; k < 3; ++k)
        std::printf("%s\"%s\": %.1f", k ? ", " : "", state_name(order[static_cast<size_t>(k)]).c_str(), dx[order[static_cast<size_t>(k)]]);
      std::printf("},\n");
    }
    std::printf("   \"falling_closest_window\": {");
    for (int k = 1; k <= 3; ++k) {
      double best = INFINITY;
      for (const Cell& x : cells)
        if (x.fell) best = std::min(best, closest_window(x.d, k));
      std::printf("%s\"k%d\": %.4f", k > 1 ? ", " : "", k, best);
    }
    std::printf("},\n   \"rules\": [\n");
    bool first = true;
    for (int k = 1; k <= 3; ++k) {
      for (double tol : tols) {
        size_t false_rec = 0, false_in_horizon = 0, unconfirmed = 0;
        double sum = 0;
        for (const Cell& x : cells) {
          const int at = decided_at(x.d, k, tol);
          if (x.fell) {
            false_rec += at >= 0;
            false_in_horizon += at >= 0 && x.fell_in_horizon;
          } else if (at < 0) {
            ++unconfirmed;
          } else {
            sum += at + 1;
          }
        }
        const size_t confirmed = walking - unconfirmed;
        std::printf("%s    {\"k\": %d, \"tol\": %.2f, \"false_in_horizon\": %zu, \"false_any_time\": %zu, \"unconfirmed\": %zu, "
                    "\"strides_to_decide\": %.2f}",
                    first ? "" : ",\n", k, tol, false_in_horizon, false_rec, unconfirmed,
                    confirmed ? sum / static_cast<double>(confirmed) : NAN);
        first = false;
      }
    }
    std::printf("\n   ]}%s\n", c + 1 < configs.size() ? "," : "");
    std::fflush(stdout);
  }
  std::printf("]\n");
  return 0;
}
