// Run-time dispatch of the lane physics: this file is compiled once per instruction set
// (Highway's foreach_target re-includes it), each copy instantiating core/physics/physics-inl.h for
// widths 1, 2, 4 and 8; a width wider than the instruction set's vector runs as several
// vectors side by side. The walker's kernels take the switches by sign (BySign), the switched
// field's (core/stability/switched_rhs.h) by mode bit (ByModes, NoteModes): the same physics.
#include "core/physics/lanes.h"

#include <cmath>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/physics/lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "core/physics/physics-inl.h"

HWY_BEFORE_NAMESPACE();
namespace reinit {
namespace HWY_NAMESPACE {

// calls f(d, offset) for each vector of a batch of N lanes
template <size_t N, class F>
HWY_INLINE void ForEachVector(F f) {
  const hn::CappedTag<double, N> d;
  const size_t L = hn::Lanes(d);
  for (size_t off = 0; off < N; off += L) f(d, off);
}

template <size_t N, class F>
HWY_INLINE void WithWidth(int width, F f) {
  if constexpr (N > 1) {
    if (width < static_cast<int>(N)) return WithWidth<N / 2>(width, f);
  }
  ForEachVector<N>(f);
}

void RhsLanes(int width, const Model& m, const LaneDiscrete& ld, const double* x, double* dx, double* terms) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const DiscV<D> dv = LoadDisc(d, ld, off);
    Rhs(d, m, BySign{}, dv, SoaIn<D>{d, x + off, w}, Soa<D>{d, dx + off, w}, Soa<D>{d, terms ? terms + off : nullptr, w});
  });
}

void ForcesLanes(int width, const Model& m, const LaneDiscrete& ld, const double* x, double* q, double* terms) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const DiscV<D> dv = LoadDisc(d, ld, off);
    const SoaIn<D> xs{d, x + off, w};
    V<D> qv[6];
    TermsV<D> tm;
    Forces(d, m, BySign{}, dv, xs, Trig(d, xs), qv, tm);
    tm.u0 = hn::Zero(d);
    const Soa<D> qs{d, q + off, w};
    for (int i = 0; i < 6; ++i) qs.set(i, qv[i]);
    if (terms) StoreTerms(tm, Soa<D>{d, terms + off, w});
  });
}

void Rk4Lanes(int width, const Model& m, const LaneDiscrete& ld, double* x, const double* dt, double* work,
              double* terms) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const DiscV<D> dv = LoadDisc(d, ld, off);
    Rk4(d, m, BySign{}, dv, Soa<D>{d, x + off, w}, hn::LoadU(d, dt + off), work + off,
        Soa<D>{d, terms ? terms + off : nullptr, w});
  });
}

// the switched field (ByModes: every lane with the same bits), its RK4 step, and its switching
// functions (z: sw::count x width, switch k of lane j at z[k * width + j])
void SwitchedRhsLanes(int width, const Model& m, const LaneDiscrete& ld, Modes modes, const double* x, double* dx) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const DiscV<D> dv = LoadDisc(d, ld, off);
    Rhs(d, m, ByModes{modes}, dv, SoaIn<D>{d, x + off, w}, Soa<D>{d, dx + off, w}, Soa<D>{d, nullptr, w});
  });
}

void SwitchedRk4Lanes(int width, const Model& m, const LaneDiscrete& ld, Modes modes, double* x, const double* dt,
                      double* work) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const DiscV<D> dv = LoadDisc(d, ld, off);
    Rk4(d, m, ByModes{modes}, dv, Soa<D>{d, x + off, w}, hn::LoadU(d, dt + off), work + off, Soa<D>{d, nullptr, w});
  });
}

void SwitchValuesLanes(int width, const Model& m, const LaneDiscrete& ld, Modes modes, const double* x, double* z) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const DiscV<D> dv = LoadDisc(d, ld, off);
    const SoaIn<D> xs{d, x + off, w};
    V<D> zv[sw::count];
    for (int k = 0; k < sw::count; ++k) zv[k] = hn::Zero(d);
    const NoteModes<D> pol{{modes}, zv};
    V<D> q[6], in[kNeurons];
    TermsV<D> tm;
    Forces(d, m, pol, dv, xs, Trig(d, xs), q, tm);
    NeuralInputs(d, m, pol, xs, in);
    const Soa<D> zs{d, z + off, w};
    for (int k = 0; k < sw::count; ++k) zs.set(k, zv[k]);
  });
}

// std::max(a, b) and std::min(a, b) as the scalar code takes them (a NaN b keeps a)
template <class VD>
HWY_INLINE VD MaxAs(VD a, VD b) {
  return hn::IfThenElse(hn::Lt(a, b), b, a);
}
template <class VD>
HWY_INLINE VD MinAs(VD a, VD b) {
  return hn::IfThenElse(hn::Lt(b, a), b, a);
}

// Run::end_step's bookkeeping of every step: accumulate_peaks with the step's contacts, then the
// lowest hip height unless the step diverged
template <class D>
HWY_INLINE void Track(D d, const Model& m, const DiscV<D>& dv, const SoaIn<D>& xs, const SoaIn<D>& ts,
                      hn::Mask<D> diverged, LaneTrack& tr, size_t off) {
  const V<D> bw = hn::Set(d, m.body_weight());
  V<D> a[6];
  for (int i = 0; i < 6; ++i) a[i] = hn::Abs(ts[i]) / bw;
  for (int k = 0; k < 3; ++k) {
    const V<D> pk = hn::LoadU(d, tr.peak[k] + off);
    hn::StoreU(MaxAs(MaxAs(pk, a[k]), a[k + 3]), d, tr.peak[k] + off);
  }
  for (int leg = 0; leg < 2; ++leg) {
    const hn::Mask<D> on = leg == 0 ? dv.contact_l : dv.contact_r;
    for (int k = 0; k < 3; ++k) {
      const V<D> pk = hn::LoadU(d, tr.peak[3 + k] + off);
      hn::StoreU(hn::IfThenElse(on, MaxAs(pk, a[3 * leg + k]), pk), d, tr.peak[3 + k] + off);
    }
  }
  const V<D> mh = hn::LoadU(d, tr.min_h + off);
  hn::StoreU(hn::IfThenElse(diverged, mh, MinAs(mh, xs[ix::x2])), d, tr.min_h + off);
}

void GuardsLanes(int width, const Model& m, const LaneDiscrete& ld, const double* x0, const double* x,
                 const double* terms, LaneTrack& tr, double* fire) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const SoaIn<D> xs{d, x + off, w}, ps{d, x0 + off, w}, ts{d, terms + off, w};
    const DiscV<D> dv = LoadDisc(d, ld, off);
    const ModelParams& p = m.params;
    const FallParams& f = p.fall;
    const V<D> zero = hn::Zero(d), ms = hn::Set(d, f.max_speed), mr = hn::Set(d, f.max_rate);
    V<D> acc = zero;  // x - x is 0 for a finite x and NaN for an infinite or NaN one
    for (int i = 0; i < kStateSize; ++i) acc = acc + (xs[i] - xs[i]);
    hn::Mask<D> div = hn::Or(hn::Ne(acc, zero), hn::Or(hn::Gt(hn::Abs(xs[ix::xd1]), ms), hn::Gt(hn::Abs(xs[ix::xd2]), ms)));
    for (int i = ix::xd3; i <= ix::xd6; ++i) div = hn::Or(div, hn::Gt(hn::Abs(xs[i]), mr));
    hn::Mask<D> ev = div;
    for (int iu : {ix::up1, ix::up2}) ev = hn::Or(ev, hn::And(hn::Le(ps[iu], zero), hn::Gt(xs[iu], zero)));
    const TrigV<D> t = Trig(d, xs);
    const AnkleV<D> al = AnkleOf(d, p.body, xs, t, kLeft), ar = AnkleOf(d, p.body, xs, t, kRight);
    const V<D> cl = al.y - TerrainHeight(d, p.ground, al.x), cr = ar.y - TerrainHeight(d, p.ground, ar.x);
    // release (in contact, clearance >= 0) or touchdown (not in contact, clearance < 0)
    ev = hn::Or(ev, hn::Not(hn::Xor(hn::Ge(cl, zero), dv.contact_l)));
    ev = hn::Or(ev, hn::Not(hn::Xor(hn::Ge(cr, zero), dv.contact_r)));
    ev = hn::Or(ev, hn::Lt(xs[ix::x2] - TerrainHeight(d, p.ground, xs[ix::x1]), hn::Set(d, f.hip_height)));
    hn::StoreU(hn::IfThenElseZero(ev, hn::Set(d, 1.0)), d, fire + off);
    Track(d, m, dv, xs, ts, div, tr, off);
  });
}

void SinCosLanes(int width, const double* a, double* s, double* c, size_t n) {
  for (size_t base = 0; base < n; base += static_cast<size_t>(width)) {
    WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
      using D = decltype(d);
      V<D> vs, vc;
      SinCos(d, hn::LoadU(d, a + base + off), vs, vc);
      hn::StoreU(vs, d, s + base + off);
      hn::StoreU(vc, d, c + base + off);
    });
  }
}

const char* TargetNameHere() { return hwy::TargetName(HWY_TARGET); }
int LanesHere() {
  const hn::CappedTag<double, kMaxLanes> d;
  return static_cast<int>(hn::Lanes(d));
}

}  // namespace HWY_NAMESPACE
}  // namespace reinit
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace reinit {

HWY_EXPORT(RhsLanes);
HWY_EXPORT(Rk4Lanes);
HWY_EXPORT(ForcesLanes);
HWY_EXPORT(SinCosLanes);
HWY_EXPORT(SwitchedRhsLanes);
HWY_EXPORT(SwitchedRk4Lanes);
HWY_EXPORT(SwitchValuesLanes);
HWY_EXPORT(GuardsLanes);
HWY_EXPORT(TargetNameHere);
HWY_EXPORT(LanesHere);

void LaneDiscrete::set(int lane, const Discrete& d) {
  contact[0][lane] = d.contact[0] ? 1.0 : 0.0;
  contact[1][lane] = d.contact[1] ? 1.0 : 0.0;
  anchor[0][lane] = d.anchor[0];
  anchor[1][lane] = d.anchor[1];
  phi_c[lane] = d.phi_c;
  push[lane] = d.push;
}

std::vector<std::string> simd_targets_available() {
  std::vector<std::string> out;
  for (const int64_t t : hwy::SupportedAndGeneratedTargets()) out.push_back(hwy::TargetName(t));
  return out;
}

bool force_simd_target(const std::string& name) {
  hwy::SetSupportedTargetsForTest(0);
  int64_t chosen = 0;
  for (const int64_t t : hwy::SupportedAndGeneratedTargets())
    if (name == hwy::TargetName(t)) chosen = t;
  if (!name.empty() && chosen == 0) return false;
  if (chosen != 0) hwy::SetSupportedTargetsForTest(chosen);
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
  return true;
}

const char* simd_target() { return HWY_DYNAMIC_DISPATCH(TargetNameHere)(); }
int simd_lanes() { return HWY_DYNAMIC_DISPATCH(LanesHere)(); }

void rhs_lanes(int width, const Model& m, const LaneDiscrete& d, const double* x, double* dx, double* terms) {
  HWY_DYNAMIC_DISPATCH(RhsLanes)(width, m, d, x, dx, terms);
}

void forces_lanes(int width, const Model& m, const LaneDiscrete& d, const double* x, double* q, double* terms) {
  HWY_DYNAMIC_DISPATCH(ForcesLanes)(width, m, d, x, q, terms);
}

void rk4_lanes(int width, const Model& m, const LaneDiscrete& d, double* x, const double* dt, double* work,
               double* terms) {
  HWY_DYNAMIC_DISPATCH(Rk4Lanes)(width, m, d, x, dt, work, terms);
}

void guards_lanes(int width, const Model& m, const LaneDiscrete& d, const double* x0, const double* x,
                  const double* terms, LaneTrack& track, double* fire) {
  HWY_DYNAMIC_DISPATCH(GuardsLanes)(width, m, d, x0, x, terms, track, fire);
}

void sincos_lanes(int width, const double* a, double* s, double* c, size_t n) {
  HWY_DYNAMIC_DISPATCH(SinCosLanes)(width, a, s, c, n);
}

void switched_rhs_lanes(int width, const Model& m, const LaneDiscrete& d, Modes modes, const double* x, double* dx) {
  HWY_DYNAMIC_DISPATCH(SwitchedRhsLanes)(width, m, d, modes, x, dx);
}

void switched_rk4_lanes(int width, const Model& m, const LaneDiscrete& d, Modes modes, double* x, const double* dt,
                        double* work) {
  HWY_DYNAMIC_DISPATCH(SwitchedRk4Lanes)(width, m, d, modes, x, dt, work);
}

void switch_values_lanes(int width, const Model& m, const LaneDiscrete& d, Modes modes, const double* x, double* z) {
  HWY_DYNAMIC_DISPATCH(SwitchValuesLanes)(width, m, d, modes, x, z);
}

}  // namespace reinit
#endif  // HWY_ONCE
