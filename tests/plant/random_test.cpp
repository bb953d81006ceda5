// Deterministic generator: reproducibility and first moments.
#include "hilbench/plant/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>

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

// The ziggurat's shape, not only its first two moments: the empirical CDF against Phi at points
// across the body and into the tail (beyond r = 3.44, the tail sampler), and the kurtosis.
TEST(Random, StandardNormalMatchesTheGaussianShape) {
  RandomState r = seed_random(11);
  constexpr int kN = 1000000;
  const double points[] = {-3.6, -3.0, -2.0, -1.0, -0.5, 0.0, 0.3, 1.0, 2.0, 3.0, 3.6};
  int below[std::size(points)] = {};
  double sum_fourth = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double z = standard_normal(r);
    sum_fourth += z * z * z * z;
    for (std::size_t p = 0; p < std::size(points); ++p) below[p] += z < points[p] ? 1 : 0;
  }
  for (std::size_t p = 0; p < std::size(points); ++p) {
    const double phi = 0.5 * std::erfc(-points[p] / std::sqrt(2.0));
    const double empirical = static_cast<double>(below[p]) / kN;
    // Binomial standard error sqrt(phi (1 - phi) / N) <= 5e-4; allow 5 of them.
    EXPECT_NEAR(empirical, phi, 5.0 * std::sqrt(phi * (1.0 - phi) / kN) + 1e-6) << points[p];
  }
  EXPECT_NEAR(sum_fourth / kN, 3.0, 0.05);
}

}  // namespace
}  // namespace hilbench::plant
