// reinit simulate / snapshot / defaults
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>

#include "cli/api.h"
#include "cli/commands.h"
#include "core/model/field_docs.h"
#include "core/stability/gait_stability.h"

namespace reinit::cli {

namespace {

struct SimulateArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out = "-";
  std::string traj;
  bool no_bsps = false;
};

// ConfigError for outputs that cannot be written, or that are an input, before the run
void check_outputs(const SimulateArgs& a, const Scenario& sc) {
  check_distinct(scenario_inputs(a.config, sc), {{"--output", a.out}, {"--trajectory", a.traj}});
  check_writable(a.out, "--output");
  check_writable(a.traj, "--trajectory");
}

int simulate_command(const SimulateArgs& a) {
  const Scenario sc = load_scenario_file(a.config, a.sets);
  check_outputs(a, sc);
  Trajectory tr;
  const bool want_traj = !a.traj.empty();
  RunResult r;
  const Json j = simulate_document(sc, a.config, !a.no_bsps, want_traj ? &tr : nullptr, nullptr, &r);
  // the trajectory first: a failure then leaves no summary that claims a finished run
  if (want_traj) {
    const bool traj_json = a.traj.size() > 5 && a.traj.substr(a.traj.size() - 5) == ".json";
    write_output(a.traj, traj_json ? tr.to_json() : tr.to_csv());
  }
  write_output(a.out, j.dump(2) + "\n");
  std::fprintf(stderr,
               "reinit: %s after %.2f s: %d BSPs, %.3f m, mean speed %.3f m/s, step period "
               "%.4f s, step length %.4f m, knee at BSP %.4f rad, peak knee torque in stance %.3f Nm/N\n",
               outcome_name(r.outcome), r.t_end, r.n_bsps, r.distance, r.mean_speed, r.step_period,
               r.step_length, r.knee_at_bsp, r.peak_torque_stance.knee);
  return 0;
}

struct SnapshotArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out = "-";
  bool stability = false, dt_check = false;
};

// the located gait's Floquet multipliers and sensitivity norm, on stderr
void print_stability(const GaitStability& g) {
  if (!g.ok) {
    std::fprintf(stderr, "reinit: stability: %s\n", g.failure.c_str());
    return;
  }
  const std::complex<double> mu = g.floquet.multipliers[0];
  std::fprintf(stderr,
               "reinit: stability: dominant Floquet multiplier %.4f%+.4fi (modulus %.4f) at FD step %.3g (agreement "
               "%.2g), gait sensitivity norm %.4g; located gait %.3g from the snapshot's section\n",
               mu.real(), mu.imag(), std::abs(mu), g.floquet.h, g.floquet.agreement, g.gsn, g.distance_to_snapshot);
}

int snapshot_command(const SnapshotArgs& a) {
  const Scenario sc = load_scenario_file(a.config, a.sets);
  check_distinct(scenario_inputs(a.config, sc), {{"--output", a.out}});
  bool converged = false;
  GaitStability g;
  if (a.dt_check && !a.stability) throw ConfigError("--dt-check", "checks the stability: give --stability too");
  const Json j = snapshot_document(sc, a.stability, &converged, &g, a.dt_check);
  write_output(a.out, j.dump(2) + "\n");
  if (a.stability && converged) print_stability(g);
  if (j.contains("numerical"))
    std::fprintf(stderr, "reinit: dt check (dt, dt/2, dt/4): %s\n",
                 j["numerical"].value("verdict", j["numerical"].value("failure", std::string("?"))).c_str());
  const Json& s = j["snapshot"];
  std::fprintf(stderr, "reinit: snapshot %s after %d strides (%.2f s), residual %.3g, period %.5f s\n",
               converged ? "converged" : "NOT converged", s["strides"].get<int>(), s["time"].get<double>(),
               s["residual"].is_number() ? s["residual"].get<double>() : NAN,
               s["period"].is_number() ? s["period"].get<double>() : NAN);
  return converged ? 0 : 1;
}

}  // namespace

Subcommand add_simulate(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand("simulate", "Run one scenario and write a JSON summary");
  sub->add_option("config", a->config, "scenario JSON (see configs/ and docs/config.md)")->required();
  sub->add_option("-o,--output", a->out, "summary JSON path ('-' = stdout)");
  sub->add_option("-t,--trajectory", a->traj, "write a decimated trajectory here (.csv or .json; "
                                              "output.every sets the decimation)");
  sub->add_flag("--no-bsps", a->no_bsps, "leave the per-BSP list out of the summary");
  add_set_option(sub, a->sets);
  return {sub, [a] { return simulate_command(*a); }};
}

Subcommand add_snapshot(CLI::App& app) {
  auto a = std::make_shared<SnapshotArgs>();
  auto* sub = app.add_subcommand("snapshot", "Walk to the steady gait and write its snapshot");
  sub->add_option("config", a->config, "scenario JSON (model, dt, initial, snapshot are used)")->required();
  sub->add_option("-o,--output", a->out, "snapshot JSON path ('-' = stdout)");
  sub->add_flag("--stability", a->stability,
                "also the Floquet multipliers and gait sensitivity norm of the located stride map (docs/stability.md)");
  sub->add_flag("--dt-check", a->dt_check,
                "with --stability: the stability again at dt/2 and dt/4, with Richardson extrapolation of the period, "
                "speed, dominant multiplier and sensitivity norm (output block \"numerical\"; docs/model.md)");
  add_set_option(sub, a->sets);
  return {sub, [a] { return snapshot_command(*a); }};
}

Subcommand add_defaults(CLI::App& app) {
  auto describe = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("defaults", "Print the default scenario with every field");
  sub->add_flag("--describe", *describe, "print the table of every field: its default, unit, allowed range and a one-line "
                                         "description (the table docs/config.md holds)");
  return {sub, [describe] {
            write_output("-", *describe ? fields_markdown() : to_json(Scenario{}).dump(2) + "\n");
            return 0;
          }};
}

}  // namespace reinit::cli
