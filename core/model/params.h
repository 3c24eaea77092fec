// Model parameters of the Ohgane & Ei walker (Appendix B) and the named readings of the
// printed equations (docs/model.md). Plain structs with defaults; one field list per struct
// (visit_fields) serves JSON input, JSON output and sweep paths alike.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/io/range.h"

namespace reinit {

constexpr double kPi = 3.14159265358979323846;

// plausibility bounds: wide enough for any study of this body, narrow enough that a typo
// (1e300 for 1e3) is refused by name instead of surfacing as NaN steps later
inline constexpr Range kMass{0.0, 1e4, true, false};     // [kg]
inline constexpr Range kLength{1e-3, 10.0};              // [m]
inline constexpr Range kGain{0.0, 1e9};                  // stiffness, damping, torque gains
inline constexpr Range kTime{1e-6, 100.0};               // neural time constants [s]
inline constexpr Range kRate{0.0, 1e6, true, false};     // [1/s]
inline constexpr Range kCoefficient{-1e6, 1e6};          // dimensionless model coefficients

// ---- readings: each choice between the printed equations and the reading that walks ----

// inertia of each rod: about its centre (m l^2/12, default) or about its end as printed (m l^2/3)
enum class Inertia { centre, end };
// BVP slow variable: vd = r (u + a - b v) with r the printed 10/3 as a rate (default), or
// tau' vd = (u + a - b v) with tau' = 10/3 a time constant, as printed
enum class BvpSlow { rate, time_constant };
// w_ab: from a to b, so neuron b receives w_ab f(u_a) (default), or into a from b (eq 2.1 literal)
enum class WeightDirection { from_to, to_from };
// passive knee stop: k_r f(h) + b_r g(h) hd (default), or k_r f(h) - b_r f(h) as printed
enum class PassiveKnee { damped, printed };
// hip/knee limiters: restoring PD (default) or the printed signs
enum class LimiterSigns { restoring, printed };
// posture antagonist alpha f(u_p): only in swing while the knee is straighter than phi_c
// (default), or always on as printed in eq 2.4
enum class Antagonist { gated, always };
// posture PD damping term: +p_b2 kd (damping, default) or -p_b2 kd as printed
enum class PostureDamping { damping, printed };
// neuron driving the knee flexor torque T_r2: u3 (default, symmetric with T_r5) or u2 as printed
enum class Tr2Neuron { u3, u2 };
// the printed weight w_{7,12}: read as w_{7,11} (default, left/right symmetry) or as printed
enum class W712 { w_7_11, printed };

struct Readings {
  Inertia inertia = Inertia::centre;
  BvpSlow bvp_slow = BvpSlow::rate;
  WeightDirection weight_direction = WeightDirection::from_to;
  PassiveKnee passive_knee = PassiveKnee::damped;
  LimiterSigns limiter_signs = LimiterSigns::restoring;
  Antagonist antagonist = Antagonist::gated;
  PostureDamping posture_damping = PostureDamping::damping;
  Tr2Neuron t_r2_neuron = Tr2Neuron::u3;
  W712 w_7_12 = W712::w_7_11;
};

struct BodyParams {
  double m1 = 48.0;  // hip point mass [kg]
  double m2 = 7.0;   // left thigh mass [kg]
  double m3 = 4.0;   // left shank mass [kg]
  double m4 = 7.0;   // right thigh mass [kg]
  double m5 = 4.0;   // right shank mass [kg]
  double l1 = 0.4;   // left thigh length [m]
  double l2 = 0.5;   // left shank length [m]
  double l3 = 0.4;   // right thigh length [m]
  double l4 = 0.5;   // right shank length [m]
  double g = 9.8;    // gravity [m/s^2]
};

enum class TerrainKind { flat, slope };
struct GroundParams {
  double k_g = 30000.0;  // ground stiffness [N/m]
  double b_g = 3000.0;   // ground damping [N s/m]
  TerrainKind terrain = TerrainKind::flat;
  double slope = 0.0;    // terrain y_g(x) = slope * x for terrain "slope" [m/m]
};

struct JointParams {
  double k_r = 2000.0;  // passive knee-stop stiffness [N m/rad]
  double b_r = 200.0;   // passive knee-stop damping [N m s/rad]
  double b = 1.0;       // joint viscous damping [N m s/rad]
  double p1 = 19.0;     // hip flexor gain [N m]
  double p2 = 19.0;     // hip extensor gain [N m]
  double p3 = 24.5;     // knee flexor gain [N m]
  double p4 = 19.0;     // knee extensor gain [N m]
  double p5 = 18.0;     // ankle gain (neuron 5/11) [N m]
  double p6 = 5.0;      // ankle gain in stance (neuron 6/12) [N m]
  double p_e1 = 300.0;  // hip limiter stiffness [N m/rad]
  double p_v1 = 30.0;   // hip limiter damping [N m s/rad]
  double p_e2 = 400.0;  // knee limiter stiffness [N m/rad]
  double p_v2 = 40.0;   // knee limiter damping [N m s/rad]
  double x_h = 0.11 * kPi;  // hip spread limit [rad]
  double x_k = 0.3 * kPi;   // knee flexion limit [rad]
};

struct PostureParams {
  double p_b1 = 400.0;         // posture PD stiffness [N m/rad]
  double p_b2 = 40.0;          // posture PD damping [N m s/rad]
  double alpha = 50.0;         // antagonist gain [N m]
  double delta = 90.0;         // torque clip [N m]
  double phi_c_normal = -0.1;  // knee target of unscheduled steps [rad]
  bool enabled = true;         // posture controller torque on/off
};

// one CPG connection; neuron names "1".."12", "p1", "p2"
struct Weight {
  std::string from, to;
  double w = 0.0;  // connection weight [1]
};

std::vector<Weight> paper_weights();  // Appendix B.2, verbatim (w_{7,12} as printed)

struct NeuralParams {
  double tau = 1.0 / 30.0;     // membrane time constant of neurons other than 4, 10, p1, p2 [s]
  double tau_kp = 1.0 / 50.0;  // membrane time constant of neurons 4, 10, p1, p2 [s]
  double r = 10.0 / 3.0;       // slow variable: rate [1/s] (bvp_slow=rate) or tau' [s] (time_constant)
  double r_kp = 20.0 / 3.0;    // the same for neurons 4, 10, p1, p2 [1/s] or [s]
  double time_scale = 1.25;    // slows all neural dynamics: tau -> s tau, r -> r/s [1]
  double gamma = 0.3;          // tonic input u0 while x2 > Gamma [1]
  double Gamma = 0.1;          // hip height below which u0 = 0 [m]
  double a = 0.7;              // BVP constant a [1]
  double b = 0.8;              // BVP constant b [1]
  bool feedback = true;        // sensory feedback E_i on/off
  std::vector<Weight> weights = paper_weights();
};

template <class V> void visit_fields(Weight& w, V& v) {
  v.text("from", w.from);
  v.text("to", w.to);
  v.num("w", w.w, "1", kAny);
}

struct FallParams {
  double hip_height = 0.5;  // fall when x2 drops below [m]
  double max_speed = 50.0;  // runaway when |xd1| or |xd2| exceeds [m/s]
  double max_rate = 500.0;  // runaway when any |xd3..xd6| exceeds [rad/s]
};

struct ModelParams {
  BodyParams body;
  GroundParams ground;
  JointParams joints;
  PostureParams posture;
  NeuralParams neural;
  FallParams fall;
  Readings readings;
};

// ---- one field list per struct; V supplies num(), integer(), flag(), text(), choice(),
// object(), list() and numbers() ----

template <class V> void visit_fields(BodyParams& p, V& v) {
  v.num("m1", p.m1, "kg", kMass);
  v.num("m2", p.m2, "kg", kMass);
  v.num("m3", p.m3, "kg", kMass);
  v.num("m4", p.m4, "kg", kMass);
  v.num("m5", p.m5, "kg", kMass);
  v.num("l1", p.l1, "m", kLength);
  v.num("l2", p.l2, "m", kLength);
  v.num("l3", p.l3, "m", kLength);
  v.num("l4", p.l4, "m", kLength);
  v.num("g", p.g, "m/s^2", Range{0.0, 100.0});
}

template <class V> void visit_fields(GroundParams& p, V& v) {
  v.num("k_g", p.k_g, "N/m", kGain);
  v.num("b_g", p.b_g, "N s/m", kGain);
  v.choice("terrain", p.terrain,
           {{"flat", TerrainKind::flat}, {"slope", TerrainKind::slope}});
  v.num("slope", p.slope, "m/m", Range{-0.5, 0.5});
}

template <class V> void visit_fields(JointParams& p, V& v) {
  v.num("k_r", p.k_r, "N m/rad", kGain);
  v.num("b_r", p.b_r, "N m s/rad", kGain);
  v.num("b", p.b, "N m s/rad", kGain);
  v.num("p1", p.p1, "N m", kGain);
  v.num("p2", p.p2, "N m", kGain);
  v.num("p3", p.p3, "N m", kGain);
  v.num("p4", p.p4, "N m", kGain);
  v.num("p5", p.p5, "N m", kGain);
  v.num("p6", p.p6, "N m", kGain);
  v.num("p_e1", p.p_e1, "N m/rad", kGain);
  v.num("p_v1", p.p_v1, "N m s/rad", kGain);
  v.num("p_e2", p.p_e2, "N m/rad", kGain);
  v.num("p_v2", p.p_v2, "N m s/rad", kGain);
  v.num("x_h", p.x_h, "rad", Range{0.0, kPi});
  v.num("x_k", p.x_k, "rad", Range{0.0, kPi});
}

template <class V> void visit_fields(PostureParams& p, V& v) {
  v.num("p_b1", p.p_b1, "N m/rad", kGain);
  v.num("p_b2", p.p_b2, "N m s/rad", kGain);
  v.num("alpha", p.alpha, "N m", kGain);
  v.num("delta", p.delta, "N m", kGain);
  v.num("phi_c_normal", p.phi_c_normal, "rad", Range{-kPi / 2, kPi / 2});
  v.flag("enabled", p.enabled);
}

template <class V> void visit_fields(NeuralParams& p, V& v) {
  v.num("tau", p.tau, "s", kTime);
  v.num("tau_kp", p.tau_kp, "s", kTime);
  v.num("r", p.r, "1/s", kRate);
  v.num("r_kp", p.r_kp, "1/s", kRate);
  v.num("time_scale", p.time_scale, "1", Range{0.0, 100.0, true, false});
  v.num("gamma", p.gamma, "1", kCoefficient);
  v.num("Gamma", p.Gamma, "m", kCoefficient);
  v.num("a", p.a, "1", kCoefficient);
  v.num("b", p.b, "1", kCoefficient);
  v.flag("feedback", p.feedback);
  v.list("weights", p.weights);
}

template <class V> void visit_fields(FallParams& p, V& v) {
  v.num("hip_height", p.hip_height, "m", Range{-10.0, 10.0});
  v.num("max_speed", p.max_speed, "m/s", Range{0.0, 1e6, true, false});
  v.num("max_rate", p.max_rate, "rad/s", Range{0.0, 1e8, true, false});
}

template <class V> void visit_fields(Readings& r, V& v) {
  v.choice("inertia", r.inertia, {{"centre", Inertia::centre}, {"end", Inertia::end}});
  v.choice("bvp_slow", r.bvp_slow,
           {{"rate", BvpSlow::rate}, {"time_constant", BvpSlow::time_constant}});
  v.choice("weight_direction", r.weight_direction,
           {{"from_to", WeightDirection::from_to}, {"to_from", WeightDirection::to_from}});
  v.choice("passive_knee", r.passive_knee,
           {{"damped", PassiveKnee::damped}, {"printed", PassiveKnee::printed}});
  v.choice("limiter_signs", r.limiter_signs,
           {{"restoring", LimiterSigns::restoring}, {"printed", LimiterSigns::printed}});
  v.choice("antagonist", r.antagonist,
           {{"gated", Antagonist::gated}, {"always", Antagonist::always}});
  v.choice("posture_damping", r.posture_damping,
           {{"damping", PostureDamping::damping}, {"printed", PostureDamping::printed}});
  v.choice("t_r2_neuron", r.t_r2_neuron, {{"u3", Tr2Neuron::u3}, {"u2", Tr2Neuron::u2}});
  v.choice("w_7_12", r.w_7_12, {{"w_7_11", W712::w_7_11}, {"printed", W712::printed}});
}

template <class V> void visit_fields(ModelParams& p, V& v) {
  v.object("body", p.body);
  v.object("ground", p.ground);
  v.object("joints", p.joints);
  v.object("posture", p.posture);
  v.object("neural", p.neural);
  v.object("fall", p.fall);
  v.object("readings", p.readings);
}

// the paper's printed initial condition differs; this is the start that walks (docs/model.md)
struct StartParams {
  double x3 = 0.2;    // left thigh angle [rad]
  double x4 = 0.2;    // left shank angle [rad]
  double x5 = -0.2;   // right thigh angle [rad]
  double x6 = -0.2;   // right shank angle [rad]
  double xd1 = 1.0;   // initial forward hip speed [m/s]
  double contact_tolerance = 1e-9;  // a foot this close to the ground starts in contact [m]
};

template <class V> void visit_fields(StartParams& p, V& v) {
  v.num("x3", p.x3, "rad", Range{-kPi / 2, kPi / 2});
  v.num("x4", p.x4, "rad", Range{-kPi / 2, kPi / 2});
  v.num("x5", p.x5, "rad", Range{-kPi / 2, kPi / 2});
  v.num("x6", p.x6, "rad", Range{-kPi / 2, kPi / 2});
  v.num("xd1", p.xd1, "m/s", Range{-10.0, 10.0});
  v.num("contact_tolerance", p.contact_tolerance, "m", Range{0.0, 1e-3});
}

}  // namespace reinit
