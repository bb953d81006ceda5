// Deterministic generator: reproducibility and first moments.
#include "hilbench/plant/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hilbench::plant {
namespace {

TEST(Random, SameSeedSameSequenceDifferentSeedDiffers) {
  RandomState a = seed_random(42);
  RandomState b = seed_random(42);
  RandomState c = seed_random(43);
  int differences = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t va = next_u64(a);
    EXPECT_EQ(va, next_u64(b));
    differences += va != next_u64(c) ? 1 : 0;
  }
  EXPECT_GT(differences, 990);
}

TEST(Random, UniformInUnitIntervalWithMeanHalf) {
  RandomState r = seed_random(1);
  double sum = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double u = uniform01(r);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / kN, 0.5, 0.005);
}

TEST(Random, StandardNormalMoments) {
  RandomState r = seed_random(7);
  double sum = 0.0;
  double sum_sq = 0.0;
  constexpr int kN = 400000;
  for (int i = 0; i < kN; ++i) {
    const double z = standard_normal(r);
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum_sq += z * z;
  }
  const double mean = sum / kN;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum_sq / kN - mean * mean), 1.0, 0.01);
}

TEST(Random, BoxMullerCachesTheSpare) {
  RandomState r = seed_random(9);
  EXPECT_FALSE(r.has_spare_normal);
  standard_normal(r);
  EXPECT_TRUE(r.has_spare_normal);
  const double spare = r.spare_normal;
  EXPECT_EQ(standard_normal(r), spare);
  EXPECT_FALSE(r.has_spare_normal);
}

}  // namespace
}  // namespace hilbench::plant
