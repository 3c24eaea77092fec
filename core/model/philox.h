// Philox4x32-10, the counter-based generator of Salmon et al., "Parallel random numbers: as easy
// as 1, 2, 3" (SC'11, Random123): a pure function of a 128-bit counter and a 64-bit key, so a
// draw depends only on where it is asked for (seed, realisation, BSP, slot), never on the thread
// or the order in which draws are made. Checked against Random123's known-answer vectors
// (tests/push_process_test.cpp).
// Used by the random push process only (core/model/push_process.cpp, process_uniform: every draw of
// `reinit mfpt` and of a scenario's push_process). Sampled sweeps draw from SplitMix64 instead
// (core/model/counter_rng.h); merging the two would change every mfpt record or every sampled map.
#pragma once

#include <array>
#include <cstdint>

namespace reinit {

using PhiloxCounter = std::array<std::uint32_t, 4>;
using PhiloxKey = std::array<std::uint32_t, 2>;

inline PhiloxCounter philox4x32_10(PhiloxCounter c, PhiloxKey k) {
  constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;  // round multipliers
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;  // Weyl key increments
  for (int round = 0; round < 10; ++round) {
    if (round > 0) k = {k[0] + kW0, k[1] + kW1};
    const std::uint64_t p0 = static_cast<std::uint64_t>(kM0) * c[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kM1) * c[2];
    c = {static_cast<std::uint32_t>(p1 >> 32) ^ c[1] ^ k[0], static_cast<std::uint32_t>(p1),
         static_cast<std::uint32_t>(p0 >> 32) ^ c[3] ^ k[1], static_cast<std::uint32_t>(p0)};
  }
  return c;
}

// a double in the open interval (0, 1) from the first two words (53 random bits, offset by half
// an ulp so that neither end is reached: log and inverse-CDF transforms stay finite)
inline double philox_uniform(const PhiloxCounter& r) {
  const std::uint64_t bits = ((static_cast<std::uint64_t>(r[0]) << 32) | r[1]) >> 11;
  return (static_cast<double>(bits) + 0.5) * (1.0 / 9007199254740992.0);
}

}  // namespace reinit
