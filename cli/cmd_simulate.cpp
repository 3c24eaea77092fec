// reinit simulate / snapshot / defaults
#include <chrono>
#include <filesystem>
#include <cstdio>

#include "cli/commands.h"

namespace reinit::cli {

void add_simulate(CLI::App& app) {
  auto* sub = app.add_subcommand("simulate", "Run one scenario and write a JSON summary");
  static std::string config, out = "-", traj;
  static bool no_bsps = false;
  sub->add_option("config", config, "scenario JSON (see configs/ and docs/config.md)")->required();
  sub->add_option("-o,--output", out, "summary JSON path ('-' = stdout)");
  sub->add_option("-t,--trajectory", traj, "write a decimated trajectory here (.csv or .json; "
                                           "output.every sets the decimation)");
  sub->add_flag("--no-bsps", no_bsps, "leave the per-BSP list out of the summary");
  register_command(sub, [] {
    Scenario sc = load_scenario_file(config);
    const bool traj_json = traj.size() > 5 && traj.substr(traj.size() - 5) == ".json";
    check_writable(out, "--output");
    check_writable(traj, "--trajectory");
    if (!traj.empty() && out != "-" && !out.empty()) {
      std::error_code ec1, ec2;
      const auto a = std::filesystem::weakly_canonical(out, ec1), b = std::filesystem::weakly_canonical(traj, ec2);
      if (!ec1 && !ec2 && a == b)
        throw ConfigError("--trajectory", "'" + traj + "' is also the summary's path (--output): give two files");
    }
    const Model m = make_model(sc.model);
    const auto t0 = std::chrono::steady_clock::now();
    Snapshot snap;
    const bool need_snap = sc.start == StartKind::snapshot;
    if (need_snap) {
      snap = make_snapshot(m, sc);
      if (!snap.converged)
        throw std::runtime_error(std::string("snapshot: the steady gait was not reached ") +
                                          (sc.snapshot.continuation ? "by continuation from the default gait ("
                                                                    : "from the start state (") +
                                          std::to_string(snap.strides) + " strides, residual " +
                                          format_number(snap.residual) +
                                          "): try snapshot.continuation, start \"initial\" or other parameters");
    }
    Trajectory tr;
    const bool want_traj = !traj.empty();
    const RunResult r = simulate(m, sc, need_snap ? &snap : nullptr, want_traj ? &tr : nullptr);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Json j = metadata();
    j["config_file"] = config;
    j["result"] = result_to_json(r, !no_bsps);
    if (need_snap)
      j["snapshot"] = {{"strides", snap.strides}, {"residual", snap.residual},
                       {"period", snap.period}, {"time", snap.time}};
    j["wall_time_s"] = wall;
    j["config"] = to_json(sc);
    // the trajectory first: a failure then leaves no summary that claims a finished run
    if (want_traj)
      write_file_atomic(traj, traj_json ? tr.to_json() : tr.to_csv());
    write_output(out, j.dump(2) + "\n");
    std::fprintf(stderr,
                 "reinit: %s after %.2f s: %d BSPs, %.3f m, mean speed %.3f m/s, step period "
                 "%.4f s, step length %.4f m, knee at BSP %.4f rad, peak knee torque in stance %.3f Nm/N\n",
                 outcome_name(r.outcome), r.t_end, r.n_bsps, r.distance, r.mean_speed, r.step_period,
                 r.step_length, r.knee_at_bsp, r.peak_torque_stance.knee);
    return 0;
  });
}

void add_snapshot(CLI::App& app) {
  auto* sub = app.add_subcommand("snapshot", "Walk to the steady gait and write its snapshot");
  static std::string config, out = "-";
  sub->add_option("config", config, "scenario JSON (model, dt, initial, snapshot are used)")->required();
  sub->add_option("-o,--output", out, "snapshot JSON path ('-' = stdout)");
  register_command(sub, [] {
    const Scenario sc = load_scenario_file(config);
    const Model m = make_model(sc.model);
    const Snapshot s = make_snapshot(m, sc);
    Json j = metadata();
    j["snapshot"] = snapshot_to_json(s, sc.model);
    write_output(out, j.dump(2) + "\n");
    std::fprintf(stderr, "reinit: snapshot %s after %d strides (%.2f s), residual %.3g, period %.5f s\n",
                 s.converged ? "converged" : "NOT converged", s.strides, s.time, s.residual, s.period);
    return s.converged ? 0 : 1;
  });
}

void add_defaults(CLI::App& app) {
  auto* sub = app.add_subcommand("defaults", "Print the default scenario with every field");
  register_command(sub, [] {
    write_output("-", to_json(Scenario{}).dump(2) + "\n");
    return 0;
  });
}

}  // namespace reinit::cli
