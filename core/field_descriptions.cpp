// One line per scenario field (core/field_docs.h); a test checks that every field has one
// and that no line names a field that is gone.
#include <string>
#include <vector>

#include "core/field_docs.h"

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
    {"output.every", "keep every n-th RK4 step in the trajectory"},
};

}  // namespace

std::string field_description(const std::string& path) {
  for (const FieldLine& f : kLines)
    if (path == f.path) return f.line;
  return std::string();
}

std::vector<std::string> described_field_paths() {
  std::vector<std::string> out;
  for (const FieldLine& f : kLines) out.emplace_back(f.path);
  return out;
}

}  // namespace reinit
