// The Sobol low-discrepancy sequence in base 2, point by point: point i of dimension d is a
// pure function of (i, d) (the Gray-code order of Antonov and Saleev, as Joe and Kuo's
// generator and scipy.stats.qmc.Sobol give them), with the direction numbers of Joe and Kuo
// (2008, new-joe-kuo-6.21201) for the first kSobolDims dimensions, embedded. A sampled sweep
// scrambles each dimension with a seeded nested uniform (Owen-style) scramble.
#pragma once

#include <cstdint>

namespace reinit {

inline constexpr int kSobolDims = 21;

// point i of dimension d (0-based, d < kSobolDims) as a 32-bit fraction: the point is x / 2^32
std::uint32_t sobol_u32(std::uint64_t i, int d);

// a nested uniform scramble of a 32-bit fraction keyed by seed (Burley 2020, "Practical
// hash-based Owen scrambling": bit reversal around the Laine-Karras permutation)
std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed);

// point i of dimension d, scrambled by seed, strictly inside (0, 1): (x + 1/2) / 2^32
double sobol_unit(std::uint64_t i, int d, std::uint64_t seed);

}  // namespace reinit
