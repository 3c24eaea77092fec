// Closed-loop phi_c policies (scenario field "phi_c_policy", docs/random_pushes.md):
// - table: phi_c from the sensed push (its impulse and onset phase within the step), bilinear
//   in the table, clamped at its ends, set at the push's onset for the approach to the coming
//   BSP; phi_c_normal from the next BSP on when no push was sensed in that step;
// - linear: phi_c = phi_c_normal + sum_j K_j (y_j - y_j*) at each posture-neuron onset t1, the
//   observables y of the state at t1 and y* those of the steady gait at the same leg's t1.
#pragma once

#include <array>
#include <vector>

#include "core/io/config_io.h"
#include "core/model/params.h"
#include "core/model/state.h"

namespace reinit {

enum class PolicyType { none, table, linear };

// observables of a linear policy, named after the state (core/model/state.h) as seen from the leg of
// the onset: x3, x4 (and rates) are that leg's thigh and shank, x5, x6 the other leg's (for a
// left onset exactly the state's; for a right onset the legs swap); phi1 is that leg's knee angle
constexpr int kPolicyObservables = 12;
struct ObservableName {
  const char* name;
  const char* gain_unit;
};
inline constexpr std::array<ObservableName, kPolicyObservables> kObservables = {{
    {"x2", "rad/m"}, {"x3", "1"}, {"x4", "1"}, {"x5", "1"}, {"x6", "1"}, {"xd1", "rad s/m"},
    {"xd2", "rad s/m"}, {"xd3", "s"}, {"xd4", "s"}, {"xd5", "s"}, {"xd6", "s"}, {"phi1", "1"},
}};
using Observables = std::array<double, kPolicyObservables>;

struct PolicyGains {
  Observables k{};  // K_j per observable [rad per unit of y_j]
};

struct PhiPolicy {
  PolicyType type = PolicyType::none;
  std::vector<double> impulse;  // table rows: sensed impulse, increasing [N s]
  std::vector<double> phase;    // table columns: onset phase, increasing (empty: no phase axis) [1]
  std::vector<double> phi_c;    // row-major [impulse][phase] [rad]
  PolicyGains gains;
  // not a config field: y* at each leg's t1 in the steady gait (set once by prepare_policy,
  // core/engine/drive.h, so that runs need not walk a stride to find it; a run without it
  // finds it itself)
  bool steady_set = false;
  Observables steady[2]{};
};

template <class V> void visit_fields(PolicyGains& g, V& v) {
  for (int j = 0; j < kPolicyObservables; ++j)
    v.num(kObservables[j].name, g.k[j], kObservables[j].gain_unit, Range{-1e6, 1e6});
}

template <class V> void visit_fields(PhiPolicy& p, V& v) {
  v.choice("type", p.type, {{"none", PolicyType::none}, {"table", PolicyType::table}, {"linear", PolicyType::linear}});
  v.numbers("impulse", p.impulse, "N s", Range{-1e5, 1e5});
  v.numbers("phase", p.phase, "1", Range{0.0, 100.0});
  v.numbers("phi_c", p.phi_c, "rad", Range{-kPi / 2, kPi / 2});
  v.object("gains", p.gains);
}

// phi_c of a table policy for a sensed push (impulse [N s], phase [1]); bilinear, clamped
double table_phi_c(const PhiPolicy& p, double impulse, double phase);

// the observables at state x for an onset of `leg`
Observables policy_observables(const State& x, Leg leg);

// phi_c of a linear policy at an onset of `leg` in state x
double linear_phi_c(const PhiPolicy& p, double phi_c_normal, const State& x, Leg leg);

// cross-field checks (ConfigError naming phi_c_policy.<field>)
void validate_phi_policy(const PhiPolicy& p, bool schedule_set, bool snapshot_start);

// phi_c given as rows ([[...], ...], one per impulse) is read row-major into one list
void normalise_phi_policy(Json& scenario);
}  // namespace reinit
