// The few SLEEF functions the lanes use: sincos with a 1-ulp bound from the deterministic
// ("cinz": no FMA, the same bits in every vector extension) family of libsleef 3.5. Declared
// here because sleef.h declares the AVX and AVX-512 ones only when the whole file is compiled
// for those extensions; the declarations carry the target so that the vector ABI is right.
// The less accurate u35 (3.5-ulp) sincos of the same family is declared beside them for
// bench/bench_trig, which compares the two; the walker uses u10 only.
#pragma once

#include <immintrin.h>

namespace reinit {
namespace sleef {
struct D1x2 {
  double x, y;
};
struct D2x2 {
  __m128d x, y;
};
struct D4x2 {
  __m256d x, y;
};
struct D8x2 {
  __m512d x, y;
};
}  // namespace sleef
}  // namespace reinit

#pragma GCC push_options
#pragma GCC target("avx512f")
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
extern "C" {
reinit::sleef::D1x2 Sleef_cinz_sincosd1_u10purec(double);
reinit::sleef::D2x2 Sleef_cinz_sincosd2_u10sse2(__m128d);
reinit::sleef::D4x2 Sleef_cinz_sincosd4_u10avx(__m256d);
reinit::sleef::D8x2 Sleef_cinz_sincosd8_u10avx512fnofma(__m512d);
reinit::sleef::D1x2 Sleef_cinz_sincosd1_u35purec(double);
reinit::sleef::D2x2 Sleef_cinz_sincosd2_u35sse2(__m128d);
reinit::sleef::D4x2 Sleef_cinz_sincosd4_u35avx(__m256d);
reinit::sleef::D8x2 Sleef_cinz_sincosd8_u35avx512fnofma(__m512d);
}
#pragma GCC diagnostic pop
#pragma GCC pop_options

namespace reinit {
// sin and cos of one angle, the bits of every width of the lanes (core/physics/lanes.h)
inline void sincos1(double a, double& s, double& c) {
  const sleef::D1x2 r = Sleef_cinz_sincosd1_u10purec(a);
  s = r.x;
  c = r.y;
}
}  // namespace reinit
