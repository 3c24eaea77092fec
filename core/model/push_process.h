// A random push process (scenario field "push_process", docs/random_pushes.md): after each BSP a
// push arrives with probability p, its delay or phase, force and direction drawn from the given
// distributions. Every draw is a Philox4x32-10 value keyed by (seed, realisation, BSP index,
// slot), so realisation i meets the same pushes at its k-th BSP whatever the thread, shard, policy
// or what the walker did before (common random numbers); a fallen walker meets no more.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/config_io.h"
#include "core/model/params.h"
#include "core/model/state_names.h"

namespace reinit {

struct NormalDist {
  double mean = 0.0;
  double sd = 0.0;  // 0: not given
};

// one of: uniform [lo, hi], normal {mean, sd}, log_uniform [lo, hi] (0 < lo), choice [values]
// (each equally likely); a plain number in a config is read as choice [number]. None given: 0.
// The same kinds as a sampled sweep axis (sweep/sampling/distribution.h, AxisDistribution), but not the
// same type: this one is a scenario field (visit_fields: read, written back and swept as every
// field is), is drawn by its own maps (two uniforms and Box-Muller for the normal, pow for the
// log-uniform) where an axis maps one uniform through its inverse CDF, and its numbers are
// fixed by the mfpt records: one map for both would change the records or the sampled maps.
struct ProcessDistribution {
  std::vector<double> uniform, log_uniform, choice;
  NormalDist normal;
  bool given() const { return !uniform.empty() || !log_uniform.empty() || !choice.empty() || normal.sd > 0; }
  // the value at the open-interval uniforms u1, u2 (u2 only for the normal's Box-Muller)
  double at(double u1, double u2) const;
};

enum class ProcessAfter { any_bsp, left_bsp, right_bsp };
enum class PushDirection { backward, forward, both };
enum class PushShape { square, half_sine };  // a push's time course (also scenario pushes)
// what arrives: a push on the hip, or a kick (a jump of the state, as a scenario's perturb)
enum class ProcessKind { push, kick };
// a kick's direction and norm: the jump is size * u, u_i = scale_i d_i / |d| (scaled_unit), its
// size drawn from the process's `force` distribution, signed by `direction` (backward: along
// +d, forward: along -d, both: either)
struct ProcessKick {
  StateVector direction;
  StateScale scale;
};

struct PushProcess {
  double probability = 0.0;  // chance of a push after each BSP of the kind (0: no process)
  ProcessKind kind = ProcessKind::push;
  ProcessKick kick;          // kind "kick": the jump's direction and norm
  ProcessAfter after = ProcessAfter::any_bsp;
  ProcessDistribution delay;  // after the BSP [s]
  ProcessDistribution phase;  // further delay in steady-gait step periods [1]
  ProcessDistribution force;  // magnitude [N]
  PushDirection direction = PushDirection::backward;
  double duration = 0.1;  // [s]
  PushShape shape = PushShape::square;
  int max_steps = 100;    // the process (and the run) ends as walking after this many BSPs [1]
  int seed = 0;           // the generator's key [1]
  int realisation = 0;    // which realisation of the process this run is [1]
  bool active() const { return probability > 0.0; }
};

// what the process holds for the BSP with this index (counted from 0 over both legs)
struct ProcessDraw {
  bool arrives = false;
  double delay = 0.0;  // after the BSP, phase included [s]
  double force = 0.0;  // signed: positive pushes backward [N]
};
// a push the process gave a run
struct ProcessPush {
  int bsp = 0;          // the process BSP it followed (0: the start, k: the run's k-th BSP) [1]
  double onset = 0;     // [s]
  double force = 0;     // peak, signed: positive pushes backward [N]; a kick's signed size [1]
  double duration = 0;  // [s]
};

// the impulse a push of len steps of dt applies (square: F len dt; half sine: the midpoint sum
// F dt sum_j sin(pi (j + 1/2) / len) = F dt / sin(pi / (2 len))) [N s]
double push_impulse(PushShape shape, double force, long len, double dt);

ProcessDraw draw_push(const PushProcess& p, std::uint32_t bsp_index, double step_period);

// the uniform in (0, 1) at (seed, realisation, BSP index, slot)
double process_uniform(int seed, int realisation, std::uint32_t bsp_index, std::uint32_t slot);

template <class V> void visit_fields(NormalDist& d, V& v) {
  v.num("mean", d.mean, "1", Range{-1e6, 1e6});
  v.num("sd", d.sd, "1", Range{0.0, 1e6});
}

template <class V> void visit_fields(ProcessDistribution& d, V& v) {
  v.numbers("uniform", d.uniform, "1", Range{-1e6, 1e6});
  v.object("normal", d.normal);
  v.numbers("log_uniform", d.log_uniform, "1", Range{0.0, 1e6, true, false});
  v.numbers("choice", d.choice, "1", Range{-1e6, 1e6});
}

template <class V> void visit_fields(ProcessKick& k, V& v) {
  v.object("direction", k.direction);
  v.object("scale", k.scale);
}

template <class V> void visit_fields(PushProcess& p, V& v) {
  v.num("probability", p.probability, "1", Range{0.0, 1.0});
  v.choice("kind", p.kind, {{"push", ProcessKind::push}, {"kick", ProcessKind::kick}});
  v.object("kick", p.kick);
  v.choice("after", p.after,
           {{"any_bsp", ProcessAfter::any_bsp}, {"left_bsp", ProcessAfter::left_bsp},
            {"right_bsp", ProcessAfter::right_bsp}});
  v.object("delay", p.delay);
  v.object("phase", p.phase);
  v.object("force", p.force);
  v.choice("direction", p.direction,
           {{"backward", PushDirection::backward}, {"forward", PushDirection::forward}, {"both", PushDirection::both}});
  v.num("duration", p.duration, "s", Range{0.0, 100.0, true, false});
  v.choice("shape", p.shape, {{"square", PushShape::square}, {"half_sine", PushShape::half_sine}});
  v.integer("max_steps", p.max_steps, 1, 10000000);
  v.integer("seed", p.seed, 0, 2147483647);
  v.integer("realisation", p.realisation, 0, 2147483647);
}

// cross-field checks (ConfigError naming push_process.<field>): one distribution each, in
// range for its field, duration at least dt
void validate_push_process(const PushProcess& p, double dt, bool snapshot_start);

// a plain number given for push_process.force, .delay or .phase is read as {"choice": [x]}
void normalise_push_process(Json& scenario);

}  // namespace reinit
