#include "core/stability/gait_stability.h"

#include <cmath>

namespace reinit {

SectionMap located_section_map(const Model& m, const SectionCoords& c, double dt) {
  const double phi_c = m.params.posture.phi_c_normal;
  return [&m, c, dt, phi_c](const Eigen::VectorXd& y, Eigen::VectorXd& next, Eigen::VectorXd& out) {
    State x;
    Discrete d;
    c.expand(m, y, 0.0, phi_c, x, d);
    const Stride s = located_stride(m, x, d, dt);
    if (!s.ok || s.disc.contact[kRight] != c.right_contact) return false;
    next = c.reduce(s.x, s.disc);
    out.resize(2);
    out[0] = s.period;
    out[1] = (s.x[ix::x1] - x[ix::x1]) / s.period;
    return true;
  };
}

namespace {

// the located fixed point's stride: period, speed, events, full section state
void describe_fixed_point(const Model& m, const SectionCoords& c, const Snapshot& s, GaitStability& g) {
  State x;
  Discrete d;
  c.expand(m, g.fixed.y, s.section[ix::x1], m.params.posture.phi_c_normal, x, d);
  g.section = x;
  const Stride st = located_stride(m, x, d, g.dt);
  g.period = st.period;
  g.speed = (st.x[ix::x1] - x[ix::x1]) / st.period;
  g.events_per_stride = st.events;
  for (int k = 0; k < sw::count; ++k)
    if (st.crossings[static_cast<size_t>(k)] > g.busiest_crossings) g.busiest_switch = k, g.busiest_crossings = st.crossings[static_cast<size_t>(k)];
  g.distance_to_snapshot = section_distance(m.params.ground, x, s.section);
}

}  // namespace

OrbitNewton newton_from_orbit(const SectionMap& f, const Eigen::VectorXd& y0, const StabilitySettings& set) {
  OrbitNewton o;
  std::vector<Eigen::VectorXd> visited;
  Eigen::VectorXd y = y0, next, out, mean = Eigen::VectorXd::Zero(y0.size());
  for (int n = 0; n < set.mean_strides && f(y, next, out); ++n) y = next, mean += next, visited.push_back(next);
  if (visited.empty()) return o;
  o.tried = true;
  o.fixed = newton_fixed_point(f, mean / static_cast<double>(visited.size()), set.newton_h, set.newton_tol, 20);
  o.start = "mean of the located sections";
  for (size_t k = 0; k < visited.size() && !o.fixed.converged; ++k) {
    FixedPoint fp = newton_fixed_point(f, visited[k], set.newton_h, set.newton_tol, 20);
    if (fp.converged) o.fixed = std::move(fp), o.start = "located section " + std::to_string(k + 1);
  }
  return o;
}

GaitStability gait_stability(const Model& m, const Snapshot& s, double dt, const StabilitySettings& set) {
  GaitStability g;
  g.dt = dt;
  SectionCoords c;
  c.right_contact = s.disc.contact[kRight];
  const SectionMap f = located_section_map(m, c, dt);
  const Eigen::VectorXd y0 = c.reduce(s.section, s.disc);
  Eigen::VectorXd next, out;
  if (f(y0, next, out)) g.start_residual = (next - y0).cwiseAbs().maxCoeff();
  g.fixed = newton_fixed_point(f, y0, set.newton_h, set.newton_tol);
  if (!g.fixed.converged) {
    OrbitNewton o = newton_from_orbit(f, y0, set);
    if (o.tried) g.fixed = std::move(o.fixed), g.newton_start = std::move(o.start);
  }
  if (!g.fixed.converged) {
    g.failure = "no fixed point of the located stride map: " + g.fixed.failure;
    return g;
  }
  describe_fixed_point(m, c, s, g);
  g.floquet = floquet_at(f, g.fixed.y, set.fd);
  if (!g.floquet.ok) {
    g.failure = g.floquet.failure;
    return g;
  }
  const Eigen::VectorXd b = push_impulse_direction(m, c, g.section);
  g.gsn = gait_sensitivity_norm(g.floquet.lin.A, g.floquet.lin.C, b, &g.gsn_parts);
  g.ok = true;
  return g;
}

namespace {

Json num_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

Json gait_stability_to_json(const GaitStability& g) {
  Json j{{"ok", g.ok}};
  if (!g.failure.empty()) j["failure"] = g.failure;
  j["dt"] = g.dt;
  j["start_residual"] = num_or_null(g.start_residual);
  j["fixed_point"] = {{"converged", g.fixed.converged}, {"residual", num_or_null(g.fixed.residual)},
                      {"newton_iterations", g.fixed.iterations},
                      {"newton_start", g.newton_start}};
  if (!g.fixed.converged) return j;
  j["period"] = g.period;
  j["speed"] = g.speed;
  j["distance_to_snapshot"] = g.distance_to_snapshot;
  j["events_per_stride"] = g.events_per_stride;
  j["busiest_switch"] = {{"index", g.busiest_switch}, {"crossings", g.busiest_crossings}};
  const Floquet& f = g.floquet;
  Json steps = Json::array();
  for (size_t i = 0; i < f.steps_tried.size(); ++i) steps.push_back({{"h", f.steps_tried[i]}, {"dominant_modulus", f.dominant_tried[i]}});
  j["fd"] = {{"h", num_or_null(f.h)}, {"agreement", num_or_null(f.agreement)}, {"steps", steps}};
  if (!f.ok) return j;
  Json mu = Json::array();
  for (const auto& z : f.multipliers) mu.push_back({{"re", z.real()}, {"im", z.imag()}, {"modulus", std::abs(z)}});
  j["dominant"] = mu[0];
  j["dominant_modulus"] = f.dominant_modulus();
  j["stable"] = f.dominant_modulus() < 1.0;
  j["multipliers"] = mu;
  j["gait_sensitivity_norm"] = {{"norm", num_or_null(g.gsn)},
                                {"stride_time_s_per_Ns", g.gsn_parts.size() > 0 ? num_or_null(g.gsn_parts[0]) : Json(nullptr)},
                                {"speed_m_s_per_Ns", g.gsn_parts.size() > 1 ? num_or_null(g.gsn_parts[1]) : Json(nullptr)},
                                {"disturbance", "backward impulse on the hip at the left BSP, 1 N s"}};
  return j;
}

}  // namespace reinit
