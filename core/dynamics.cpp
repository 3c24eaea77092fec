#include "core/dynamics.h"

#include <cmath>

namespace reinit {

namespace {

struct Trig {
  double s3, c3, s4, c4, s5, c5, s6, c6;
};

inline Trig trig(const State& x) {
  Trig t;
  t.s3 = std::sin(x[ix::x3]);
  t.c3 = std::cos(x[ix::x3]);
  t.s4 = std::sin(x[ix::x4]);
  t.c4 = std::cos(x[ix::x4]);
  t.s5 = std::sin(x[ix::x5]);
  t.c5 = std::cos(x[ix::x5]);
  t.s6 = std::sin(x[ix::x6]);
  t.c6 = std::cos(x[ix::x6]);
  return t;
}

inline Ankle ankle_of(const BodyParams& b, const State& x, const Trig& t, Leg leg) {
  const double la = leg == kLeft ? b.l1 : b.l3, lb = leg == kLeft ? b.l2 : b.l4;
  const double sa = leg == kLeft ? t.s3 : t.s5, ca = leg == kLeft ? t.c3 : t.c5;
  const double sb = leg == kLeft ? t.s4 : t.s6, cb = leg == kLeft ? t.c4 : t.c6;
  const double wa = leg == kLeft ? x[ix::xd3] : x[ix::xd5];
  const double wb = leg == kLeft ? x[ix::xd4] : x[ix::xd6];
  return Ankle{x[ix::x1] + la * sa + lb * sb, x[ix::x2] - la * ca - lb * cb,
               x[ix::xd1] + la * ca * wa + lb * cb * wb, x[ix::xd2] + la * sa * wa + lb * sb * wb};
}

// spring-damper ground on one ankle (Appendix A); fx, fy are F_g1/F_g2 or F_g3/F_g4
inline void ground_force(const GroundParams& g, const Ankle& a, double clear, bool contact,
                         double anchor, double& fx, double& fy) {
  if (clear < 0.0) {
    // inside a stage with no anchor set yet, the current x is the anchor (no spring force)
    const double x0 = contact ? anchor : a.x;
    fx = -g.k_g * (a.x - x0) - g.b_g * a.xd;
    fy = -g.k_g * clear + g.b_g * relu(-a.yd);
  } else {
    fx = 0.0;
    fy = 0.0;
  }
}

// the stages of the generalized forces, in the order forces() runs them (MuJoCo style): the
// ground, the hip and knee limiters, the active (neural) torques, the passive torques, the
// posture controller, then the assembly into Q. Readings come precompiled in Model (no branch
// on a reading here).

struct Kinematics {
  double xd3, xd4, xd5, xd6;
  double s, sd;      // hip spread x3 - x5 and its rate
  double kl, kld;    // left knee flexion x3 - x4 and its rate
  double kr, krd;    // right knee flexion x5 - x6 and its rate
  double cl, cr;     // ankle clearances above the terrain [m]
};

// ground forces F_g1..F_g4 and the ankle clearances
inline void ground_stage(const Model& m, const Discrete& d, const State& x, const Trig& t, Kinematics& k,
                         Terms& out) {
  const ModelParams& p = m.params;
  const Ankle al = ankle_of(p.body, x, t, kLeft), ar = ankle_of(p.body, x, t, kRight);
  k.cl = al.y - terrain_height(p.ground, al.x);
  k.cr = ar.y - terrain_height(p.ground, ar.x);
  ground_force(p.ground, al, k.cl, d.contact[kLeft], d.anchor[kLeft], out.F_g[0], out.F_g[1]);
  ground_force(p.ground, ar, k.cr, d.contact[kRight], d.anchor[kRight], out.F_g[2], out.F_g[3]);
}

inline Kinematics joint_kinematics(const State& x) {
  Kinematics k{};
  k.xd3 = x[ix::xd3], k.xd4 = x[ix::xd4], k.xd5 = x[ix::xd5], k.xd6 = x[ix::xd6];
  k.s = x[ix::x3] - x[ix::x5], k.sd = k.xd3 - k.xd5;
  k.kl = x[ix::x3] - x[ix::x4], k.kld = k.xd3 - k.xd4;
  k.kr = x[ix::x5] - x[ix::x6], k.krd = k.xd5 - k.xd6;
  return k;
}

// hip spread and knee flexion limiters, gated by the hip flexor neurons 1 and 7; the signed
// gains carry the reading (restoring PD or the printed signs)
inline void limiter_stage(const Model& m, const State& x, const Kinematics& k, double lim[4]) {
  const JointParams& jp = m.params.joints;
  const double g_l = step(x[ix::u(0)]), g_r = step(x[ix::u(6)]);
  const double eh_l = k.s - jp.x_h, eh_r = -k.s - jp.x_h;
  const double ek_l = k.kl - jp.x_k, ek_r = k.kr - jp.x_k;
  lim[0] = g_l * step(eh_l) * (m.hip_limit_e * eh_l - jp.p_v1 * k.sd);
  lim[1] = g_r * step(eh_r) * (m.hip_limit_e * eh_r + jp.p_v1 * k.sd);
  lim[2] = g_l * step(ek_l) * (jp.p_e2 * ek_l + m.knee_limit_v * k.kld);
  lim[3] = g_r * step(ek_r) * (jp.p_e2 * ek_r + m.knee_limit_v * k.krd);
}

// active torques T_r1..T_r6: neuron outputs times gains, limiters included; the ankle's
// stance gain acts only with the foot below the terrain
inline void active_stage(const Model& m, const State& x, const Kinematics& k, const double lim[4], Terms& out) {
  const JointParams& jp = m.params.joints;
  auto fu = [&](int i) { return relu(x[ix::u(i)]); };
  out.T_r[0] = jp.p1 * fu(0) - jp.p2 * fu(1) + lim[0];
  out.T_r[1] = jp.p3 * fu(m.tr2_neuron) - jp.p4 * fu(3) + lim[2];
  out.T_r[2] = jp.p5 * fu(4) - jp.p6 * fu(5) * step(-k.cl);
  out.T_r[3] = jp.p1 * fu(6) - jp.p2 * fu(7) + lim[1];
  out.T_r[4] = jp.p3 * fu(8) - jp.p4 * fu(9) + lim[3];
  out.T_r[5] = jp.p5 * fu(10) - jp.p6 * fu(11) * step(-k.cr);
}

// passive torques T_rp1..T_rp4: the knee stop on hyperextension h = shank - thigh (stiffness
// and damping as the reading compiled them) and joint damping b
inline void passive_stage(const Model& m, const Kinematics& k, Terms& out) {
  const double b = m.params.joints.b;
  const double hl = -k.kl, hld = -k.kld, hr = -k.kr, hrd = -k.krd;
  const double Kl = m.knee_stop_k * relu(hl) + m.knee_stop_b * step(hl) * hld;
  const double Kr = m.knee_stop_k * relu(hr) + m.knee_stop_b * step(hr) * hrd;
  out.T_p[0] = Kl - b * (k.xd3 - k.xd5) - b * (k.xd3 - k.xd4);
  out.T_p[1] = -Kl - b * (k.xd4 - k.xd3) - b * k.xd4;
  out.T_p[2] = Kr - b * (k.xd5 - k.xd3) - b * (k.xd5 - k.xd6);
  out.T_p[3] = -Kr - b * (k.xd6 - k.xd5) - b * k.xd6;
}

// posture controller (eq 2.4) on the knees; positive T_bsp extends the knee. The antagonist
// acts in swing while the knee is straighter than phi_c (gated reading) or always
inline void posture_stage(const Model& m, const Discrete& d, const State& x, const Kinematics& k, Terms& out) {
  out.T_bsp[0] = out.T_bsp[1] = 0.0;
  const PostureParams& pp = m.params.posture;
  if (!pp.enabled) return;
  const double el = k.kl - d.phi_c, er = k.kr - d.phi_c;
  const double up1 = x[ix::up1], up2 = x[ix::up2];
  const double Tl = step(up1) * step(k.cl) * step(el) * (pp.p_b1 * el + m.posture_b2 * k.kld);
  const double Tr = step(up2) * step(k.cr) * step(er) * (pp.p_b1 * er + m.posture_b2 * k.krd);
  const double Al = pp.alpha * relu(up1) * std::fmax(step(k.cl) * step(-el), m.antagonist_always);
  const double Ar = pp.alpha * relu(up2) * std::fmax(step(k.cr) * step(-er), m.antagonist_always);
  out.T_bsp[0] = std::fmin(std::fmax(Tl - Al, -pp.delta), pp.delta);
  out.T_bsp[1] = std::fmin(std::fmax(Tr - Ar, -pp.delta), pp.delta);
}

// Q of Appendix A: velocity products, gravity, ground forces, the push and the joint torques
inline void assemble(const Model& m, const Discrete& d, const Trig& t, const Kinematics& k, const Terms& tm,
                     double* q) {
  const BodyParams& b = m.params.body;
  const double l1 = b.l1, l2 = b.l2, l3 = b.l3, l4 = b.l4;
  const double Fg1 = tm.F_g[0], Fg2 = tm.F_g[1], Fg3 = tm.F_g[2], Fg4 = tm.F_g[3];
  const double* T = tm.T_r;
  const double* P = tm.T_p;
  const double Tbl = tm.T_bsp[0], Tbr = tm.T_bsp[1];
  const double x3d2 = k.xd3 * k.xd3, x4d2 = k.xd4 * k.xd4, x5d2 = k.xd5 * k.xd5, x6d2 = k.xd6 * k.xd6;
  // sin(x4 - x3) = s4 c3 - c4 s3, sin(x6 - x5) = s6 c5 - c6 s5
  const double s43 = t.s4 * t.c3 - t.c4 * t.s3, s65 = t.s6 * t.c5 - t.c6 * t.s5;
  q[0] = m.A1 * t.s3 * x3d2 + m.A2 * t.s4 * x4d2 + m.A3 * t.s5 * x5d2 + m.A4 * t.s6 * x6d2 + Fg1 +
         Fg3 + d.push;
  q[1] = -m.A1 * t.c3 * x3d2 - m.A2 * t.c4 * x4d2 - m.A3 * t.c5 * x5d2 - m.A4 * t.c6 * x6d2 + Fg2 +
         Fg4 - m.M * b.g;
  q[2] = m.B34 * s43 * x4d2 + Fg1 * l1 * t.c3 + Fg2 * l1 * t.s3 - m.G3 * t.s3 + P[0] + T[0] - T[1] -
         T[3] - Tbl;
  q[3] = -m.B34 * s43 * x3d2 - m.G4 * t.s4 + Fg1 * l2 * t.c4 + Fg2 * l2 * t.s4 + P[1] + T[1] - T[2] +
         Tbl;
  q[4] = m.B56 * s65 * x6d2 - m.G5 * t.s5 + Fg3 * l3 * t.c5 + Fg4 * l3 * t.s5 + P[2] + T[3] - T[4] -
         T[0] - Tbr;
  q[5] = -m.B56 * s65 * x5d2 - m.G6 * t.s6 + Fg3 * l4 * t.c6 + Fg4 * l4 * t.s6 + P[3] + T[4] - T[5] +
         Tbr;
}

// all forces and torques of the body; fills q (generalized forces) and terms
inline void forces(const Model& m, const Discrete& d, const State& x, const Trig& t, double* q,
                   Terms& out) {
  Kinematics k = joint_kinematics(x);
  ground_stage(m, d, x, t, k, out);
  double lim[4];
  limiter_stage(m, x, k, lim);
  active_stage(m, x, k, lim, out);
  passive_stage(m, k, out);
  posture_stage(m, d, x, k, out);
  assemble(m, d, t, k, out, q);
}

// solve P a = q exploiting P = [M I2, B; B^T, blockdiag(D_l, D_r)]: eliminate the two 2x2 leg
// blocks analytically, then solve the 2x2 Schur complement for the hip accelerations
inline void solve_body(const Model& m, const Trig& t, const double* q, double* a) {
  const double c34 = t.c3 * t.c4 + t.s3 * t.s4, c56 = t.c5 * t.c6 + t.s5 * t.s6;
  // left leg block D_l = [P33, p34; p34, P44] and its coupling B_l = [A1 c3, A2 c4; A1 s3, A2 s4]
  const double p34 = m.B34 * c34, p56 = m.B56 * c56;
  const double il = 1.0 / (m.P33 * m.P44 - p34 * p34), ir = 1.0 / (m.P55 * m.P66 - p56 * p56);
  // columns of B^T for the left leg: row 3 = (A1 c3, A1 s3), row 4 = (A2 c4, A2 s4)
  const double b3x = m.A1 * t.c3, b3y = m.A1 * t.s3, b4x = m.A2 * t.c4, b4y = m.A2 * t.s4;
  const double b5x = m.A3 * t.c5, b5y = m.A3 * t.s5, b6x = m.A4 * t.c6, b6y = m.A4 * t.s6;
  // W = D^{-1} B^T (2x2 per leg), w = D^{-1} q_theta
  const double Wl3x = il * (m.P44 * b3x - p34 * b4x), Wl3y = il * (m.P44 * b3y - p34 * b4y);
  const double Wl4x = il * (m.P33 * b4x - p34 * b3x), Wl4y = il * (m.P33 * b4y - p34 * b3y);
  const double wl3 = il * (m.P44 * q[2] - p34 * q[3]), wl4 = il * (m.P33 * q[3] - p34 * q[2]);
  const double Wr5x = ir * (m.P66 * b5x - p56 * b6x), Wr5y = ir * (m.P66 * b5y - p56 * b6y);
  const double Wr6x = ir * (m.P55 * b6x - p56 * b5x), Wr6y = ir * (m.P55 * b6y - p56 * b5y);
  const double wr5 = ir * (m.P66 * q[4] - p56 * q[5]), wr6 = ir * (m.P55 * q[5] - p56 * q[4]);
  // Schur complement S = M I - B D^{-1} B^T and reduced right-hand side
  const double Sxx = m.M - (b3x * Wl3x + b4x * Wl4x + b5x * Wr5x + b6x * Wr6x);
  const double Sxy = -(b3x * Wl3y + b4x * Wl4y + b5x * Wr5y + b6x * Wr6y);
  const double Syy = m.M - (b3y * Wl3y + b4y * Wl4y + b5y * Wr5y + b6y * Wr6y);
  const double rx = q[0] - (b3x * wl3 + b4x * wl4 + b5x * wr5 + b6x * wr6);
  const double ry = q[1] - (b3y * wl3 + b4y * wl4 + b5y * wr5 + b6y * wr6);
  const double is = 1.0 / (Sxx * Syy - Sxy * Sxy);
  const double ax = is * (Syy * rx - Sxy * ry), ay = is * (Sxx * ry - Sxy * rx);
  a[0] = ax;
  a[1] = ay;
  a[2] = wl3 - (Wl3x * ax + Wl3y * ay);
  a[3] = wl4 - (Wl4x * ax + Wl4y * ay);
  a[4] = wr5 - (Wr5x * ax + Wr5y * ay);
  a[5] = wr6 - (Wr6x * ax + Wr6y * ay);
}

}  // namespace

Ankle ankle(const Model& m, const State& x, Leg leg) {
  return ankle_of(m.params.body, x, trig(x), leg);
}

double clearance(const Model& m, const State& x, Leg leg) {
  const Ankle a = ankle(m, x, leg);
  return a.y - terrain_height(m.params.ground, a.x);
}

void rhs(const Model& m, const Discrete& d, const State& x, State& dxdt, Terms* terms) {
  const Trig t = trig(x);
  double q[6], a[6];
  Terms local;
  Terms& tm = terms ? *terms : local;
  forces(m, d, x, t, q, tm);
  solve_body(m, t, q, a);
  for (int i = 0; i < 6; ++i) {
    dxdt[i] = x[6 + i];
    dxdt[6 + i] = a[i];
  }

  // neurons: tau ud = u - v - u^3/3 + sum_j w f(u_j) + u0 + E_i;  vd = r (u + a - b v)
  const NeuralParams& np = m.params.neural;
  const double u0 = x[ix::x2] - terrain_height(m.params.ground, x[ix::x1]) > np.Gamma ? np.gamma : 0.0;
  tm.u0 = u0;
  double in[kNeurons];
  for (int i = 0; i < kNeurons; ++i) in[i] = u0;
  if (np.feedback) {
    const double E = relu(-x[ix::x3]) - relu(-x[ix::x5]);
    in[0] += E;
    in[1] -= E;
    in[6] -= E;
    in[7] += E;
  }
  for (int c = 0; c < m.n_conn; ++c) {
    const Connection& k = m.conn[c];
    in[k.to] += k.w * relu(x[ix::u(k.from)]);
  }
  for (int i = 0; i < kNeurons; ++i) {
    const double u = x[ix::u(i)], v = x[ix::v(i)];
    dxdt[ix::u(i)] = m.inv_tau[i] * (u - v - u * u * u / 3.0 + in[i]);
    dxdt[ix::v(i)] = m.rate[i] * (u + np.a - np.b * v);
  }
}

Mat6 mass_matrix(const Model& m, const State& x) {
  const Trig t = trig(x);
  const double c34 = t.c3 * t.c4 + t.s3 * t.s4, c56 = t.c5 * t.c6 + t.s5 * t.s6;
  Mat6 P = Mat6::Zero();
  P(0, 0) = P(1, 1) = m.M;
  P(0, 2) = P(2, 0) = m.A1 * t.c3;
  P(0, 3) = P(3, 0) = m.A2 * t.c4;
  P(0, 4) = P(4, 0) = m.A3 * t.c5;
  P(0, 5) = P(5, 0) = m.A4 * t.c6;
  P(1, 2) = P(2, 1) = m.A1 * t.s3;
  P(1, 3) = P(3, 1) = m.A2 * t.s4;
  P(1, 4) = P(4, 1) = m.A3 * t.s5;
  P(1, 5) = P(5, 1) = m.A4 * t.s6;
  P(2, 2) = m.P33;
  P(3, 3) = m.P44;
  P(4, 4) = m.P55;
  P(5, 5) = m.P66;
  P(2, 3) = P(3, 2) = m.B34 * c34;
  P(4, 5) = P(5, 4) = m.B56 * c56;
  return P;
}

Vec6 generalized_forces(const Model& m, const Discrete& d, const State& x, Terms* terms) {
  const Trig t = trig(x);
  Terms local;
  double q[6];
  forces(m, d, x, t, q, terms ? *terms : local);
  return Eigen::Map<Vec6>(q);
}

double kinetic_energy(const Model& m, const State& x) {
  const Vec6 qd = x.segment<6>(6);
  return 0.5 * qd.dot(mass_matrix(m, x) * qd);
}

double potential_energy(const Model& m, const State& x) {
  return m.params.body.g * m.M * x[ix::x2] - m.G3 * std::cos(x[ix::x3]) -
         m.G4 * std::cos(x[ix::x4]) - m.G5 * std::cos(x[ix::x5]) - m.G6 * std::cos(x[ix::x6]);
}

}  // namespace reinit
