// The walker's right-hand side and RK4 step over lanes: one walker per SIMD lane, the same
// source at every width (width 1 is the scalar engine). Included once per instruction set by
// core/physics/lanes.cpp (Highway's foreach_target); no other file includes it.
//
// Bit-for-bit rules: only IEEE +, -, *, / in the order the equations are written (never MulAdd:
// an FMA rounds once where the written product and sum round twice), branches as selects of
// the values the scalar code computes, and sin/cos from SLEEF's deterministic (cinz, no FMA)
// functions, which give the same bits in every vector extension. So a walker's numbers depend
// neither on its lane, nor on the batch width, nor on the instruction set.
//
// Layout: a batch of lanes is structure-of-arrays, component i of lane j at p[i * stride + j];
// a kernel instance handles Lanes(d) lanes starting at p + offset.

// per-target include guard (Highway's pattern)
#if defined(REINIT_PHYSICS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef REINIT_PHYSICS_INL_H_
#undef REINIT_PHYSICS_INL_H_
#else
#define REINIT_PHYSICS_INL_H_
#endif

#include <hwy/highway.h>

#include "core/physics/lanes.h"
#include "core/model/model.h"
#include "core/physics/sleef_decl.h"
#include "core/physics/switches.h"

HWY_BEFORE_NAMESPACE();
namespace reinit {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

template <class D>
using V = hn::Vec<D>;

// lanes of a structure-of-arrays buffer
template <class D>
struct Soa {
  D d;
  double* p;
  size_t stride;
  V<D> operator[](int i) const { return hn::LoadU(d, p + static_cast<size_t>(i) * stride); }
  void set(int i, V<D> v) const { hn::StoreU(v, d, p + static_cast<size_t>(i) * stride); }
};

template <class D>
struct SoaIn {
  D d;
  const double* p;
  size_t stride;
  V<D> operator[](int i) const { return hn::LoadU(d, p + static_cast<size_t>(i) * stride); }
};

// sin and cos of every lane, by the SLEEF function for the vector's width
template <class D>
HWY_INLINE void SinCos(D d, V<D> a, V<D>& s, V<D>& c) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  HWY_ALIGN double in[hn::MaxLanes(d)], so[hn::MaxLanes(d)], co[hn::MaxLanes(d)];
  hn::Store(a, d, in);
  for (size_t i = 0; i < hn::Lanes(d); ++i) {
    const sleef::D1x2 r = Sleef_cinz_sincosd1_u10purec(in[i]);
    so[i] = r.x;
    co[i] = r.y;
  }
  s = hn::Load(d, so);
  c = hn::Load(d, co);
#else
  if constexpr (hn::MaxLanes(d) * sizeof(double) == 64) {
#if HWY_TARGET <= HWY_AVX3
    const sleef::D8x2 r = Sleef_cinz_sincosd8_u10avx512fnofma(a.raw);
    s = V<D>{r.x};
    c = V<D>{r.y};
#endif
  } else if constexpr (hn::MaxLanes(d) * sizeof(double) == 32) {
#if HWY_TARGET <= HWY_AVX2
    const sleef::D4x2 r = Sleef_cinz_sincosd4_u10avx(a.raw);
    s = V<D>{r.x};
    c = V<D>{r.y};
#endif
  } else {
    // one or two lanes in an SSE register (an unused upper lane is computed and dropped)
    const sleef::D2x2 r = Sleef_cinz_sincosd2_u10sse2(a.raw);
    s = V<D>{r.x};
    c = V<D>{r.y};
  }
#endif
}

// Switch policies. Every switch k of the field (core/physics/switches.h) is decided by one, given z_k
// as the equations compute it: BySign by its sign (the walker's field), ByModes by mode bit k
// (one smooth piece of the field, extended past its switches: the switched field), NoteModes
// as ByModes, recording each z_k on the way (switch_values). The walker's code is BySign's, the
// decisions as the scalar code takes them, inlined; a policy is never stored or dispatched.
struct BySign {
  // switch k on: z > 0
  template <class D>
  HWY_INLINE hn::Mask<D> On(D d, int, V<D> z) const {
    return hn::Gt(z, hn::Zero(d));
  }
  // the other side of switch k: z < 0
  template <class D>
  HWY_INLINE hn::Mask<D> Under(D d, int, V<D> z) const {
    return hn::Lt(z, hn::Zero(d));
  }
  // switch k on: a > b (z = a - b)
  template <class D>
  HWY_INLINE hn::Mask<D> Above(D, int, V<D> a, V<D> b) const {
    return hn::Gt(a, b);
  }
  // v within [lo, hi] (switches clip_high + leg: v > hi and clip_low + leg: v < lo)
  template <class D>
  HWY_INLINE V<D> Clip(D, int, V<D> v, V<D> lo, V<D> hi) const {
    return hn::Min(hn::Max(v, lo), hi);
  }
  // z_k of a switch this field does not test here (the posture's with the controller off)
  template <class D>
  HWY_INLINE void Note(D, int, V<D>) const {}
};

// every lane with the same bits
struct ByModes {
  Modes md;
  template <class D>
  HWY_INLINE hn::Mask<D> Bit(D d, int k) const {
    return hn::FirstN(d, on(md, k) ? hn::Lanes(d) : 0);
  }
  template <class D>
  HWY_INLINE hn::Mask<D> On(D d, int k, V<D>) const {
    return Bit(d, k);
  }
  template <class D>
  HWY_INLINE hn::Mask<D> Under(D d, int k, V<D>) const {
    return hn::Not(Bit(d, k));
  }
  template <class D>
  HWY_INLINE hn::Mask<D> Above(D d, int k, V<D>, V<D>) const {
    return Bit(d, k);
  }
  template <class D>
  HWY_INLINE V<D> Clip(D d, int leg, V<D> v, V<D> lo, V<D> hi) const {
    return hn::IfThenElse(Bit(d, sw::clip_high + leg), hi, hn::IfThenElse(Bit(d, sw::clip_low + leg), lo, v));
  }
  template <class D>
  HWY_INLINE void Note(D, int, V<D>) const {}
};

// ByModes, with z_k written to z[k] at every decision and note
template <class D>
struct NoteModes : ByModes {
  V<D>* z;
  HWY_INLINE hn::Mask<D> On(D d, int k, V<D> zk) const {
    z[k] = zk;
    return Bit(d, k);
  }
  HWY_INLINE hn::Mask<D> Under(D d, int k, V<D> zk) const {
    z[k] = zk;
    return hn::Not(Bit(d, k));
  }
  HWY_INLINE hn::Mask<D> Above(D d, int k, V<D> a, V<D> b) const {
    z[k] = a - b;
    return Bit(d, k);
  }
  HWY_INLINE V<D> Clip(D d, int leg, V<D> v, V<D> lo, V<D> hi) const {
    z[sw::clip_high + leg] = v - hi;
    z[sw::clip_low + leg] = lo - v;
    return ByModes::Clip(d, leg, v, lo, hi);
  }
  HWY_INLINE void Note(D, int k, V<D> zk) const { z[k] = zk; }
};

// f(z) = max(0, z) and g(z) of switch k, and g(-z)
template <class D, class P>
HWY_INLINE V<D> Relu(D d, const P& pol, int k, V<D> z) {
  return hn::IfThenElseZero(pol.On(d, k, z), z);
}

template <class D, class P>
HWY_INLINE V<D> Step(D d, const P& pol, int k, V<D> z) {
  return hn::IfThenElseZero(pol.On(d, k, z), hn::Set(d, 1.0));
}

template <class D, class P>
HWY_INLINE V<D> StepUnder(D d, const P& pol, int k, V<D> z) {
  return hn::IfThenElseZero(pol.Under(d, k, z), hn::Set(d, 1.0));
}

template <class D>
HWY_INLINE V<D> TerrainHeight(D d, const GroundParams& g, V<D> x) {
  return g.terrain == TerrainKind::slope ? hn::Set(d, g.slope) * x : hn::Zero(d);
}

template <class D>
struct TrigV {
  V<D> s3, c3, s4, c4, s5, c5, s6, c6;
};

template <class D, class X>
HWY_INLINE TrigV<D> Trig(D d, const X& x) {
  TrigV<D> t;
  SinCos(d, x[ix::x3], t.s3, t.c3);
  SinCos(d, x[ix::x4], t.s4, t.c4);
  SinCos(d, x[ix::x5], t.s5, t.c5);
  SinCos(d, x[ix::x6], t.s6, t.c6);
  return t;
}

template <class D>
struct AnkleV {
  V<D> x, y, xd, yd;
};

// the ankle of one leg: thigh angle a, shank angle b, their rates wa, wb
template <class D, class X>
HWY_INLINE AnkleV<D> AnkleOf(D d, const BodyParams& b, const X& x, const TrigV<D>& t, Leg leg) {
  const V<D> la = hn::Set(d, leg == kLeft ? b.l1 : b.l3), lb = hn::Set(d, leg == kLeft ? b.l2 : b.l4);
  const V<D> sa = leg == kLeft ? t.s3 : t.s5, ca = leg == kLeft ? t.c3 : t.c5;
  const V<D> sb = leg == kLeft ? t.s4 : t.s6, cb = leg == kLeft ? t.c4 : t.c6;
  const V<D> wa = leg == kLeft ? x[ix::xd3] : x[ix::xd5];
  const V<D> wb = leg == kLeft ? x[ix::xd4] : x[ix::xd6];
  return AnkleV<D>{x[ix::x1] + la * sa + lb * sb, x[ix::x2] - la * ca - lb * cb,
                   x[ix::xd1] + la * ca * wa + lb * cb * wb, x[ix::xd2] + la * sa * wa + lb * sb * wb};
}

// the discrete state of the kernel's lanes
template <class D>
struct DiscV {
  hn::Mask<D> contact_l, contact_r;
  V<D> anchor_l, anchor_r, phi_c, push;
};

template <class D>
HWY_INLINE DiscV<D> LoadDisc(D d, const LaneDiscrete& ld, size_t off) {
  const V<D> zero = hn::Zero(d);
  return DiscV<D>{hn::Gt(hn::LoadU(d, ld.contact[0] + off), zero), hn::Gt(hn::LoadU(d, ld.contact[1] + off), zero),
                  hn::LoadU(d, ld.anchor[0] + off), hn::LoadU(d, ld.anchor[1] + off),
                  hn::LoadU(d, ld.phi_c + off), hn::LoadU(d, ld.push + off)};
}

// the intermediate torques and forces of one evaluation (the layout of Terms, component-wise)
template <class D>
struct TermsV {
  V<D> T_r[6], T_p[4], T_bsp[2], F_g[4], u0;
};

template <class D>
struct KinV {
  V<D> xd3, xd4, xd5, xd6;
  V<D> s, sd, kl, kld, kr, krd;
  V<D> cl, cr;  // clearances
  V<D> zl, zr;  // the below switches' z: -clearance
};

// spring-damper ground on one ankle (Appendix A)
template <class D, class P>
HWY_INLINE void GroundForce(D d, const P& pol, Leg leg, const GroundParams& g, const AnkleV<D>& a, V<D> clear,
                            V<D> z_below, hn::Mask<D> contact, V<D> anchor, V<D>& fx, V<D>& fy) {
  const V<D> x0 = hn::IfThenElse(contact, anchor, a.x);  // no anchor set yet: no spring force
  const V<D> nk = hn::Set(d, -g.k_g), bg = hn::Set(d, g.b_g);
  const hn::Mask<D> inside = pol.On(d, sw::below + leg, z_below);
  fx = hn::IfThenElseZero(inside, nk * (a.x - x0) - bg * a.xd);
  fy = hn::IfThenElseZero(inside, nk * clear + bg * Relu(d, pol, sw::foot_down + leg, hn::Neg(a.yd)));
}

template <class D, class X>
HWY_INLINE KinV<D> JointKinematics(const X& x) {
  KinV<D> k;
  k.xd3 = x[ix::xd3], k.xd4 = x[ix::xd4], k.xd5 = x[ix::xd5], k.xd6 = x[ix::xd6];
  k.s = x[ix::x3] - x[ix::x5], k.sd = k.xd3 - k.xd5;
  k.kl = x[ix::x3] - x[ix::x4], k.kld = k.xd3 - k.xd4;
  k.kr = x[ix::x5] - x[ix::x6], k.krd = k.xd5 - k.xd6;
  return k;
}

template <class D, class P, class X>
HWY_INLINE void GroundStage(D d, const Model& m, const P& pol, const DiscV<D>& dv, const X& x, const TrigV<D>& t,
                            KinV<D>& k, TermsV<D>& out) {
  const ModelParams& p = m.params;
  const AnkleV<D> al = AnkleOf(d, p.body, x, t, kLeft), ar = AnkleOf(d, p.body, x, t, kRight);
  k.cl = al.y - TerrainHeight(d, p.ground, al.x);
  k.cr = ar.y - TerrainHeight(d, p.ground, ar.x);
  k.zl = hn::Neg(k.cl), k.zr = hn::Neg(k.cr);
  GroundForce(d, pol, kLeft, p.ground, al, k.cl, k.zl, dv.contact_l, dv.anchor_l, out.F_g[0], out.F_g[1]);
  GroundForce(d, pol, kRight, p.ground, ar, k.cr, k.zr, dv.contact_r, dv.anchor_r, out.F_g[2], out.F_g[3]);
}

// hip spread and knee flexion limiters gated by the hip flexor neurons 1 and 7
template <class D, class P, class X>
HWY_INLINE void LimiterStage(D d, const Model& m, const P& pol, const X& x, const KinV<D>& k, V<D> lim[4]) {
  const JointParams& jp = m.params.joints;
  const V<D> g_l = Step(d, pol, sw::neuron + 0, x[ix::u(0)]), g_r = Step(d, pol, sw::neuron + 6, x[ix::u(6)]);
  const V<D> xh = hn::Set(d, jp.x_h), xk = hn::Set(d, jp.x_k);
  const V<D> eh_l = k.s - xh, eh_r = hn::Neg(k.s) - xh;
  const V<D> ek_l = k.kl - xk, ek_r = k.kr - xk;
  const V<D> he = hn::Set(d, m.hip_limit_e), pv1 = hn::Set(d, jp.p_v1);
  const V<D> pe2 = hn::Set(d, jp.p_e2), kv = hn::Set(d, m.knee_limit_v);
  lim[0] = g_l * Step(d, pol, sw::hip_limit, eh_l) * (he * eh_l - pv1 * k.sd);
  lim[1] = g_r * Step(d, pol, sw::hip_limit + 1, eh_r) * (he * eh_r + pv1 * k.sd);
  lim[2] = g_l * Step(d, pol, sw::knee_limit, ek_l) * (pe2 * ek_l + kv * k.kld);
  lim[3] = g_r * Step(d, pol, sw::knee_limit + 1, ek_r) * (pe2 * ek_r + kv * k.krd);
}

// active torques T_r1..T_r6; the ankle's stance gain acts only with the foot below the terrain
template <class D, class P, class X>
HWY_INLINE void ActiveStage(D d, const Model& m, const P& pol, const X& x, const KinV<D>& k, const V<D> lim[4],
                            TermsV<D>& out) {
  const JointParams& jp = m.params.joints;
  auto fu = [&](int i) { return Relu(d, pol, sw::neuron + i, x[ix::u(i)]); };
  auto g = [&](double v) { return hn::Set(d, v); };
  out.T_r[0] = g(jp.p1) * fu(0) - g(jp.p2) * fu(1) + lim[0];
  out.T_r[1] = g(jp.p3) * fu(m.tr2_neuron) - g(jp.p4) * fu(3) + lim[2];
  out.T_r[2] = g(jp.p5) * fu(4) - g(jp.p6) * fu(5) * Step(d, pol, sw::below, k.zl);
  out.T_r[3] = g(jp.p1) * fu(6) - g(jp.p2) * fu(7) + lim[1];
  out.T_r[4] = g(jp.p3) * fu(8) - g(jp.p4) * fu(9) + lim[3];
  out.T_r[5] = g(jp.p5) * fu(10) - g(jp.p6) * fu(11) * Step(d, pol, sw::below + 1, k.zr);
}

// passive torques: the knee stop on hyperextension and joint damping
template <class D, class P>
HWY_INLINE void PassiveStage(D d, const Model& m, const P& pol, const KinV<D>& k, TermsV<D>& out) {
  const V<D> b = hn::Set(d, m.params.joints.b);
  const V<D> hl = hn::Neg(k.kl), hld = hn::Neg(k.kld), hr = hn::Neg(k.kr), hrd = hn::Neg(k.krd);
  const V<D> sk = hn::Set(d, m.knee_stop_k), sb = hn::Set(d, m.knee_stop_b);
  const V<D> Kl = sk * Relu(d, pol, sw::knee_stop, hl) + sb * Step(d, pol, sw::knee_stop, hl) * hld;
  const V<D> Kr = sk * Relu(d, pol, sw::knee_stop + 1, hr) + sb * Step(d, pol, sw::knee_stop + 1, hr) * hrd;
  out.T_p[0] = Kl - b * (k.xd3 - k.xd5) - b * (k.xd3 - k.xd4);
  out.T_p[1] = hn::Neg(Kl) - b * (k.xd4 - k.xd3) - b * k.xd4;
  out.T_p[2] = Kr - b * (k.xd5 - k.xd3) - b * (k.xd5 - k.xd6);
  out.T_p[3] = hn::Neg(Kr) - b * (k.xd6 - k.xd5) - b * k.xd6;
}

// posture controller (eq 2.4) on the knees; with it off, its switches are noted, the clip's off
template <class D, class P, class X>
HWY_INLINE void PostureStage(D d, const Model& m, const P& pol, const DiscV<D>& dv, const X& x, const KinV<D>& k,
                             TermsV<D>& out) {
  out.T_bsp[0] = out.T_bsp[1] = hn::Zero(d);
  const PostureParams& pp = m.params.posture;
  const V<D> el = k.kl - dv.phi_c, er = k.kr - dv.phi_c;
  if (!pp.enabled) {
    const V<D> never = hn::Set(d, -1.0);
    for (int leg = 0; leg < 2; ++leg) {
      pol.Note(d, sw::posture_err + leg, leg == kLeft ? el : er);
      pol.Note(d, sw::clip_high + leg, never);
      pol.Note(d, sw::clip_low + leg, never);
    }
    return;
  }
  const V<D> up1 = x[ix::up1], up2 = x[ix::up2];
  const V<D> pb1 = hn::Set(d, pp.p_b1), pb2 = hn::Set(d, m.posture_b2), al = hn::Set(d, pp.alpha);
  const V<D> always = hn::Set(d, m.antagonist_always), dl = hn::Set(d, pp.delta), ndl = hn::Set(d, -pp.delta);
  const int p1 = sw::neuron + 12, p2 = sw::neuron + 13, el_k = sw::posture_err, er_k = sw::posture_err + 1;
  // g(clearance) is the below switch's other side
  const V<D> gcl = StepUnder(d, pol, sw::below, k.zl), gcr = StepUnder(d, pol, sw::below + 1, k.zr);
  const V<D> Tl = Step(d, pol, p1, up1) * gcl * Step(d, pol, el_k, el) * (pb1 * el + pb2 * k.kld);
  const V<D> Tr = Step(d, pol, p2, up2) * gcr * Step(d, pol, er_k, er) * (pb1 * er + pb2 * k.krd);
  const V<D> Al = al * Relu(d, pol, p1, up1) * hn::Max(gcl * StepUnder(d, pol, el_k, el), always);
  const V<D> Ar = al * Relu(d, pol, p2, up2) * hn::Max(gcr * StepUnder(d, pol, er_k, er), always);
  out.T_bsp[0] = pol.Clip(d, kLeft, Tl - Al, ndl, dl);
  out.T_bsp[1] = pol.Clip(d, kRight, Tr - Ar, ndl, dl);
}

// Q of Appendix A: velocity products, gravity, ground forces, the push and the joint torques
template <class D>
HWY_INLINE void Assemble(D d, const Model& m, const DiscV<D>& dv, const TrigV<D>& t, const KinV<D>& k,
                         const TermsV<D>& tm, V<D>* q) {
  const BodyParams& b = m.params.body;
  auto g = [&](double v) { return hn::Set(d, v); };
  const V<D> l1 = g(b.l1), l2 = g(b.l2), l3 = g(b.l3), l4 = g(b.l4);
  const V<D> A1 = g(m.A1), A2 = g(m.A2), A3 = g(m.A3), A4 = g(m.A4), B34 = g(m.B34), B56 = g(m.B56);
  const V<D> Fg1 = tm.F_g[0], Fg2 = tm.F_g[1], Fg3 = tm.F_g[2], Fg4 = tm.F_g[3];
  const V<D>* T = tm.T_r;
  const V<D>* P = tm.T_p;
  const V<D> Tbl = tm.T_bsp[0], Tbr = tm.T_bsp[1];
  const V<D> x3d2 = k.xd3 * k.xd3, x4d2 = k.xd4 * k.xd4, x5d2 = k.xd5 * k.xd5, x6d2 = k.xd6 * k.xd6;
  const V<D> s43 = t.s4 * t.c3 - t.c4 * t.s3, s65 = t.s6 * t.c5 - t.c6 * t.s5;
  q[0] = A1 * t.s3 * x3d2 + A2 * t.s4 * x4d2 + A3 * t.s5 * x5d2 + A4 * t.s6 * x6d2 + Fg1 + Fg3 + dv.push;
  q[1] = hn::Neg(A1) * t.c3 * x3d2 - A2 * t.c4 * x4d2 - A3 * t.c5 * x5d2 - A4 * t.c6 * x6d2 + Fg2 + Fg4 -
         g(m.M) * g(b.g);
  q[2] = B34 * s43 * x4d2 + Fg1 * l1 * t.c3 + Fg2 * l1 * t.s3 - g(m.G3) * t.s3 + P[0] + T[0] - T[1] - T[3] - Tbl;
  q[3] = hn::Neg(B34) * s43 * x3d2 - g(m.G4) * t.s4 + Fg1 * l2 * t.c4 + Fg2 * l2 * t.s4 + P[1] + T[1] - T[2] + Tbl;
  q[4] = B56 * s65 * x6d2 - g(m.G5) * t.s5 + Fg3 * l3 * t.c5 + Fg4 * l3 * t.s5 + P[2] + T[3] - T[4] - T[0] - Tbr;
  q[5] = hn::Neg(B56) * s65 * x5d2 - g(m.G6) * t.s6 + Fg3 * l4 * t.c6 + Fg4 * l4 * t.s6 + P[3] + T[4] - T[5] + Tbr;
}

template <class D, class P, class X>
HWY_INLINE void Forces(D d, const Model& m, const P& pol, const DiscV<D>& dv, const X& x, const TrigV<D>& t,
                       V<D>* q, TermsV<D>& out) {
  KinV<D> k = JointKinematics<D>(x);
  GroundStage(d, m, pol, dv, x, t, k, out);
  V<D> lim[4];
  LimiterStage(d, m, pol, x, k, lim);
  ActiveStage(d, m, pol, x, k, lim, out);
  PassiveStage(d, m, pol, k, out);
  PostureStage(d, m, pol, dv, x, k, out);
  Assemble(d, m, dv, t, k, out, q);
}

// solve P a = q: the two 2x2 leg blocks eliminated analytically, then the hip's 2x2 Schur complement
template <class D>
HWY_INLINE void SolveBody(D d, const Model& m, const TrigV<D>& t, const V<D>* q, V<D>* a) {
  auto g = [&](double v) { return hn::Set(d, v); };
  const V<D> P33 = g(m.P33), P44 = g(m.P44), P55 = g(m.P55), P66 = g(m.P66), M = g(m.M), one = g(1.0);
  const V<D> c34 = t.c3 * t.c4 + t.s3 * t.s4, c56 = t.c5 * t.c6 + t.s5 * t.s6;
  const V<D> p34 = g(m.B34) * c34, p56 = g(m.B56) * c56;
  const V<D> il = one / (P33 * P44 - p34 * p34), ir = one / (P55 * P66 - p56 * p56);
  const V<D> A1 = g(m.A1), A2 = g(m.A2), A3 = g(m.A3), A4 = g(m.A4);
  const V<D> b3x = A1 * t.c3, b3y = A1 * t.s3, b4x = A2 * t.c4, b4y = A2 * t.s4;
  const V<D> b5x = A3 * t.c5, b5y = A3 * t.s5, b6x = A4 * t.c6, b6y = A4 * t.s6;
  const V<D> Wl3x = il * (P44 * b3x - p34 * b4x), Wl3y = il * (P44 * b3y - p34 * b4y);
  const V<D> Wl4x = il * (P33 * b4x - p34 * b3x), Wl4y = il * (P33 * b4y - p34 * b3y);
  const V<D> wl3 = il * (P44 * q[2] - p34 * q[3]), wl4 = il * (P33 * q[3] - p34 * q[2]);
  const V<D> Wr5x = ir * (P66 * b5x - p56 * b6x), Wr5y = ir * (P66 * b5y - p56 * b6y);
  const V<D> Wr6x = ir * (P55 * b6x - p56 * b5x), Wr6y = ir * (P55 * b6y - p56 * b5y);
  const V<D> wr5 = ir * (P66 * q[4] - p56 * q[5]), wr6 = ir * (P55 * q[5] - p56 * q[4]);
  const V<D> Sxx = M - (b3x * Wl3x + b4x * Wl4x + b5x * Wr5x + b6x * Wr6x);
  const V<D> Sxy = hn::Neg(b3x * Wl3y + b4x * Wl4y + b5x * Wr5y + b6x * Wr6y);
  const V<D> Syy = M - (b3y * Wl3y + b4y * Wl4y + b5y * Wr5y + b6y * Wr6y);
  const V<D> rx = q[0] - (b3x * wl3 + b4x * wl4 + b5x * wr5 + b6x * wr6);
  const V<D> ry = q[1] - (b3y * wl3 + b4y * wl4 + b5y * wr5 + b6y * wr6);
  const V<D> is = one / (Sxx * Syy - Sxy * Sxy);
  const V<D> ax = is * (Syy * rx - Sxy * ry), ay = is * (Sxx * ry - Sxy * rx);
  a[0] = ax;
  a[1] = ay;
  a[2] = wl3 - (Wl3x * ax + Wl3y * ay);
  a[3] = wl4 - (Wl4x * ax + Wl4y * ay);
  a[4] = wr5 - (Wr5x * ax + Wr5y * ay);
  a[5] = wr6 - (Wr6x * ax + Wr6y * ay);
}

// the neurons' inputs u0 + E_i + sum_j w f(u_j) (in) and the tonic input u0 (returned); the
// neurons' own switches noted (a neuron no synapse, torque or gate reads has one too)
template <class D, class P, class X>
HWY_INLINE V<D> NeuralInputs(D d, const Model& m, const P& pol, const X& x, V<D>* in) {
  const NeuralParams& np = m.params.neural;
  for (int i = 0; i < kNeurons; ++i) pol.Note(d, sw::neuron + i, x[ix::u(i)]);
  const V<D> h = x[ix::x2] - TerrainHeight(d, m.params.ground, x[ix::x1]);
  const V<D> u0 = hn::IfThenElseZero(pol.Above(d, sw::tonic, h, hn::Set(d, np.Gamma)), hn::Set(d, np.gamma));
  for (int i = 0; i < kNeurons; ++i) in[i] = u0;
  const V<D> z3 = hn::Neg(x[ix::x3]), z5 = hn::Neg(x[ix::x5]);
  pol.Note(d, sw::feedback, z3);
  pol.Note(d, sw::feedback + 1, z5);
  if (np.feedback) {
    const V<D> E = Relu(d, pol, sw::feedback, z3) - Relu(d, pol, sw::feedback + 1, z5);
    in[0] = in[0] + E;
    in[1] = in[1] - E;
    in[6] = in[6] - E;
    in[7] = in[7] + E;
  }
  for (int c = 0; c < m.n_conn; ++c) {
    const Connection& k = m.conn[c];
    in[k.to] = in[k.to] + hn::Set(d, k.w) * Relu(d, pol, sw::neuron + k.from, x[ix::u(k.from)]);
  }
  return u0;
}

// the neurons: tau ud = u - v - u^3/3 + sum_j w f(u_j) + u0 + E_i;  vd = r (u + a - b v)
template <class D, class P, class X>
HWY_INLINE void Neurons(D d, const Model& m, const P& pol, const X& x, const Soa<D>& dx, V<D>& u0_out) {
  const NeuralParams& np = m.params.neural;
  V<D> in[kNeurons];
  u0_out = NeuralInputs(d, m, pol, x, in);
  const V<D> third = hn::Set(d, 3.0), a = hn::Set(d, np.a), b = hn::Set(d, np.b);
  for (int i = 0; i < kNeurons; ++i) {
    const V<D> u = x[ix::u(i)], v = x[ix::v(i)];
    dx.set(ix::u(i), hn::Set(d, m.inv_tau[i]) * (u - v - u * u * u / third + in[i]));
    dx.set(ix::v(i), hn::Set(d, m.rate[i]) * (u + a - b * v));
  }
}

template <class D>
HWY_INLINE void StoreTerms(const TermsV<D>& t, const Soa<D>& out) {
  for (int i = 0; i < 6; ++i) out.set(i, t.T_r[i]);
  for (int i = 0; i < 4; ++i) out.set(6 + i, t.T_p[i]);
  for (int i = 0; i < 2; ++i) out.set(10 + i, t.T_bsp[i]);
  for (int i = 0; i < 4; ++i) out.set(12 + i, t.F_g[i]);
  out.set(16, t.u0);
}

// dx/dt of the kernel's lanes; terms (kTermsSize components) when terms.p is non-null
template <class D, class P>
HWY_INLINE void Rhs(D d, const Model& m, const P& pol, const DiscV<D>& dv, const SoaIn<D>& x, const Soa<D>& dx,
                    const Soa<D>& terms) {
  const TrigV<D> t = Trig(d, x);
  V<D> q[6], a[6];
  TermsV<D> tm;
  Forces(d, m, pol, dv, x, t, q, tm);
  SolveBody(d, m, t, q, a);
  for (int i = 0; i < 6; ++i) {
    dx.set(i, x[6 + i]);
    dx.set(6 + i, a[i]);
  }
  Neurons(d, m, pol, x, dx, tm.u0);
  if (terms.p) StoreTerms(tm, terms);
}

// one classic RK4 step of the kernel's lanes, in place, each lane with its own dt; the stage
// buffers are five state-sized blocks at work (offset to the kernel's first lane, with x's
// stride); terms of the first stage when terms.p is non-null
template <class D, class P>
HWY_INLINE void Rk4(D d, const Model& m, const P& pol, const DiscV<D>& dv, const Soa<D>& x, V<D> dt, double* work,
                    const Soa<D>& terms) {
  const size_t n = static_cast<size_t>(kStateSize) * x.stride;
  const Soa<D> k1{d, work, x.stride}, k2{d, work + n, x.stride}, k3{d, work + 2 * n, x.stride};
  const Soa<D> k4{d, work + 3 * n, x.stride}, tmp{d, work + 4 * n, x.stride};
  const Soa<D> none{d, nullptr, x.stride};
  const V<D> h2 = hn::Set(d, 0.5) * dt, h6 = dt / hn::Set(d, 6.0), two = hn::Set(d, 2.0);
  Rhs(d, m, pol, dv, SoaIn<D>{d, x.p, x.stride}, k1, terms);
  for (int i = 0; i < kStateSize; ++i) tmp.set(i, x[i] + h2 * k1[i]);
  Rhs(d, m, pol, dv, SoaIn<D>{d, tmp.p, x.stride}, k2, none);
  for (int i = 0; i < kStateSize; ++i) tmp.set(i, x[i] + h2 * k2[i]);
  Rhs(d, m, pol, dv, SoaIn<D>{d, tmp.p, x.stride}, k3, none);
  for (int i = 0; i < kStateSize; ++i) tmp.set(i, x[i] + dt * k3[i]);
  Rhs(d, m, pol, dv, SoaIn<D>{d, tmp.p, x.stride}, k4, none);
  for (int i = 0; i < kStateSize; ++i) x.set(i, x[i] + h6 * (k1[i] + two * (k2[i] + k3[i]) + k4[i]));
}

}  // namespace HWY_NAMESPACE
}  // namespace reinit
HWY_AFTER_NAMESPACE();

#endif  // REINIT_PHYSICS_INL_H_
