// Run-time dispatch of the lane physics: this file is compiled once per instruction set
// (Highway's foreach_target re-includes it), each copy instantiating core/physics-inl.h for
// widths 1, 2, 4 and 8; a width wider than the instruction set's vector runs as several
// vectors side by side.
#include "core/lanes.h"

#include <cmath>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "core/physics-inl.h"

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
    Rhs(d, m, dv, SoaIn<D>{d, x + off, w}, Soa<D>{d, dx + off, w}, Soa<D>{d, terms ? terms + off : nullptr, w});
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
    Forces(d, m, dv, xs, Trig(d, xs), qv, tm);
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
    Rk4(d, m, dv, Soa<D>{d, x + off, w}, hn::LoadU(d, dt + off), work + off,
        Soa<D>{d, terms ? terms + off : nullptr, w});
  });
}

void ClearancesLanes(int width, const Model& m, const double* x, double* clear_l, double* clear_r, double* bad) {
  const size_t w = static_cast<size_t>(width);
  WithWidth<kMaxLanes>(width, [&](auto d, size_t off) {
    using D = decltype(d);
    const SoaIn<D> xs{d, x + off, w};
    const TrigV<D> t = Trig(d, xs);
    const ModelParams& p = m.params;
    const AnkleV<D> al = AnkleOf(d, p.body, xs, t, kLeft), ar = AnkleOf(d, p.body, xs, t, kRight);
    hn::StoreU(al.y - TerrainHeight(d, p.ground, al.x), d, clear_l + off);
    hn::StoreU(ar.y - TerrainHeight(d, p.ground, ar.x), d, clear_r + off);
    // x - x is 0 for a finite x and NaN for an infinite or NaN one
    V<D> acc = hn::Zero(d);
    for (int i = 0; i < kStateSize; ++i) acc = acc + (xs[i] - xs[i]);
    hn::StoreU(hn::IfThenElseZero(hn::Ne(acc, hn::Zero(d)), hn::Set(d, 1.0)), d, bad + off);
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
HWY_EXPORT(ClearancesLanes);
HWY_EXPORT(SinCosLanes);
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

void clearances_lanes(int width, const Model& m, const double* x, double* clear_l, double* clear_r, double* bad) {
  HWY_DYNAMIC_DISPATCH(ClearancesLanes)(width, m, x, clear_l, clear_r, bad);
}

void sincos_lanes(int width, const double* a, double* s, double* c, size_t n) {
  HWY_DYNAMIC_DISPATCH(SinCosLanes)(width, a, s, c, n);
}

}  // namespace reinit
#endif  // HWY_ONCE
