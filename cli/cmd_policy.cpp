// reinit policy fit: a table phi_c policy from a survival map (docs/random_pushes.md)
#include <cstdio>
#include <memory>

#include "cli/api.h"
#include "cli/commands.h"

namespace reinit::cli {

namespace {

struct PolicyArgs {
  std::string map, out;
};

int fit(const PolicyArgs& a) {
  check_distinct({{"the map", a.map}}, {{"--output", a.out}});
  check_writable(a.out, "--output");
  const Json p = policy_fit_document(read_result_file(a.map), a.map);
  write_output(a.out, p.dump(2) + "\n");
  std::fprintf(stderr, "reinit: table policy over %zu impulses%s from %s\n", p["impulse"].size(),
               p.contains("phase") ? (" x " + std::to_string(p["phase"].size()) + " phases").c_str() : "", a.map.c_str());
  return 0;
}

}  // namespace

Subcommand add_policy(CLI::App& app) {
  auto a = std::make_shared<PolicyArgs>();
  auto* sub = app.add_subcommand("policy", "Build phi_c policies (docs/random_pushes.md)");
  sub->require_subcommand(1);
  auto* f = sub->add_subcommand("fit", "A table policy from a force x phi_c (x phase) survival map: the walking band's centre per push");
  f->add_option("map", a->map, "survival map JSON written by reinit sweep")->required();
  f->add_option("-o,--output", a->out, "policy JSON (the value of a scenario's phi_c_policy); - for stdout")->required();
  return {sub, [a] { return fit(*a); }};
}

}  // namespace reinit::cli
