// reinit shock: the minimal fatal shock, a state perturbation's smallest fatal size over
// directions (docs/perturbations.md)
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/api.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "core/io/file_io.h"

namespace reinit::cli {

namespace {

struct ShockArgs : BatchArgs {
  std::string survey;  // --survey: a merged survey curve to report on
};

// the directions as CSV: the coordinates of each unit direction, its radius and bracket, its outcome
std::string directions_csv(const Json& doc) {
  std::string t;
  for (const Json& c : doc["coordinates"]) t += c.get<std::string>() + ",";
  t += "radius,survived,fell,status,outcome\n";
  for (const Json& d : doc["directions"]) {
    for (const Json& x : d["direction"]) t += format_number(x.get<double>()) + ",";
    t += format_number(d["radius"].get<double>()) + "," + format_number(d["survived"].get<double>()) + "," +
         (d["fell"].is_null() ? std::string() : format_number(d["fell"].get<double>())) + "," +
         d["status"].get<std::string>() + "," + d["outcome"].get<std::string>() + "\n";
  }
  return t;
}

void print_summary(const Json& doc, const std::string& out) {
  const Json& m = doc["minimal"];
  std::string dir;
  for (auto it = m["jump"].begin(); it != m["jump"].end(); ++it)
    dir += (dir.empty() ? "" : ", ") + it.key() + " " + format_number(it.value().get<double>());
  if (!m["found"].get<bool>()) {
    std::fprintf(stderr, "reinit: no direction of %zu fell up to radius %g; report %s\n", doc["directions"].size(),
                 doc["radius_max"].get<double>(), out.c_str());
    return;
  }
  std::fprintf(stderr, "reinit: minimal fatal shock over %zu directions: radius %g (walks at %g, %s at %g), jump {%s}",
               doc["directions"].size(), m["radius"].get<double>(), m["survived"].get<double>(),
               m["outcome"].get<std::string>().c_str(), m["fell"].get<double>(), dir.c_str());
  if (doc["refined"].is_object())
    std::fprintf(stderr, "; refined: radius %g", doc["refined"]["best"]["radius"].get<double>());
  std::fprintf(stderr, "; report %s\n", out.c_str());
}

int run(const ShockArgs& a) {
  const Json doc = read_config(a.config, a.sets);
  const ShockConfig cfg = shock_from_json(doc);
  const Shard shard = batch_shard(a);
  const int threads = batch_threads(a);
  if (a.dry_run) {
    std::printf("shock: %zu directions in %zu coordinates, radius [0, %g] to %g; refinement: %d directions x %d evaluations, "
                "each a search like one point's below\n",
                cfg.directions.size(), cfg.spec.coordinates.size(), cfg.spec.radius_max, cfg.spec.tolerance,
                cfg.spec.refine_best, cfg.spec.refine_maxeval);
    return critical_dry_run(cfg.critical, shard, threads, a);
  }
  const CriticalConfig lattice = critical_from_json(cfg.critical);
  check_batch_outputs(a, lattice.lattice.base, "shock report", "--dry-run");
  const StopSignals signals;
  SweepOptions opt = batch_run_options(a, threads, signals);
  if (opt.sharded && !a.csv.empty()) throw ConfigError("--csv", "a survey shard has no report to write as CSV: merge first");
  Json out;
  if (!a.survey.empty()) {
    if (opt.sharded) throw ConfigError("--shard", "a report of a merged survey is not sharded");
    out = shock_report_document(cfg, read_json_file(a.survey), a.config, opt);
  } else {
    Progress bar("directions", "shock");
    opt.progress = [&bar](size_t d, size_t t) { bar(d, t); };
    const Documented r = shock_document(cfg, a.config, opt);
    if (r.interrupted) return stopped_exit("survey", opt.journal_path, "finished runs");
    out = r.doc;
  }
  write_finished(out, a.out, a.csv, a.csv.empty() ? "" : directions_csv(out), opt.journal_path);
  if (opt.sharded)
    std::fprintf(stderr, "reinit: survey shard %d/%d written to %s: merge the shards (reinit merge), then "
                 "reinit shock %s --survey MERGED -o REPORT\n", shard.index, shard.count, a.out.c_str(), a.config.c_str());
  else
    print_summary(out, a.out);
  return 0;
}

}  // namespace

Subcommand add_shock(CLI::App& app) {
  auto a = std::make_shared<ShockArgs>();
  auto* sub = app.add_subcommand("shock", "The minimal fatal shock: the smallest state perturbation, over directions, after "
                                          "which the walker falls (docs/perturbations.md)");
  add_batch_options(sub, *a, "shock JSON: {base with perturb[0], coordinates, directions, radius, horizon, refine}",
                    "shock report", "directions", "print the survey's directions, runs per direction and an estimated wall time");
  sub->add_option("--survey", a->survey, "report on this merged survey curve (reinit merge of the --shard outputs) instead of "
                                         "surveying");
  return {sub, [a] { return run(*a); }};
}

}  // namespace reinit::cli
