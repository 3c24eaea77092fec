#include "core/model/model.h"

#include "core/io/error.h"

namespace reinit {

std::vector<Weight> paper_weights() {
  // Appendix B.2 as printed: w_ab is the weight from neuron a to neuron b
  return {
      {"1", "5", -1.0},   {"2", "6", -1.0},   {"2", "4", -1.0},   {"4", "3", -1.0},
      {"5", "6", -1.0},   {"6", "5", -1.0},   {"1", "7", -1.0},   {"7", "1", -1.0},
      {"7", "12", -1.0},  {"8", "12", -1.0},  {"8", "10", -1.0},  {"10", "9", -1.0},
      {"11", "12", -1.0}, {"12", "11", -1.0}, {"2", "8", -1.0},   {"8", "2", -1.0},
      {"4", "p1", -1.0},  {"10", "p2", -1.0}, {"1", "2", -2.0},   {"2", "1", -2.0},
      {"7", "8", -2.0},   {"8", "7", -2.0},   {"1", "3", 1.0},    {"2", "3", 1.0},
      {"7", "9", 1.0},    {"8", "9", 1.0},
  };
}

int neuron_index(const std::string& name) {
  if (name == "p1") return 12;
  if (name == "p2") return 13;
  if (name.empty() || name.size() > 2) return -1;
  for (char c : name)
    if (c < '0' || c > '9') return -1;
  int k = std::stoi(name);
  return (k >= 1 && k <= 12) ? k - 1 : -1;
}

namespace {

// the torque readings as numbers (the mass-matrix, neuron and weight readings are compiled
// where those constants are made)
void compile_readings(const ModelParams& p, Model& m) {
  const Readings& rd = p.readings;
  const JointParams& jp = p.joints;
  m.tr2_neuron = rd.t_r2_neuron == Tr2Neuron::u2 ? 1 : 2;
  const bool restoring = rd.limiter_signs == LimiterSigns::restoring;
  m.hip_limit_e = restoring ? -jp.p_e1 : jp.p_e1;
  m.knee_limit_v = restoring ? jp.p_v2 : -jp.p_v2;
  const bool damped = rd.passive_knee == PassiveKnee::damped;
  m.knee_stop_k = damped ? jp.k_r : jp.k_r - jp.b_r;
  m.knee_stop_b = damped ? jp.b_r : 0.0;
  m.posture_b2 = rd.posture_damping == PostureDamping::damping ? p.posture.p_b2 : -p.posture.p_b2;
  m.antagonist_always = rd.antagonist == Antagonist::always ? 1.0 : 0.0;
}

}  // namespace

Model make_model(const ModelParams& p) {
  Model m;
  m.params = p;
  const BodyParams& b = p.body;
  m.M = b.m1 + b.m2 + b.m3 + b.m4 + b.m5;
  m.A1 = (0.5 * b.m2 + b.m3) * b.l1;
  m.A2 = 0.5 * b.m3 * b.l2;
  m.A3 = (0.5 * b.m4 + b.m5) * b.l3;
  m.A4 = 0.5 * b.m5 * b.l4;
  m.B34 = 0.5 * b.m3 * b.l1 * b.l2;
  m.B56 = 0.5 * b.m5 * b.l3 * b.l4;
  // rod inertia about its centre (m l^2/12) or, as printed, about its end (m l^2/3)
  const double k = p.readings.inertia == Inertia::centre ? 1.0 / 12.0 : 1.0 / 3.0;
  const double I1 = k * b.m2 * b.l1 * b.l1, I2 = k * b.m3 * b.l2 * b.l2;
  const double I3 = k * b.m4 * b.l3 * b.l3, I4 = k * b.m5 * b.l4 * b.l4;
  m.P33 = 0.25 * b.m2 * b.l1 * b.l1 + b.m3 * b.l1 * b.l1 + I1;
  m.P44 = I2 + 0.25 * b.m3 * b.l2 * b.l2;
  m.P55 = (0.25 * b.m4 + b.m5) * b.l3 * b.l3 + I3;
  m.P66 = 0.25 * b.m5 * b.l4 * b.l4 + I4;
  m.G3 = b.g * m.A1;
  m.G4 = b.g * m.A2;
  m.G5 = b.g * m.A3;
  m.G6 = b.g * m.A4;

  const NeuralParams& n = p.neural;
  const double s = n.time_scale;
  for (int i = 0; i < kNeurons; ++i) {
    const bool kp = (i == 3 || i == 9 || i == 12 || i == 13);
    const double tau = (kp ? n.tau_kp : n.tau) * s;
    const double r = kp ? n.r_kp : n.r;
    m.inv_tau[i] = 1.0 / tau;
    // rate reading: vd = (r/s)(...); time-constant reading: (s tau') vd = (...)
    m.rate[i] = p.readings.bvp_slow == BvpSlow::rate ? r / s : 1.0 / (r * s);
  }

  m.n_conn = 0;
  for (size_t w = 0; w < n.weights.size(); ++w) {
    const Weight& wt = n.weights[w];
    const std::string path = "model.neural.weights[" + std::to_string(w) + "]";
    int a = neuron_index(wt.from), c = neuron_index(wt.to);
    if (a < 0) throw ConfigError(path + ".from", "unknown neuron '" + wt.from + "' (use 1..12, p1, p2)");
    if (c < 0) throw ConfigError(path + ".to", "unknown neuron '" + wt.to + "' (use 1..12, p1, p2)");
    if (a == 6 && c == 11 && p.readings.w_7_12 == W712::w_7_11) c = 10;  // w_{7,12} read as w_{7,11}
    const bool posture = a >= 12 || c >= 12;
    // eq 2.3 states the posture input explicitly (p1 receives w_{4,p1} f(u4)); the direction
    // reading applies to the CPG-to-CPG table of eq 2.1
    if (!posture && p.readings.weight_direction == WeightDirection::to_from) std::swap(a, c);
    if (m.n_conn >= Model::kMaxConnections)
      throw ConfigError("model.neural.weights", "more than " + std::to_string(Model::kMaxConnections) + " connections");
    m.conn[m.n_conn++] = Connection{a, c, wt.w};
  }
  compile_readings(p, m);
  return m;
}

}  // namespace reinit
