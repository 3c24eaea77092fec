// Counter-based random numbers: draw k of stream s under seed S is a pure function of
// (S, s, k), so a sampled cell gets the same numbers whatever thread or shard computes it and in
// whatever order. Built on SplitMix64 (Steele, Lea and Flood 2014): its k-th output from state
// x0 is mix(x0 + k * gamma), a counter-based generator by design.
// Used by sampled sweeps only: a cell's draws ("method": "random", sweep/sampling/sample.cpp) and the
// Sobol scrambling keys (sweep/sampling/sobol.cpp). The push process of `reinit mfpt` draws from
// Philox4x32-10 instead (core/model/philox.h, core/model/push_process.cpp). The two stay apart on purpose:
// each fixes the numbers of its recorded outputs (sampled maps; mfpt records), and moving
// either onto the other generator would change every one of them.
#pragma once

#include <cstdint>

namespace reinit {

inline constexpr std::uint64_t kSplitMixGamma = 0x9e3779b97f4a7c15ull;

// SplitMix64's output function (a bijection of 64-bit words)
inline constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// the k-th output (k = 1, 2, ...) of SplitMix64 seeded with state x0, without the k - 1 before
inline constexpr std::uint64_t splitmix64_at(std::uint64_t x0, std::uint64_t k) {
  return splitmix64_mix(x0 + k * kSplitMixGamma);
}

// draw `index` (0, 1, ...) of stream `stream` under `seed`: output index + 1 of SplitMix64
// seeded with the stream's key, which is output stream + 1 of SplitMix64 seeded with seed
inline constexpr std::uint64_t counter_u64(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return splitmix64_at(splitmix64_at(seed, stream + 1), index + 1);
}

// the top 52 bits as a double strictly inside (0, 1): (m + 1/2) / 2^52, exact (2^-53 to 1 - 2^-53)
inline constexpr double unit_open(std::uint64_t bits) {
  return (static_cast<double>(bits >> 12) + 0.5) * (1.0 / 4503599627370496.0);
}

}  // namespace reinit
