// Start on the ground, rotors stopped: the thrust channel takes off along its 1 m/s ramp and holds
// the reference altitude while the attitude loop flies on the estimator.
#include <gtest/gtest.h>

#include "integration_helpers.hpp"

namespace hilbench::server {
namespace {

TEST(GroundStart, TakesOffAndHoldsTheReferenceAltitude) {
  ConfigTree tree = load_config_dir(testing::kConfigDir);
  for (const char* assignment :
       {"bench.start=ground", "controller.feedback=estimator", "bench.duration_s=20",
        "bench.settle_time_s=12", "disturbance.sine.pitch.amplitude_rad_s2=0",
        "disturbance.sine.roll.amplitude_rad_s2=0", "disturbance.sine.yaw.amplitude_rad_s2=0",
        "reference.pitch.amplitude_deg=0", "reference.roll.amplitude_deg=0",
        "reference.yaw.amplitude_deg=0", "reference.altitude_m=10"}) {
    tree.apply_assignment(assignment, "test");
  }
  const RunResult result = run_lockstep(build_bench_config(tree), true);
  ASSERT_FALSE(result.metrics.diverged);
  ASSERT_FALSE(result.log.empty());
  EXPECT_EQ(result.log.front().altitude_m, 0.0);  // it really started on the ground
  for (const LogRow& row : result.log) EXPECT_GE(row.altitude_m, -1e-9) << row.time_s;
  // Halfway up the ramp after 5 s, at 10 m from 12 s on.
  const LogRow& at_5s = result.log[static_cast<std::size_t>(5.0 * 200)];
  EXPECT_NEAR(at_5s.altitude_m, 5.0, 0.5);
  EXPECT_LT(result.metrics.max_abs_altitude_error_m, 0.2);
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(result.metrics.axes[axis].max_abs_error_deg, 1.0);
}

}  // namespace
}  // namespace hilbench::server
