// The stages of core/dynamics.cpp transcribed with each switch read from a mode bit; the
// arithmetic is the same expression for expression, so that with the state's own bits the
// result is rhs()'s to the last bit (tested). A change to dynamics.cpp must be made here too:
// the test fails until it is.
#include "core/switched_rhs.h"

#include <cmath>

#include "core/sleef_decl.h"

namespace reinit {

namespace {

inline double g_m(Modes md, int k) { return on(md, k) ? 1.0 : 0.0; }          // g(z)
inline double f_m(Modes md, int k, double z) { return on(md, k) ? z : 0.0; }  // f(z) = max(0, z)

struct Geo {
  double s3, c3, s4, c4, s5, c5, s6, c6;
  Ankle al, ar;
  double cl, cr;  // clearances [m]
  double xd3, xd4, xd5, xd6, s, sd, kl, kld, kr, krd;
};

Ankle ankle_at(const BodyParams& b, const State& x, double sa, double ca, double sb, double cb, Leg leg) {
  const double la = leg == kLeft ? b.l1 : b.l3, lb = leg == kLeft ? b.l2 : b.l4;
  const double wa = leg == kLeft ? x[ix::xd3] : x[ix::xd5];
  const double wb = leg == kLeft ? x[ix::xd4] : x[ix::xd6];
  return Ankle{x[ix::x1] + la * sa + lb * sb, x[ix::x2] - la * ca - lb * cb,
               x[ix::xd1] + la * ca * wa + lb * cb * wb, x[ix::xd2] + la * sa * wa + lb * sb * wb};
}

Geo geometry(const Model& m, const State& x) {
  Geo g;
  // the lanes' sin/cos (SLEEF, core/sleef_decl.h), as rhs() computes them
  sincos1(x[ix::x3], g.s3, g.c3);
  sincos1(x[ix::x4], g.s4, g.c4);
  sincos1(x[ix::x5], g.s5, g.c5);
  sincos1(x[ix::x6], g.s6, g.c6);
  const ModelParams& p = m.params;
  g.al = ankle_at(p.body, x, g.s3, g.c3, g.s4, g.c4, kLeft);
  g.ar = ankle_at(p.body, x, g.s5, g.c5, g.s6, g.c6, kRight);
  g.cl = g.al.y - terrain_height(p.ground, g.al.x);
  g.cr = g.ar.y - terrain_height(p.ground, g.ar.x);
  g.xd3 = x[ix::xd3], g.xd4 = x[ix::xd4], g.xd5 = x[ix::xd5], g.xd6 = x[ix::xd6];
  g.s = x[ix::x3] - x[ix::x5], g.sd = g.xd3 - g.xd5;
  g.kl = x[ix::x3] - x[ix::x4], g.kld = g.xd3 - g.xd4;
  g.kr = x[ix::x5] - x[ix::x6], g.krd = g.xd5 - g.xd6;
  return g;
}

void ground(const GroundParams& gp, const Ankle& a, double clear, bool contact, double anchor, Modes md, Leg leg,
            double& fx, double& fy) {
  if (on(md, sw::below + leg)) {
    const double x0 = contact ? anchor : a.x;
    fx = -gp.k_g * (a.x - x0) - gp.b_g * a.xd;
    fy = -gp.k_g * clear + gp.b_g * f_m(md, sw::foot_down + leg, -a.yd);
  } else {
    fx = 0.0;
    fy = 0.0;
  }
}

// the posture torque before its clip (T - A of eq 2.4), left or right
double posture_raw(const Model& m, const Discrete& d, const Geo& g, Modes md, const State& x, Leg leg) {
  const PostureParams& pp = m.params.posture;
  const int nu = leg == kLeft ? 12 : 13;
  const double k = leg == kLeft ? g.kl : g.kr, kd = leg == kLeft ? g.kld : g.krd;
  const double e = k - d.phi_c;
  const double up = x[ix::u(nu)];
  const double gc = on(md, sw::below + leg) ? 0.0 : 1.0;      // g(clearance)
  const double ge = g_m(md, sw::posture_err + leg), gne = 1.0 - ge;  // g(e), g(-e)
  const double T = g_m(md, sw::neuron + nu) * gc * ge * (pp.p_b1 * e + m.posture_b2 * kd);
  const double A = pp.alpha * f_m(md, sw::neuron + nu, up) * std::fmax(gc * gne, m.antagonist_always);
  return T - A;
}

double clipped(const Model& m, Modes md, double v, Leg leg) {
  const double delta = m.params.posture.delta;
  if (on(md, sw::clip_high + leg)) return delta;
  if (on(md, sw::clip_low + leg)) return -delta;
  return v;
}

void torques(const Model& m, const Discrete& d, const Geo& g, Modes md, const State& x, Terms& out) {
  const JointParams& jp = m.params.joints;
  const double eh_l = g.s - jp.x_h, eh_r = -g.s - jp.x_h, ek_l = g.kl - jp.x_k, ek_r = g.kr - jp.x_k;
  const double g_l = g_m(md, sw::neuron + 0), g_r = g_m(md, sw::neuron + 6);
  const double lim0 = g_l * g_m(md, sw::hip_limit) * (m.hip_limit_e * eh_l - jp.p_v1 * g.sd);
  const double lim1 = g_r * g_m(md, sw::hip_limit + 1) * (m.hip_limit_e * eh_r + jp.p_v1 * g.sd);
  const double lim2 = g_l * g_m(md, sw::knee_limit) * (jp.p_e2 * ek_l + m.knee_limit_v * g.kld);
  const double lim3 = g_r * g_m(md, sw::knee_limit + 1) * (jp.p_e2 * ek_r + m.knee_limit_v * g.krd);
  auto fu = [&](int i) { return f_m(md, sw::neuron + i, x[ix::u(i)]); };
  out.T_r[0] = jp.p1 * fu(0) - jp.p2 * fu(1) + lim0;
  out.T_r[1] = jp.p3 * fu(m.tr2_neuron) - jp.p4 * fu(3) + lim2;
  out.T_r[2] = jp.p5 * fu(4) - jp.p6 * fu(5) * g_m(md, sw::below);
  out.T_r[3] = jp.p1 * fu(6) - jp.p2 * fu(7) + lim1;
  out.T_r[4] = jp.p3 * fu(8) - jp.p4 * fu(9) + lim3;
  out.T_r[5] = jp.p5 * fu(10) - jp.p6 * fu(11) * g_m(md, sw::below + 1);
  const double b = jp.b;
  const double hl = -g.kl, hld = -g.kld, hr = -g.kr, hrd = -g.krd;
  const double Kl = m.knee_stop_k * f_m(md, sw::knee_stop, hl) + m.knee_stop_b * g_m(md, sw::knee_stop) * hld;
  const double Kr = m.knee_stop_k * f_m(md, sw::knee_stop + 1, hr) + m.knee_stop_b * g_m(md, sw::knee_stop + 1) * hrd;
  out.T_p[0] = Kl - b * (g.xd3 - g.xd5) - b * (g.xd3 - g.xd4);
  out.T_p[1] = -Kl - b * (g.xd4 - g.xd3) - b * g.xd4;
  out.T_p[2] = Kr - b * (g.xd5 - g.xd3) - b * (g.xd5 - g.xd6);
  out.T_p[3] = -Kr - b * (g.xd6 - g.xd5) - b * g.xd6;
  out.T_bsp[0] = out.T_bsp[1] = 0.0;
  if (!m.params.posture.enabled) return;
  out.T_bsp[0] = clipped(m, md, posture_raw(m, d, g, md, x, kLeft), kLeft);
  out.T_bsp[1] = clipped(m, md, posture_raw(m, d, g, md, x, kRight), kRight);
}

void generalized(const Model& m, const Discrete& d, const Geo& g, const Terms& tm, double* q) {
  const BodyParams& b = m.params.body;
  const double l1 = b.l1, l2 = b.l2, l3 = b.l3, l4 = b.l4;
  const double Fg1 = tm.F_g[0], Fg2 = tm.F_g[1], Fg3 = tm.F_g[2], Fg4 = tm.F_g[3];
  const double* T = tm.T_r;
  const double* P = tm.T_p;
  const double Tbl = tm.T_bsp[0], Tbr = tm.T_bsp[1];
  const double x3d2 = g.xd3 * g.xd3, x4d2 = g.xd4 * g.xd4, x5d2 = g.xd5 * g.xd5, x6d2 = g.xd6 * g.xd6;
  const double s43 = g.s4 * g.c3 - g.c4 * g.s3, s65 = g.s6 * g.c5 - g.c6 * g.s5;
  q[0] = m.A1 * g.s3 * x3d2 + m.A2 * g.s4 * x4d2 + m.A3 * g.s5 * x5d2 + m.A4 * g.s6 * x6d2 + Fg1 + Fg3 + d.push;
  q[1] = -m.A1 * g.c3 * x3d2 - m.A2 * g.c4 * x4d2 - m.A3 * g.c5 * x5d2 - m.A4 * g.c6 * x6d2 + Fg2 + Fg4 - m.M * b.g;
  q[2] = m.B34 * s43 * x4d2 + Fg1 * l1 * g.c3 + Fg2 * l1 * g.s3 - m.G3 * g.s3 + P[0] + T[0] - T[1] - T[3] - Tbl;
  q[3] = -m.B34 * s43 * x3d2 - m.G4 * g.s4 + Fg1 * l2 * g.c4 + Fg2 * l2 * g.s4 + P[1] + T[1] - T[2] + Tbl;
  q[4] = m.B56 * s65 * x6d2 - m.G5 * g.s5 + Fg3 * l3 * g.c5 + Fg4 * l3 * g.s5 + P[2] + T[3] - T[4] - T[0] - Tbr;
  q[5] = -m.B56 * s65 * x5d2 - m.G6 * g.s6 + Fg3 * l4 * g.c6 + Fg4 * l4 * g.s6 + P[3] + T[4] - T[5] + Tbr;
}

// P a = q by the structure of P (dynamics.cpp's solve_body, the same operations)
void solve(const Model& m, const Geo& t, const double* q, double* a) {
  const double c34 = t.c3 * t.c4 + t.s3 * t.s4, c56 = t.c5 * t.c6 + t.s5 * t.s6;
  const double p34 = m.B34 * c34, p56 = m.B56 * c56;
  const double il = 1.0 / (m.P33 * m.P44 - p34 * p34), ir = 1.0 / (m.P55 * m.P66 - p56 * p56);
  const double b3x = m.A1 * t.c3, b3y = m.A1 * t.s3, b4x = m.A2 * t.c4, b4y = m.A2 * t.s4;
  const double b5x = m.A3 * t.c5, b5y = m.A3 * t.s5, b6x = m.A4 * t.c6, b6y = m.A4 * t.s6;
  const double Wl3x = il * (m.P44 * b3x - p34 * b4x), Wl3y = il * (m.P44 * b3y - p34 * b4y);
  const double Wl4x = il * (m.P33 * b4x - p34 * b3x), Wl4y = il * (m.P33 * b4y - p34 * b3y);
  const double wl3 = il * (m.P44 * q[2] - p34 * q[3]), wl4 = il * (m.P33 * q[3] - p34 * q[2]);
  const double Wr5x = ir * (m.P66 * b5x - p56 * b6x), Wr5y = ir * (m.P66 * b5y - p56 * b6y);
  const double Wr6x = ir * (m.P55 * b6x - p56 * b5x), Wr6y = ir * (m.P55 * b6y - p56 * b5y);
  const double wr5 = ir * (m.P66 * q[4] - p56 * q[5]), wr6 = ir * (m.P55 * q[5] - p56 * q[4]);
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

void neurons(const Model& m, Modes md, const State& x, State& dxdt) {
  const NeuralParams& np = m.params.neural;
  const double u0 = on(md, sw::tonic) ? np.gamma : 0.0;
  double in[kNeurons];
  for (int i = 0; i < kNeurons; ++i) in[i] = u0;
  if (np.feedback) {
    const double E = f_m(md, sw::feedback, -x[ix::x3]) - f_m(md, sw::feedback + 1, -x[ix::x5]);
    in[0] += E;
    in[1] -= E;
    in[6] -= E;
    in[7] += E;
  }
  for (int c = 0; c < m.n_conn; ++c) {
    const Connection& k = m.conn[c];
    in[k.to] += k.w * f_m(md, sw::neuron + k.from, x[ix::u(k.from)]);
  }
  for (int i = 0; i < kNeurons; ++i) {
    const double u = x[ix::u(i)], v = x[ix::v(i)];
    dxdt[ix::u(i)] = m.inv_tau[i] * (u - v - u * u * u / 3.0 + in[i]);
    dxdt[ix::v(i)] = m.rate[i] * (u + np.a - np.b * v);
  }
}

}  // namespace

void switched_rhs(const Model& m, const Discrete& d, Modes md, const State& x, State& dxdt) {
  const Geo g = geometry(m, x);
  Terms tm;
  ground(m.params.ground, g.al, g.cl, d.contact[kLeft], d.anchor[kLeft], md, kLeft, tm.F_g[0], tm.F_g[1]);
  ground(m.params.ground, g.ar, g.cr, d.contact[kRight], d.anchor[kRight], md, kRight, tm.F_g[2], tm.F_g[3]);
  torques(m, d, g, md, x, tm);
  double q[6], a[6];
  generalized(m, d, g, tm, q);
  solve(m, g, q, a);
  for (int i = 0; i < 6; ++i) {
    dxdt[i] = x[6 + i];
    dxdt[6 + i] = a[i];
  }
  neurons(m, md, x, dxdt);
}

void switch_values(const Model& m, const Discrete& d, Modes md, const State& x, double z[sw::count]) {
  const Geo g = geometry(m, x);
  const JointParams& jp = m.params.joints;
  for (int i = 0; i < kNeurons; ++i) z[sw::neuron + i] = x[ix::u(i)];
  z[sw::below] = -g.cl, z[sw::below + 1] = -g.cr;
  z[sw::hip_limit] = g.s - jp.x_h, z[sw::hip_limit + 1] = -g.s - jp.x_h;
  z[sw::knee_limit] = g.kl - jp.x_k, z[sw::knee_limit + 1] = g.kr - jp.x_k;
  z[sw::knee_stop] = -g.kl, z[sw::knee_stop + 1] = -g.kr;
  z[sw::posture_err] = g.kl - d.phi_c, z[sw::posture_err + 1] = g.kr - d.phi_c;
  z[sw::foot_down] = -g.al.yd, z[sw::foot_down + 1] = -g.ar.yd;
  z[sw::tonic] = x[ix::x2] - terrain_height(m.params.ground, x[ix::x1]) - m.params.neural.Gamma;
  z[sw::feedback] = -x[ix::x3], z[sw::feedback + 1] = -x[ix::x5];
  const double delta = m.params.posture.delta;
  const bool posture = m.params.posture.enabled;
  for (Leg leg : {kLeft, kRight}) {
    const double v = posture ? posture_raw(m, d, g, md, x, leg) : 0.0;
    // with the controller off the clip never acts: its switches stay off
    z[sw::clip_high + leg] = posture ? v - delta : -1.0;
    z[sw::clip_low + leg] = posture ? -delta - v : -1.0;
  }
}

Modes modes_of(const Model& m, const Discrete& d, const State& x) {
  double z[sw::count];
  switch_values(m, d, 0, x, z);  // every z but the clip's is independent of the bits
  Modes md = 0;
  for (int k = 0; k < sw::count; ++k)
    if (z[k] > 0.0 && k < sw::clip_high) md |= Modes{1} << k;
  switch_values(m, d, md, x, z);
  for (int k = sw::clip_high; k < sw::count; ++k)
    if (z[k] > 0.0) md |= Modes{1} << k;
  return md;
}

}  // namespace reinit
