// reference_at: the pilot's reference between its 50 Hz samples, as the runner joins it to the
// 250 Hz vehicle_state.
#include "hilbench/server/campaign/run_telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hilbench::server::campaign {
namespace {

TEST(ReferenceAt, NothingBeforeTheFirstSampleThenTheLineBetweenSamplesThenTheLast) {
  const std::vector<ReferencePoint> s = {{1.00, {0.0, 10.0, 5.0}, 2.0},
                                         {1.02, {1.0, 8.0, 7.0}, 3.0}};
  std::size_t cursor = 0;
  EXPECT_FALSE(reference_at(s, 0.99, cursor).has_value());
  const auto at_first = reference_at(s, 1.00, cursor);
  ASSERT_TRUE(at_first.has_value());
  EXPECT_DOUBLE_EQ(at_first->reference_deg[0], 0.0);
  const auto quarter = reference_at(s, 1.005, cursor);
  ASSERT_TRUE(quarter.has_value());
  EXPECT_NEAR(quarter->reference_deg[0], 0.25, 1e-9);
  EXPECT_NEAR(quarter->reference_deg[1], 9.5, 1e-9);
  EXPECT_NEAR(quarter->reference_deg[2], 5.5, 1e-9);
  EXPECT_NEAR(quarter->altitude_m, 2.25, 1e-9);
  const auto after = reference_at(s, 5.0, cursor);
  ASSERT_TRUE(after.has_value());
  EXPECT_DOUBLE_EQ(after->reference_deg[1], 8.0);  // held
}

TEST(ReferenceAt, YawGoesTheShorterWayRound) {
  const std::vector<ReferencePoint> s = {{0.0, {0, 0, 178.0}, 0}, {0.02, {0, 0, -178.0}, 0}};
  std::size_t cursor = 0;
  EXPECT_NEAR(reference_at(s, 0.005, cursor)->reference_deg[2], 179.0, 1e-9);
  EXPECT_NEAR(reference_at(s, 0.010, cursor)->reference_deg[2], 180.0, 1e-9);
  EXPECT_NEAR(reference_at(s, 0.015, cursor)->reference_deg[2], -179.0, 1e-9);
}

TEST(ReferenceAt, NoLineAcrossAProgramChange) {
  // Step k holds 0 until its end at 2.01 s, step k + 1 holds 5 from there; the RC samples at
  // 2.00 and 2.02 straddle the change.
  const std::vector<ReferencePoint> s = {{2.00, {0, 0, 0}, 1}, {2.02, {5, 0, 0}, 1}};
  const std::vector<double> breaks = {2.01};
  std::size_t cursor = 0;
  EXPECT_DOUBLE_EQ(reference_at(s, 2.004, cursor, breaks)->reference_deg[0], 0.0);
  EXPECT_DOUBLE_EQ(reference_at(s, 2.008, cursor, breaks)->reference_deg[0], 0.0);
  EXPECT_DOUBLE_EQ(reference_at(s, 2.012, cursor, breaks)->reference_deg[0], 5.0);
  cursor = 0;  // without the break: the line
  EXPECT_NEAR(reference_at(s, 2.008, cursor)->reference_deg[0], 2.0, 1e-9);
}

TEST(ReferenceAt, ASineBetweenSamplesAndAcrossALostOneIsFollowedNotHeld) {
  // The paper's yaw reference, 20 deg sin(0.5 t), sampled at 50 Hz with 0.4 s of samples lost:
  // at 250 Hz the line stays within r'' dt^2 / 8 of it, where holding the sample before is
  // late by up to 20 ms (0.2 deg) and by the whole gap (4 deg) across the loss.
  auto yaw = [](double t) { return 20.0 * std::sin(0.5 * t); };
  std::vector<ReferencePoint> s;
  for (int k = 0; k <= 250; ++k) {
    const double t = 0.02 * k;
    if (t > 2.0 && t < 2.4) continue;
    s.push_back({t, {0, 0, yaw(t)}, 0});
  }
  std::size_t cursor = 0;
  double worst = 0.0;
  for (int i = 0; i <= 1250; ++i) {
    const double t = 0.004 * i;
    worst = std::max(worst, std::abs(reference_at(s, t, cursor)->reference_deg[2] - yaw(t)));
  }
  // Across the 0.42 s gap: 20 * 0.25 * 0.42^2 / 8 = 0.11 deg at most.
  EXPECT_LT(worst, 0.12);
}

}  // namespace
}  // namespace hilbench::server::campaign
