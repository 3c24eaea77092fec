#include "sweep/sampling/sobol.h"

#include <array>
#include <cstddef>

#include "core/model/counter_rng.h"

namespace reinit {

namespace {

// Joe and Kuo's table (new-joe-kuo-6.21201), dimensions 2..21: degree s, coefficients a of
// the primitive polynomial (its inner bits), initial direction numbers m_1..m_s
struct DirectionRow {
  int s;
  unsigned a;
  unsigned m[7];
};
constexpr DirectionRow kJoeKuo[kSobolDims - 1] = {
    {1, 0, {1}},           {2, 1, {1, 3}},          {3, 1, {1, 3, 1}},         {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},  {4, 4, {1, 3, 5, 13}},   {5, 2, {1, 1, 5, 5, 17}},  {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}}, {5, 11, {1, 1, 5, 1, 1}}, {5, 13, {1, 1, 1, 3, 11}}, {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},    {6, 13, {1, 1, 1, 15, 21, 21}}, {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},   {6, 22, {1, 3, 1, 15, 13, 25}}, {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}}, {7, 4, {1, 3, 7, 13, 13, 15, 69}},
};

using Directions = std::array<std::array<std::uint32_t, 32>, kSobolDims>;

// v[d][k] = m_{k+1} 2^(31-k): the recurrence of Bratley and Fox with Joe and Kuo's numbers
Directions make_directions() {
  Directions v{};
  for (int k = 0; k < 32; ++k) v[0][static_cast<std::size_t>(k)] = 1u << (31 - k);  // van der Corput
  for (int d = 1; d < kSobolDims; ++d) {
    const DirectionRow& r = kJoeKuo[d - 1];
    auto& w = v[static_cast<std::size_t>(d)];
    for (int k = 0; k < r.s && k < 32; ++k) w[static_cast<std::size_t>(k)] = r.m[k] << (31 - k);
    for (int k = r.s; k < 32; ++k) {
      std::uint32_t x = w[static_cast<std::size_t>(k - r.s)];
      x ^= x >> r.s;
      for (int j = 1; j < r.s; ++j)
        if ((r.a >> (r.s - 1 - j)) & 1u) x ^= w[static_cast<std::size_t>(k - j)];
      w[static_cast<std::size_t>(k)] = x;
    }
  }
  return v;
}

const Directions& directions() {
  static const Directions v = make_directions();
  return v;
}

std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

}  // namespace

std::uint32_t sobol_u32(std::uint64_t i, int d) {
  const auto& w = directions()[static_cast<std::size_t>(d)];
  std::uint64_t g = i ^ (i >> 1);  // Gray code: point i is the XOR of the directions of its bits
  std::uint32_t x = 0;
  for (std::size_t k = 0; g != 0 && k < 32; ++k, g >>= 1)
    if (g & 1u) x ^= w[k];
  return x;
}

std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  x = reverse_bits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits(x);
}

double sobol_unit(std::uint64_t i, int d, std::uint64_t seed) {
  const auto key = static_cast<std::uint32_t>(counter_u64(seed, static_cast<std::uint64_t>(d), 0) >> 32);
  return (static_cast<double>(owen_scramble(sobol_u32(i, d), key)) + 0.5) * (1.0 / 4294967296.0);
}

}  // namespace reinit
