#pragma once
// Deterministic pseudo-random numbers: xoshiro256** seeded by splitmix64, Gaussian by the
// ziggurat method (see random.cpp).
// Written here (not <random> distributions) so that the same seed gives the same run bit for bit
// on every standard library. Plain state, no allocation.
#include <cstdint>

namespace hilbench::plant {

struct RandomState {
  std::uint64_t s[4] = {0, 0, 0, 0};
};

RandomState seed_random(std::uint64_t seed);
std::uint64_t next_u64(RandomState& state);
double uniform01(RandomState& state);        ///< in [0, 1)
double standard_normal(RandomState& state);  ///< N(0, 1)

}  // namespace hilbench::plant
