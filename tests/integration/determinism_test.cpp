// Same seed, same run, bit for bit (time series and metrics); another seed, another run. Uses the
// hover experiment, where every random process (IMU and magnetometer noise, bias walks) is on.
#include <gtest/gtest.h>

#include <cstring>

#include "integration_helpers.hpp"

namespace hilbench::server {
namespace {

bool same_bits(const LogRow& a, const LogRow& b) {
  // LogRow is plain data without padding between its doubles/ints that matters for equality of
  // the fields we compare one by one.
  auto eq = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return eq(a.time_s, b.time_s) && eq(a.reference_deg, b.reference_deg) &&
         eq(a.angle_deg, b.angle_deg) && eq(a.estimated_angle_deg, b.estimated_angle_deg) &&
         eq(a.u, b.u) && eq(a.u_no, b.u_no) && eq(a.u_rc, b.u_rc) && eq(a.u_applied, b.u_applied) &&
         a.esc_command == b.esc_command && eq(a.altitude_m, b.altitude_m) &&
         eq(a.thrust_n, b.thrust_n);
}

TEST(Determinism, SameSeedGivesTheSameRunBitForBit) {
  const BenchConfig config =
      testing::paper_run_config("e_hover_experiment", {"bench.duration_s=8"});
  const RunResult first = run_lockstep(config, true);
  const RunResult second = run_lockstep(config, true);
  ASSERT_EQ(first.log.size(), second.log.size());
  ASSERT_GT(first.log.size(), 100u);
  for (std::size_t i = 0; i < first.log.size(); ++i) {
    ASSERT_TRUE(same_bits(first.log[i], second.log[i])) << "row " << i;
  }
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(
        std::memcmp(&first.metrics.axes[axis], &second.metrics.axes[axis], sizeof(AxisMetrics)), 0);
  }
}

TEST(Determinism, AnotherSeedGivesAnotherRun) {
  const BenchConfig a = testing::paper_run_config("e_hover_experiment", {"bench.duration_s=8"});
  const BenchConfig b =
      testing::paper_run_config("e_hover_experiment", {"bench.duration_s=8", "bench.seed=2"});
  const RunResult ra = run_lockstep(a, true);
  const RunResult rb = run_lockstep(b, true);
  EXPECT_NE(ra.metrics.axes[0].rms_error_deg, rb.metrics.axes[0].rms_error_deg);
  EXPECT_NE(ra.log.back().estimated_angle_deg, rb.log.back().estimated_angle_deg);
}

}  // namespace
}  // namespace hilbench::server
