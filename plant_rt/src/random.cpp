// xoshiro256** (Blackman & Vigna) seeded by splitmix64; normals by Box-Muller with the second
// value of each pair cached. Only integer arithmetic and std::log/sqrt/cos/sin, so a seed gives
// the same sequence on every standard library.
#include "hilbench/plant/random.hpp"

#include <cmath>
#include <numbers>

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
  if (state.has_spare_normal) {
    state.has_spare_normal = false;
    return state.spare_normal;
  }
  // Marsaglia's polar method: a uniform point in the unit disc (accepted with probability
  // pi/4) gives two independent normals with one log and one sqrt and no trigonometry.
  double x = 0.0;
  double y = 0.0;
  double r2 = 0.0;
  do {
    x = 2.0 * uniform01(state) - 1.0;
    y = 2.0 * uniform01(state) - 1.0;
    r2 = x * x + y * y;
  } while (r2 >= 1.0 || r2 == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(r2) / r2);
  state.spare_normal = y * scale;
  state.has_spare_normal = true;
  return x * scale;
}

}  // namespace hilbench::plant
