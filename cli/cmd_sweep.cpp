// reinit sweep / merge
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "cli/adaptive_cli.h"
#include "cli/api.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "sweep/boundary/critical_curve.h"
#include "sweep/random/mfpt.h"
#include "sweep/run/estimate.h"
#include "sweep/run/runner.h"

namespace reinit::cli {

namespace {

struct SweepArgs : BatchArgs {
  std::string cell, format;
  bool no_adaptive = false;
};

// "name=value,name=value": each axis (by name or path) at the grid value nearest the value;
// an axis left out must have one value. ConfigError naming --cell and the axis otherwise
size_t cell_of_values(const SweepConfig& cfg, const std::string& spec) {
  if (cfg.sampled) throw ConfigError("--cell", "a sampled sweep's cells are draws, not a grid: give a cell index");
  std::vector<long> at(cfg.dims.size(), -1);
  size_t from = 0;
  while (from < spec.size()) {
    size_t end = spec.find(',', from);
    // a name may hold a comma: the item ends at a comma followed by another name=value
    while (end != std::string::npos && spec.find('=', end) == std::string::npos) end = spec.find(',', end + 1);
    const std::string item = spec.substr(from, end == std::string::npos ? std::string::npos : end - from);
    from = end == std::string::npos ? spec.size() : end + 1;
    const size_t eq = item.rfind('=');
    if (eq == std::string::npos) throw ConfigError("--cell", "expected NAME=VALUE, got '" + item + "'");
    const std::string name = item.substr(0, eq), text = item.substr(eq + 1);
    const Axis* ax = nullptr;
    for (const Axis& a : cfg.axes)
      if (a.name == name || a.path == name) ax = &a;
    if (!ax) {
      std::string names;
      for (const Axis& a : cfg.axes) names += (names.empty() ? "'" : ", '") + a.name + "' (" + a.path + ")";
      throw ConfigError("--cell", "no axis named '" + name + "'; the axes are " + names);
    }
    char* stop = nullptr;
    const double v = std::strtod(text.c_str(), &stop);
    if (text.empty() || *stop != '\0' || !std::isfinite(v))
      throw ConfigError("--cell", "axis '" + name + "': expected a number, got '" + text + "'");
    const std::vector<double>& vals = ax->values;
    size_t best = 0;
    for (size_t i = 1; i < vals.size(); ++i)
      if (std::fabs(vals[i] - v) < std::fabs(vals[best] - v)) best = i;
    const auto [lo, hi] = std::minmax_element(vals.begin(), vals.end());
    const double half = vals.size() > 1 ? 0.5 * (*hi - *lo) / static_cast<double>(vals.size() - 1) : 0.0;
    if (v < *lo - half || v > *hi + half)
      throw ConfigError("--cell", "axis '" + name + "': " + text + " " + ax->unit + " lies outside its values [" +
                                      format_number(*lo) + ", " + format_number(*hi) + "]");
    long& d = at[ax->dim];
    if (d >= 0 && d != static_cast<long>(best))
      throw ConfigError("--cell", "axis '" + name + "': its nearest value is point " + std::to_string(best) +
                                      " of its group, another axis of the group gives point " + std::to_string(d));
    d = static_cast<long>(best);
  }
  std::vector<size_t> coords(at.size());
  for (size_t k = 0; k < at.size(); ++k) {
    if (at[k] < 0 && cfg.dims[k] > 1) {
      const Axis* ax = nullptr;
      for (const Axis& a : cfg.axes)
        if (a.dim == k && !ax) ax = &a;
      throw ConfigError("--cell", "axis '" + ax->name + "' (" + std::to_string(cfg.dims[k]) + " values) is not given");
    }
    coords[k] = at[k] < 0 ? 0 : static_cast<size_t>(at[k]);
  }
  return cfg.grid().index(coords);
}

// --cell K (or NAME=VALUE,...): the cell's scenario JSON on stdout
int print_cell(const SweepConfig& cfg, const std::string& cell) {
  const bool digits = !cell.empty() && cell.size() <= 18 && cell.find_first_not_of("0123456789") == std::string::npos;
  if (!digits && cell.find('=') == std::string::npos)
    throw ConfigError("--cell", "expected a cell index (0, 1, ...) or axis values (\"push force=120,phi_c=0.22\"), got '" +
                                    cell + "'");
  const size_t k = digits ? std::stoul(cell) : cell_of_values(cfg, cell);
  if (k >= cfg.cells())
    throw ConfigError("--cell", "cell " + cell + " out of range (sweep has " + std::to_string(cfg.cells()) + " cells)");
  if (!digits) std::fprintf(stderr, "reinit: --cell %s is cell %zu\n", cell.c_str(), k);
  write_output("-", cfg.cell_json(k).dump(2) + "\n");
  return 0;
}

// --dry-run: counts from the axes' sizes (no axis made whole) and the estimated wall time: the
// central estimate from a sub-grid run as the sweep runs (estimate.h, production_probe), the
// bound from a few cells run alone on one thread (scalar, from their start)
int dry_run(const Json& doc, const Shard& shard, int nthreads, const SweepArgs& a) {
  const SweepProbe d = sweep_probe(doc);
  const size_t mine = shard_share(d.cells, shard);
  const CostEstimate e = estimate_cost(d);
  const double share = static_cast<double>(mine) / static_cast<double>(d.cells);
  const double snaps = e.snapshot_s / nthreads * share;
  const double bound = snaps + e.per_cell_s * static_cast<double>(mine) / nthreads;
  std::printf("cells: %zu (this shard: %zu), axes: %zu, snapshots: %zu\n", d.cells, mine, d.probe.axes.size(), e.snapshots);
  if (d.probe.sampled)
    std::printf("sample: %d cells drawn (%s, seed %d)\n", d.probe.sample.n,
                d.probe.sample.method == SampleMethod::sobol ? "scrambled Sobol" : "random", d.probe.sample.seed);
  std::printf("calibration: %.1f ms per cell over %zu cells (%zu cut at the wall-time cap, their time extrapolated), "
              "snapshots %.2f s; took %.2f s\n",
              e.per_cell_s * 1e3, e.calibration_cells, e.capped, e.snapshot_s, e.calibration_s);
  const CentralEstimate central = central_estimate(doc, d, e, nthreads, a);
  std::printf("estimated wall time with %d thread(s): %s; at most %s%s (%.3g s: those cells alone, scalar, from their start)\n",
              nthreads, central.text(static_cast<double>(mine), snaps).c_str(), e.capped ? "about " : "",
              fmt_duration(bound).c_str(), bound);
  print_dry_run_warnings(d.probe, e);
  return 0;
}

// the map (and CSV) of a finished sweep; the journal is removed once the map holds every cell
void write_map(const SweepConfig& cfg, const SweepArgs& a, const Json& map, const std::string& journal) {
  write_finished_map(map, a.out, map_format(a.format, a.out, "--format"), a.csv, a.csv.empty() ? "" : map_json_to_csv(map), journal);
  size_t walking = 0, total = 0, undecided = 0;
  for (const Json& o : map["results"]["outcome"])
    if (!o.is_null()) ++total, walking += o == "walking", undecided += o == "undecided";
  const Json& run = map["run"];
  std::fprintf(stderr, "reinit: %zu cells (%zu resumed) in %.1f s with %d thread(s): %zu walking, %zu not; map %s\n",
               total, run["cells_resumed"].get<size_t>(), run["wall_time_s"].get<double>(), run["threads"].get<int>(), walking,
               total - walking, a.out.c_str());
  warn_if_all_undecided(walking, undecided, cfg.horizon, "sweep");
  if (cfg.sampled) {
    const Json& w = map["basin_stability"]["walking"];
    std::fprintf(stderr, "reinit: basin stability (walking) %.4f, 95 %% Wilson interval [%.4f, %.4f] over %zu cells\n",
                 w["fraction"].get<double>(), w["ci95"][0].get<double>(), w["ci95"][1].get<double>(), total);
  }
}

// the sweep itself, resumable from OUTPUT.journal; exit 130 when stopped by a signal
int run_map(const AdaptiveSweep& s, const SweepArgs& a, int nthreads) {
  const SweepConfig& cfg = s.cfg;
  check_batch_outputs(a, cfg.base, "map", "--dry-run / --cell");
  const StopSignals signals;
  SweepOptions opt = batch_run_options(a, nthreads, signals);
  Progress bar;
  opt.progress = [&bar](size_t d, size_t t) { bar(d, t); };
  if (s.adaptive) return run_adaptive_map(s, MapPaths{a.config, a.out, a.csv, map_format(a.format, a.out, "--format")}, opt, bar);
  const Documented r = sweep_document(s, a.config, opt);
  if (r.interrupted) return stopped_exit("sweep", opt.journal_path, "finished cells");
  write_map(cfg, a, r.doc, opt.journal_path);
  return 0;
}

int sweep_command(const SweepArgs& a) {
  const Json doc = read_config(a.config, a.sets);
  const Shard shard = batch_shard(a);
  const int nthreads = batch_threads(a);
  const bool adaptive = !a.no_adaptive && doc.is_object() && doc.contains("adaptive");
  if (a.dry_run && a.cell.empty()) {
    if (adaptive) return adaptive_dry_run(doc, shard, !a.shard.empty(), nthreads, a);
    if (!a.no_adaptive || !doc.is_object() || !doc.contains("adaptive")) return dry_run(doc, shard, nthreads, a);
    Json plain = doc;
    plain.erase("adaptive");  // the full grid, as a plain sweep
    adaptive_spec_from_json(doc["adaptive"], sweep_shape(plain));  // --no-adaptive: the block is still checked
    return dry_run(plain, shard, nthreads, a);
  }
  map_format(a.format, a.out, "--format");  // checked before the run
  const AdaptiveSweep s = adaptive_sweep_from_json(doc, a.no_adaptive);
  if (!a.cell.empty()) return print_cell(s.cfg, a.cell);
  return run_map(s, a, nthreads);
}

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out, csv, format;
  bool mixed = false;
};

bool all_netcdf(const std::vector<std::string>& paths) {
  for (const std::string& p : paths)
    if (!is_netcdf_file(p)) return false;
  return !paths.empty();
}

int merge_command(const MergeArgs& a) {
  std::vector<NamedPath> shards;
  for (const std::string& p : a.inputs) shards.push_back({"the shard", p});
  check_distinct(shards, {{"--output", a.out}, {"--csv", a.csv}});
  check_writable(a.out, "--output");
  check_writable(a.csv, "--csv");
  const MapFormat format = map_format(a.format, a.out, "--format");
  // NetCDF shards to a NetCDF map: a block of cells at a time (an adaptive map's: whole)
  if (format == MapFormat::netcdf && a.csv.empty() && all_netcdf(a.inputs) &&
      merge_map_netcdf_streaming(a.inputs, a.out, a.mixed)) {
    std::fprintf(stderr, "reinit: merged %zu shards into %s (NetCDF, streamed)\n", a.inputs.size(), a.out.c_str());
    return 0;
  }
  std::vector<Json> docs;
  for (const std::string& p : a.inputs) docs.push_back(read_result_file(p));
  const auto json_only = [&](const char* what) {
    if (format == MapFormat::netcdf)
      throw ConfigError("--format", std::string("NetCDF holds survival maps; ") + what + " is written as JSON (give a .json output)");
  };
  if (!docs.empty() && is_mfpt(docs[0])) {  // shards of `reinit mfpt`
    json_only("an mfpt report");
    const Json whole = merge_mfpt(docs, a.inputs, a.mixed);
    write_output(a.out, whole.dump() + "\n");
    if (!a.csv.empty()) write_output(a.csv, mfpt_csv(whole));
    std::fprintf(stderr, "reinit: merged %zu shards into %s\n", a.inputs.size(), a.out.c_str());
    return 0;
  }
  const bool curves = !docs.empty() && is_curve(docs[0]);  // shards of `reinit critical`
  if (curves) json_only("a critical curve");
  const Json map = curves ? merge_curves(docs, a.inputs, a.mixed) : merge_shards(docs, a.inputs, a.mixed);
  write_map_file(a.out, map, format);
  if (!a.csv.empty()) write_output(a.csv, curves ? curve_json_to_csv(map) : map_json_to_csv(map));
  std::fprintf(stderr, "reinit: merged %zu shards into %s\n", a.inputs.size(), a.out.c_str());
  return 0;
}

}  // namespace

Subcommand add_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* sub = app.add_subcommand("sweep", "Run a sweep config and write a survival map (JSON)");
  add_batch_options(sub, *a, "sweep JSON: {base, axes, horizon, early_exit} (docs/sweep.md)", "survival map", "cells",
                    "print the cell count and an estimated wall time");
  sub->add_option("--format", a->format, "the map's format: json, netcdf (NetCDF-4, for big maps: docs/sweep.md) or auto "
                                         "(default: by -o's name, .nc is NetCDF)");
  sub->add_flag("--no-adaptive", a->no_adaptive, "run every cell of a config with \"adaptive\" (the full grid, as a plain sweep)");
  sub->add_option("--cell", a->cell, "print the scenario JSON of cell K, or of the cell nearest axis values given as "
                                     "\"NAME=VALUE,...\" by axis name or path (replay it with 'reinit simulate')");
  return {sub, [a] { return sweep_command(*a); }};
}

Subcommand add_merge(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  auto* sub = app.add_subcommand("merge", "Merge the shards of one run into the whole: the maps of a sweep, the curves of a critical "
                                          "search, or the reports of an mfpt run");
  sub->add_option("shards", a->inputs, "shard outputs written by 'reinit sweep|critical|mfpt --shard I/N', each checked before "
                                       "it is taken")->required();
  sub->add_option("-o,--output", a->out, "merged map path")->required();
  sub->add_option("--csv", a->csv, "also write one CSV row per cell here");
  sub->add_flag("--allow-mixed-builds", a->mixed, "merge shards made by different reinit builds (git commits)");
  sub->add_option("--format", a->format, "the merged map's format: json, netcdf or auto (default: by -o's name, .nc is "
                                         "NetCDF); shards may be either");
  return {sub, [a] { return merge_command(*a); }};
}

namespace {

struct ConvertArgs {
  std::string input, out, format;
};

int convert_command(const ConvertArgs& a) {
  check_distinct({{"the map", a.input}}, {{"--output", a.out}});
  check_writable(a.out, "--output");
  const MapFormat format = map_format(a.format, a.out, "--format");
  const Json map = read_result_file(a.input);
  if (!map.is_object() || map.value("format", Json()) != Json("reinit-survival-map"))
    throw ConfigError(a.input, "format: not a reinit survival map (convert takes a map or shard map)");
  write_map_file(a.out, map, format);
  std::fprintf(stderr, "reinit: %s written as %s\n", a.out.c_str(), format == MapFormat::netcdf ? "NetCDF-4" : "JSON");
  return 0;
}

}  // namespace

Subcommand add_convert(CLI::App& app) {
  auto a = std::make_shared<ConvertArgs>();
  auto* sub = app.add_subcommand("convert", "Write a survival map (or shard map) in the other format: JSON to NetCDF-4 or back, "
                                            "the same document");
  sub->add_option("map", a->input, "a map written by reinit sweep or merge, JSON or NetCDF")->required();
  sub->add_option("-o,--output", a->out, "the converted map")->required();
  sub->add_option("--format", a->format, "json, netcdf or auto (default: by -o's name, .nc is NetCDF)");
  return {sub, [a] { return convert_command(*a); }};
}

}  // namespace reinit::cli
