// xoshiro256** (Blackman & Vigna) seeded by splitmix64; normals by the ziggurat method of
// Marsaglia & Tsang (2000) with 128 layers: ~98.8 % of draws cost one random word, a table
// lookup, a compare and a multiply; the rest fall back to exact rejection sampling of the wedge
// or the tail. Only integer arithmetic and std::exp/log/sqrt, so a seed gives the same sequence
// wherever the same libm is used.
#include "hilbench/plant/random.hpp"

#include <array>
#include <cmath>

namespace hilbench::plant {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  x += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = x;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// Ziggurat tables for the half-normal f(x) = exp(-x^2 / 2): 128 layers of equal area v, the
// base layer ending in the tail beyond r. For layer i, x[i] is its right edge, k[i] the integer
// threshold below which a draw is inside the layer's rectangle for certain, w[i] = x[i] / 2^31
// maps a signed 32-bit draw to x, f[i] = f(x[i]).
constexpr int kLayers = 128;
constexpr double kTailStart = 3.442619855899;       // r
constexpr double kLayerArea = 9.91256303526217e-3;  // v
constexpr double kTwoTo31 = 2147483648.0;

struct ZigguratTables {
  std::array<std::uint32_t, kLayers> k{};
  std::array<double, kLayers> w{};
  std::array<double, kLayers> f{};
};

ZigguratTables make_ziggurat_tables() {
  ZigguratTables t;
  double x = kTailStart;
  double previous_x = x;
  const double q = kLayerArea / std::exp(-0.5 * x * x);
  t.k[0] = static_cast<std::uint32_t>((x / q) * kTwoTo31);
  t.k[1] = 0;
  t.w[0] = q / kTwoTo31;
  t.w[kLayers - 1] = x / kTwoTo31;
  t.f[0] = 1.0;
  t.f[kLayers - 1] = std::exp(-0.5 * x * x);
  for (int i = kLayers - 2; i >= 1; --i) {
    x = std::sqrt(-2.0 * std::log(kLayerArea / x + std::exp(-0.5 * x * x)));
    t.k[i + 1] = static_cast<std::uint32_t>((x / previous_x) * kTwoTo31);
    previous_x = x;
    t.f[i] = std::exp(-0.5 * x * x);
    t.w[i] = x / kTwoTo31;
  }
  return t;
}

const ZigguratTables kZiggurat = make_ziggurat_tables();

// The slow path: the draw fell outside layer i's certain rectangle.
double ziggurat_fallback(RandomState& state, std::int32_t draw, int layer) {
  for (;;) {
    const double x = draw * kZiggurat.w[layer];
    if (layer == 0) {  // the tail beyond r, by Marsaglia's exponential rejection
      double tail_x = 0.0;
      double tail_y = 0.0;
      do {
        tail_x = -std::log(1.0 - uniform01(state)) / kTailStart;
        tail_y = -std::log(1.0 - uniform01(state));
      } while (tail_y + tail_y < tail_x * tail_x);
      return draw > 0 ? kTailStart + tail_x : -kTailStart - tail_x;
    }
    // The wedge between the rectangle and the curve: accept under the curve.
    if (kZiggurat.f[layer] + uniform01(state) * (kZiggurat.f[layer - 1] - kZiggurat.f[layer]) <
        std::exp(-0.5 * x * x)) {
      return x;
    }
    const std::uint64_t bits = next_u64(state);
    draw = static_cast<std::int32_t>(bits >> 32);
    layer = static_cast<int>(bits & (kLayers - 1));
    if (static_cast<std::uint32_t>(draw < 0 ? -static_cast<std::int64_t>(draw) : draw) <
        kZiggurat.k[layer]) {
      return draw * kZiggurat.w[layer];
    }
  }
}

}  // namespace

RandomState seed_random(std::uint64_t seed) {
  // splitmix64 never yields four zero words, so the xoshiro state is always valid.
  RandomState state;
  std::uint64_t x = seed;
  for (auto& word : state.s) word = splitmix64(x);
  return state;
}

std::uint64_t next_u64(RandomState& state) {
  auto& s = state.s;
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double uniform01(RandomState& state) {
  // Top 53 bits as a multiple of 2^-53: exactly representable, in [0, 1).
  return static_cast<double>(next_u64(state) >> 11) * 0x1.0p-53;
}

double standard_normal(RandomState& state) {
  // One 64-bit word: the high 32 bits are the signed abscissa, the low 7 bits the layer (kept
  // apart so that layer and sign are not correlated).
  const std::uint64_t bits = next_u64(state);
  const auto draw = static_cast<std::int32_t>(bits >> 32);
  const int layer = static_cast<int>(bits & (kLayers - 1));
  const auto magnitude =
      static_cast<std::uint32_t>(draw < 0 ? -static_cast<std::int64_t>(draw) : draw);
  if (magnitude < kZiggurat.k[layer]) return draw * kZiggurat.w[layer];
  return ziggurat_fallback(state, draw, layer);
}

}  // namespace hilbench::plant
