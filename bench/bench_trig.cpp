// The vector sin/cos candidates side by side (docs/performance.md, "the vector math library"):
// per library and width, the cost of sin and cos of one angle and their error in ulp against a
// long-double reference (sinl, cosl), over the walker's angles [-pi, pi] and a wider range
// [-1000, 1000]. Candidates: Highway's contrib/math Sin and Cos (widths 1, 2, 4, 8 on the best
// instruction set, and their bits on every instruction set this machine has), SLEEF 3.5's
// deterministic u10 (what the lanes use) and u35 sincos (widths 1, 2, 4, 8 by vector extension:
// purec, SSE2, AVX, AVX-512), and std::sin/std::cos (glibc, width 1).
//
//   build/release/bench_trig [seconds_per_measurement]     (default 0.2)
//
// Prints one JSON line per candidate and width.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench/bench_trig.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>

HWY_BEFORE_NAMESPACE();
namespace trig {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <size_t N>
void HwySinCosN(const double* a, double* s, double* c, size_t n) {
  const hn::CappedTag<double, N> d;
  const size_t L = hn::Lanes(d);
  for (size_t i = 0; i + L <= n; i += L) {
    const auto v = hn::LoadU(d, a + i);
    hn::StoreU(hn::Sin(d, v), d, s + i);
    hn::StoreU(hn::Cos(d, v), d, c + i);
  }
}

// returns the lanes a vector of the asked width holds on this instruction set
int HwySinCos(int width, const double* a, double* s, double* c, size_t n) {
  switch (width) {
    case 1: HwySinCosN<1>(a, s, c, n); return static_cast<int>(hn::Lanes(hn::CappedTag<double, 1>()));
    case 2: HwySinCosN<2>(a, s, c, n); return static_cast<int>(hn::Lanes(hn::CappedTag<double, 2>()));
    case 4: HwySinCosN<4>(a, s, c, n); return static_cast<int>(hn::Lanes(hn::CappedTag<double, 4>()));
    default: HwySinCosN<8>(a, s, c, n); return static_cast<int>(hn::Lanes(hn::CappedTag<double, 8>()));
  }
}

const char* HwyTarget() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace trig
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include <chrono>

#include <immintrin.h>

#include "core/physics/sleef_decl.h"  // both families, u10 and u35

namespace trig {

HWY_EXPORT(HwySinCos);
HWY_EXPORT(HwyTarget);

using Fn = void (*)(const double*, double*, double*, size_t);
using reinit::sleef::D1x2;
using reinit::sleef::D2x2;
using reinit::sleef::D4x2;
using reinit::sleef::D8x2;

template <bool U35>
void sleef1(const double* a, double* s, double* c, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const D1x2 r = U35 ? Sleef_cinz_sincosd1_u35purec(a[i]) : Sleef_cinz_sincosd1_u10purec(a[i]);
    s[i] = r.x, c[i] = r.y;
  }
}
template <bool U35>
void sleef2(const double* a, double* s, double* c, size_t n) {
  for (size_t i = 0; i + 2 <= n; i += 2) {
    const __m128d v = _mm_loadu_pd(a + i);
    const D2x2 r = U35 ? Sleef_cinz_sincosd2_u35sse2(v) : Sleef_cinz_sincosd2_u10sse2(v);
    _mm_storeu_pd(s + i, r.x), _mm_storeu_pd(c + i, r.y);
  }
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
template <bool U35>
__attribute__((target("avx"))) void sleef4(const double* a, double* s, double* c, size_t n) {
  for (size_t i = 0; i + 4 <= n; i += 4) {
    const __m256d v = _mm256_loadu_pd(a + i);
    const D4x2 r = U35 ? Sleef_cinz_sincosd4_u35avx(v) : Sleef_cinz_sincosd4_u10avx(v);
    _mm256_storeu_pd(s + i, r.x), _mm256_storeu_pd(c + i, r.y);
  }
}
template <bool U35>
__attribute__((target("avx512f"))) void sleef8(const double* a, double* s, double* c, size_t n) {
  for (size_t i = 0; i + 8 <= n; i += 8) {
    const __m512d v = _mm512_loadu_pd(a + i);
    const D8x2 r = U35 ? Sleef_cinz_sincosd8_u35avx512fnofma(v) : Sleef_cinz_sincosd8_u10avx512fnofma(v);
    _mm512_storeu_pd(s + i, r.x), _mm512_storeu_pd(c + i, r.y);
  }
}
#pragma GCC diagnostic pop

void libm(const double* a, double* s, double* c, size_t n) {
  for (size_t i = 0; i < n; ++i) s[i] = std::sin(a[i]), c[i] = std::cos(a[i]);
}

template <int W>
void hwy_width(const double* a, double* s, double* c, size_t n) {
  HWY_DYNAMIC_DISPATCH(HwySinCos)(W, a, s, c, n);
}

// the angles of a range, a fixed pseudo-random sequence (the same on every run)
std::vector<double> angles(double lo, double hi, size_t n) {
  std::vector<double> a(n);
  unsigned long long x = 88172645463325252ull;
  for (double& v : a) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    v = lo + (hi - lo) * static_cast<double>(x >> 11) * 0x1.0p-53;
  }
  return a;
}

// |y - ref| in units of the last place of the double nearest ref
double ulps(double y, long double ref) {
  const double r = static_cast<double>(ref);
  const double ulp = std::nextafter(std::fabs(r), INFINITY) - std::fabs(r);
  return static_cast<double>(std::fabs(static_cast<long double>(y) - ref) / static_cast<long double>(ulp));
}

struct Err {
  double max = 0, mean = 0;
};

Err error_of(Fn f, const std::vector<double>& a) {
  std::vector<double> s(a.size()), c(a.size());
  f(a.data(), s.data(), c.data(), a.size());
  Err e;
  for (size_t i = 0; i < a.size(); ++i) {
    const long double x = a[i];
    const double u = std::max(ulps(s[i], sinl(x)), ulps(c[i], cosl(x)));
    e.max = std::max(e.max, u);
    e.mean += u;
  }
  e.mean /= static_cast<double>(a.size());
  return e;
}

// ns for the sin and cos of one angle
double ns_per_angle(Fn f, const std::vector<double>& a, double budget_s) {
  std::vector<double> s(a.size()), c(a.size());
  long reps = 16;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long r = 0; r < reps; ++r) f(a.data(), s.data(), c.data(), a.size());
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t > budget_s) return t * 1e9 / (static_cast<double>(reps) * static_cast<double>(a.size()));
    reps *= 2;
  }
}

bool same_bits(Fn f, Fn g, const std::vector<double>& a) {
  std::vector<double> s1(a.size()), c1(a.size()), s2(a.size()), c2(a.size());
  f(a.data(), s1.data(), c1.data(), a.size());
  g(a.data(), s2.data(), c2.data(), a.size());
  return std::memcmp(s1.data(), s2.data(), a.size() * sizeof(double)) == 0 &&
         std::memcmp(c1.data(), c2.data(), a.size() * sizeof(double)) == 0;
}

struct Candidate {
  const char* name;
  int width;
  Fn f;
  Fn width1;  // the same library at width 1 (bits compared)
};

// the candidates this machine can run
std::vector<Candidate> candidates() {
  std::vector<Candidate> out = {
      {"std::sin/cos (glibc)", 1, libm, libm},  {"hwy::Sin/Cos", 1, hwy_width<1>, hwy_width<1>},
      {"hwy::Sin/Cos", 2, hwy_width<2>, hwy_width<1>}, {"hwy::Sin/Cos", 4, hwy_width<4>, hwy_width<1>},
      {"hwy::Sin/Cos", 8, hwy_width<8>, hwy_width<1>}, {"SLEEF cinz u10", 1, sleef1<false>, sleef1<false>},
      {"SLEEF cinz u10", 2, sleef2<false>, sleef1<false>}, {"SLEEF cinz u35", 1, sleef1<true>, sleef1<true>},
      {"SLEEF cinz u35", 2, sleef2<true>, sleef1<true>}};
  if (__builtin_cpu_supports("avx")) {
    out.push_back({"SLEEF cinz u10", 4, sleef4<false>, sleef1<false>});
    out.push_back({"SLEEF cinz u35", 4, sleef4<true>, sleef1<true>});
  }
  if (__builtin_cpu_supports("avx512f")) {
    out.push_back({"SLEEF cinz u10", 8, sleef8<false>, sleef1<false>});
    out.push_back({"SLEEF cinz u35", 8, sleef8<true>, sleef1<true>});
  }
  return out;
}

// Highway's Sin/Cos at width 8 on each instruction set: do their bits agree with the best's?
void hwy_targets(const std::vector<double>& a) {
  std::vector<double> s0(a.size()), c0(a.size()), s(a.size()), c(a.size());
  const char* best = HWY_DYNAMIC_DISPATCH(HwyTarget)();
  HWY_DYNAMIC_DISPATCH(HwySinCos)(8, a.data(), s0.data(), c0.data(), a.size());
  for (const int64_t t : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(t);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
    const int lanes = HWY_DYNAMIC_DISPATCH(HwySinCos)(8, a.data(), s.data(), c.data(), a.size());
    const bool same = std::memcmp(s.data(), s0.data(), a.size() * sizeof(double)) == 0 &&
                      std::memcmp(c.data(), c0.data(), a.size() * sizeof(double)) == 0;
    std::printf("{\"library\": \"hwy::Sin/Cos\", \"target\": \"%s\", \"lanes\": %d, \"bits_equal_%s\": %s}\n",
                hwy::TargetName(t), lanes, best, same ? "true" : "false");
  }
  hwy::SetSupportedTargetsForTest(0);
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
}

}  // namespace trig

int main(int argc, char** argv) {
  using namespace trig;
  const double budget = argc > 1 ? std::atof(argv[1]) : 0.2;
  const std::vector<double> walker = angles(-M_PI, M_PI, 1 << 18), wide = angles(-1000.0, 1000.0, 1 << 18);
  const std::vector<double> timed(walker.begin(), walker.begin() + 4096);
  std::printf("{\"highway_target\": \"%s\", \"seconds_per_measurement\": %g, \"angles\": %zu}\n",
              HWY_DYNAMIC_DISPATCH(HwyTarget)(), budget, walker.size());
  for (const Candidate& c : candidates()) {
    const Err e1 = error_of(c.f, walker), e2 = error_of(c.f, wide);
    std::printf("{\"library\": \"%s\", \"width\": %d, \"ns_per_angle\": %.2f, \"ulp_max_pi\": %.3f, \"ulp_mean_pi\": %.4f, "
                "\"ulp_max_1000\": %.3f, \"ulp_mean_1000\": %.4f, \"bits_equal_width1\": %s}\n",
                c.name, c.width, ns_per_angle(c.f, timed, budget), e1.max, e1.mean, e2.max, e2.mean,
                same_bits(c.f, c.width1, walker) && same_bits(c.f, c.width1, wide) ? "true" : "false");
    std::fflush(stdout);
  }
  hwy_targets(walker);
  return 0;
}

#endif  // HWY_ONCE
