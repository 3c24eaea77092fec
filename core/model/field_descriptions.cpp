// One line per scenario field (core/model/field_docs.h); a test checks that every field has one
// and that no line names a field that is gone.
#include <string>
#include <vector>

#include "core/model/field_docs.h"
#include "core/model/state_names.h"

namespace reinit {

namespace {

struct FieldLine {
  const char* path;
  const char* line;
};

// field path -> one line: a table at namespace scope (constant data, no static initialiser)
constexpr FieldLine kLines[] = {
    {"model.body.m1", "hip point mass"},
    {"model.body.m2", "left thigh mass"},
    {"model.body.m3", "left shank mass"},
    {"model.body.m4", "right thigh mass"},
    {"model.body.m5", "right shank mass"},
    {"model.body.l1", "left thigh length"},
    {"model.body.l2", "left shank length"},
    {"model.body.l3", "right thigh length"},
    {"model.body.l4", "right shank length"},
    {"model.body.g", "gravity"},
    {"model.ground.k_g", "ground stiffness (vertical and horizontal spring at a foot in contact)"},
    {"model.ground.b_g", "ground damping"},
    {"model.ground.terrain", "ground shape: level, or a constant slope"},
    {"model.ground.slope", "terrain height per metre forward for terrain \"slope\" (y_g = slope x)"},
    {"model.joints.k_r", "passive knee-stop stiffness"},
    {"model.joints.b_r", "passive knee-stop damping"},
    {"model.joints.b", "viscous damping of every joint"},
    {"model.joints.p1", "hip flexor gain"},
    {"model.joints.p2", "hip extensor gain"},
    {"model.joints.p3", "knee flexor gain"},
    {"model.joints.p4", "knee extensor gain"},
    {"model.joints.p5", "ankle gain (neurons 5 and 11)"},
    {"model.joints.p6", "ankle gain in stance (neurons 6 and 12)"},
    {"model.joints.p_e1", "hip limiter stiffness"},
    {"model.joints.p_v1", "hip limiter damping"},
    {"model.joints.p_e2", "knee limiter stiffness"},
    {"model.joints.p_v2", "knee limiter damping"},
    {"model.joints.x_h", "hip spread at which the hip limiter starts"},
    {"model.joints.x_k", "knee flexion at which the knee limiter starts"},
    {"model.posture.p_b1", "posture controller PD stiffness towards phi_c"},
    {"model.posture.p_b2", "posture controller PD damping"},
    {"model.posture.alpha", "posture antagonist gain"},
    {"model.posture.delta", "clip of the posture torque"},
    {"model.posture.phi_c_normal", "knee target of steps the schedule does not set"},
    {"model.posture.enabled", "posture controller torque on or off"},
    {"model.neural.tau", "membrane time constant of the neurons other than 4, 10, p1, p2"},
    {"model.neural.tau_kp", "membrane time constant of neurons 4, 10, p1, p2"},
    {"model.neural.r", "BVP slow variable: its rate (readings.bvp_slow rate) or time constant (time_constant; then in s)"},
    {"model.neural.r_kp", "the same for neurons 4, 10, p1, p2"},
    {"model.neural.time_scale", "slows all neural dynamics: tau becomes s tau, r becomes r/s"},
    {"model.neural.gamma", "tonic input u0 while the hip is above Gamma"},
    {"model.neural.Gamma", "hip height below which the tonic input is 0"},
    {"model.neural.a", "BVP constant a"},
    {"model.neural.b", "BVP constant b"},
    {"model.neural.feedback", "sensory feedback to the CPG on or off"},
    {"model.neural.weights", "CPG connections (default: Appendix B.2 verbatim); a list replaces the whole set"},
    {"model.neural.weights[].from", "sending neuron: \"1\" to \"12\", \"p1\" or \"p2\""},
    {"model.neural.weights[].to", "receiving neuron: \"1\" to \"12\", \"p1\" or \"p2\""},
    {"model.neural.weights[].w", "connection weight"},
    {"model.fall.hip_height", "a fall: the hip drops below this height"},
    {"model.fall.max_speed", "diverged: the hip speed xd1 or xd2 exceeds this in magnitude"},
    {"model.fall.max_rate", "diverged: an angular rate xd3..xd6 exceeds this in magnitude"},
    {"model.readings.inertia", "rod inertia about its centre (m l^2/12) or about its end as printed (m l^2/3)"},
    {"model.readings.bvp_slow", "BVP slow variable with r as a rate, or as a time constant as printed"},
    {"model.readings.weight_direction", "w_ab read from a to b, or into a from b (eq. 2.1 literal)"},
    {"model.readings.passive_knee", "knee stop k_r f(h) + b_r g(h) hd, or k_r f(h) - b_r f(h) as printed"},
    {"model.readings.limiter_signs", "hip and knee limiters as restoring PD terms, or with the printed signs"},
    {"model.readings.antagonist", "posture antagonist only in swing while the knee is straighter than phi_c, or always on (eq. 2.4)"},
    {"model.readings.posture_damping", "posture PD damping +p_b2 kd, or -p_b2 kd as printed"},
    {"model.readings.t_r2_neuron", "neuron driving the knee flexor torque T_r2: u3 (symmetric with T_r5) or u2 as printed"},
    {"model.readings.w_7_12", "the printed weight w_{7,12} read as w_{7,11} (left/right symmetry) or as printed"},
    {"dt", "RK4 step"},
    {"start", "start from the steady-gait snapshot (reached from initial once per run) or from initial itself"},
    {"initial.x3", "left thigh angle at the start"},
    {"initial.x4", "left shank angle at the start"},
    {"initial.x5", "right thigh angle at the start"},
    {"initial.x6", "right shank angle at the start"},
    {"initial.xd1", "forward hip speed at the start"},
    {"initial.contact_tolerance", "a foot this close to the ground starts in contact"},
    {"snapshot.file", "start from this snapshot (written by reinit snapshot -o; checked against the model and dt) instead of walking to the steady gait"},
    {"snapshot.file_checksum", "FNV-1a of snapshot.file's JSON, filled in when the config is read (the config hash then names the file's content); given, it pins the file: a run whose file has another content is refused"},
    {"snapshot.tolerance", "steady gait: Poincare residual (max-norm at the left-BSP section) to accept"},
    {"snapshot.min_strides", "left BSPs walked before the residual is tested"},
    {"snapshot.max_strides", "left BSPs after which the search gives up (no steady gait)"},
    {"snapshot.continuation", "reach this model's gait from the default model's by a parameter ramp (docs/model.md)"},
    {"snapshot.ramp_time", "duration of the continuation ramp"},
    {"pushes", "pushes on the hip, each on its own schedule"},
    {"pushes[].force", "peak magnitude; positive pushes backward"},
    {"pushes[].duration", "how long the push lasts"},
    {"pushes[].shape", "constant force, or a half sine"},
    {"pushes[].onset.after", "what the onset counts from: an absolute time or the index-th BSP of a leg (or of either)"},
    {"pushes[].onset.index", "which BSP of that kind, counted from 0 at the start of the run"},
    {"pushes[].onset.delay", "delay after that BSP"},
    {"pushes[].onset.phase", "further delay in steady-gait step periods (half the snapshot's stride period)"},
    {"pushes[].onset.time", "absolute onset for after \"time\""},
    {"phi_c_schedule.reference", "BSP 0 is the first BSP after the onset of pushes[push] (\"push\") or of the run (\"start\")"},
    {"phi_c_schedule.push", "the push the schedule counts from (reference \"push\")"},
    {"phi_c_schedule.values", "knee target during the approach to the j-th BSP from the reference; later BSPs use phi_c_normal"},
    {"stop.duration", "longest simulated time"},
    {"stop.horizon", "stop as walking this many BSPs after the last push ends (-1: off)"},
    {"stop.stop_on_recovery", "stop as walking once the gait is back at the snapshot"},
    {"stop.stop_on_fall", "end the run at a fall (false: integrate on to the duration)"},
    {"stop.recovery_tolerance", "section distance to the snapshot that counts as back at the gait"},
    {"stop.recovery_strides", "successive left BSPs within the tolerance that count as recovered"},
    {"perturb", "state perturbations: jumps of the state itself at an onset (docs/perturbations.md)"},
    {"perturb[].onset.after", "what the onset counts from: an absolute time or the index-th BSP of a leg (or of either)"},
    {"perturb[].onset.index", "which BSP of that kind, counted from 0 at the start of the run"},
    {"perturb[].onset.delay", "delay after that BSP"},
    {"perturb[].onset.phase", "further delay in steady-gait step periods (half the snapshot's stride period)"},
    {"perturb[].onset.time", "absolute onset for after \"time\""},
    {"perturb[].size", "length of a jump along direction, in the norm the scale sets (sqrt of the sum of (jump / scale)^2)"},
    {"push_process.kind", "what arrives: a push on the hip, or a kick (a jump of the state along kick.direction, its size drawn from force)"},
    {"push_process.probability", "chance of a push after each BSP of the kind (0: no push process; docs/random_pushes.md)"},
    {"push_process.after", "which BSPs a push may follow: either leg's, the left's or the right's"},
    {"push_process.delay.uniform", "delay of the onset after the BSP [s]: uniform on [lo, hi]"},
    {"push_process.delay.normal.mean", "delay of the onset after the BSP [s]: mean of a normal"},
    {"push_process.delay.normal.sd", "delay of the onset after the BSP [s]: standard deviation of a normal (0: not normal)"},
    {"push_process.delay.log_uniform", "delay of the onset after the BSP [s]: log-uniform on [lo, hi], 0 < lo"},
    {"push_process.delay.choice", "delay of the onset after the BSP [s]: one of these values, each equally likely"},
    {"push_process.phase.uniform", "further onset delay in steady-gait step periods: uniform on [lo, hi]"},
    {"push_process.phase.normal.mean", "further onset delay in steady-gait step periods: mean of a normal"},
    {"push_process.phase.normal.sd", "further onset delay in steady-gait step periods: standard deviation of a normal (0: not normal)"},
    {"push_process.phase.log_uniform", "further onset delay in steady-gait step periods: log-uniform on [lo, hi], 0 < lo"},
    {"push_process.phase.choice", "further onset delay in steady-gait step periods: one of these values, each equally likely"},
    {"push_process.force.uniform", "push magnitude [N]; a plain number is one value: uniform on [lo, hi]"},
    {"push_process.force.normal.mean", "push magnitude [N]; a plain number is one value: mean of a normal"},
    {"push_process.force.normal.sd", "push magnitude [N]; a plain number is one value: standard deviation of a normal (0: not normal)"},
    {"push_process.force.log_uniform", "push magnitude [N]; a plain number is one value: log-uniform on [lo, hi], 0 < lo"},
    {"push_process.force.choice", "push magnitude [N]; a plain number is one value: one of these values, each equally likely"},
    {"push_process.direction", "backward pushes, forward pushes, or either with probability 1/2"},
    {"push_process.duration", "how long each push lasts"},
    {"push_process.shape", "constant force, or a half sine"},
    {"push_process.max_steps", "the run ends as walking (censored) after this many BSPs"},
    {"push_process.seed", "key of the counter-based generator (reinit mfpt sets it from its seed)"},
    {"push_process.realisation", "which realisation of the process this run is (reinit mfpt runs 0..R-1)"},
    {"phi_c_policy.type", "closed-loop knee target: none, a table over the sensed push, or linear feedback at t1"},
    {"phi_c_policy.impulse", "table rows: sensed impulse since the last BSP, increasing (positive backward)"},
    {"phi_c_policy.phase", "table columns: onset phase of the sensed push in steady step periods, increasing (empty: none)"},
    {"phi_c_policy.phi_c", "table values, row-major [impulse][phase] (rows [[...], ...] accepted)"},
    {"phi_c_policy.gains.x2", "linear gain on the hip height at t1, minus the steady gait's"},
    {"phi_c_policy.gains.x3", "linear gain on the onset leg's thigh angle at t1, minus the steady gait's"},
    {"phi_c_policy.gains.x4", "linear gain on the onset leg's shank angle at t1, minus the steady gait's"},
    {"phi_c_policy.gains.x5", "linear gain on the other thigh angle at t1, minus the steady gait's"},
    {"phi_c_policy.gains.x6", "linear gain on the other shank angle at t1, minus the steady gait's"},
    {"phi_c_policy.gains.xd1", "linear gain on the hip speed at t1, minus the steady gait's"},
    {"phi_c_policy.gains.xd2", "linear gain on the hip vertical speed at t1, minus the steady gait's"},
    {"phi_c_policy.gains.xd3", "linear gain on the onset leg's thigh rate at t1, minus the steady gait's"},
    {"phi_c_policy.gains.xd4", "linear gain on the onset leg's shank rate at t1, minus the steady gait's"},
    {"phi_c_policy.gains.xd5", "linear gain on the other thigh rate at t1, minus the steady gait's"},
    {"phi_c_policy.gains.xd6", "linear gain on the other shank rate at t1, minus the steady gait's"},
    {"phi_c_policy.gains.phi1", "linear gain on the onset leg's knee angle at t1, minus the steady gait's"},
    {"output.every", "keep every n-th RK4 step in the trajectory"},
};

// the state-vector fields of a perturbation, one per coordinate (core/model/state_names.h)
std::string state_field_description(const std::string& path) {
  const struct {
    const char* parent;
    const char* what;
  } kinds[] = {{"perturb[].delta.", "added at the onset to the "},
               {"perturb[].direction.", "the jump's direction, component along the "},
               {"perturb[].scale.", "the norm's unit along the "},
               {"push_process.kick.direction.", "a kick's direction, component along the "},
               {"push_process.kick.scale.", "a kick's norm, its unit along the "}};
  for (const auto& k : kinds) {
    const std::string parent = k.parent;
    if (path.rfind(parent, 0) != 0) continue;
    const int i = state_index(path.substr(parent.size()));
    if (i >= 0) return std::string(k.what) + kStateCoordinates[static_cast<size_t>(i)].meaning;
  }
  return std::string();
}

}  // namespace

std::string field_description(const std::string& path) {
  for (const FieldLine& f : kLines)
    if (path == f.path) return f.line;
  return state_field_description(path);
}

std::vector<std::string> described_field_paths() {
  std::vector<std::string> out;
  for (const FieldLine& f : kLines) out.emplace_back(f.path);
  return out;
}

}  // namespace reinit
