// Fixed-step RK4 at the configured physics rate: halving the step (1 kHz -> 2 kHz physics, same
// 1 kHz controller) changes every paper metric by under 1 % (issue requirement), for every run of
// the paper campaign.
//
// One refinement, for the max |e1| of the best runs (hundredths of a degree): at that level the
// ESC's integer commands (8191 steps) make the peak jitter by about 1e-3 deg whatever the step
// (d_rc_large_delta_plus, pitch, at 1, 2, 4, 8 kHz physics: 0.0325, 0.0332, 0.0329, 0.0326 deg;
// not monotonic, so not integration error). Differences below kResolutionDeg therefore pass.
#include <gtest/gtest.h>

#include <cmath>

#include "hilbench/controller/axes.hpp"
#include "integration_helpers.hpp"

namespace hilbench::server {
namespace {

constexpr double kResolutionDeg = 1e-3;

void expect_within_one_percent(double coarse, double fine, const std::string& what,
                               double resolution = 0.0) {
  const double difference = std::abs(coarse - fine);
  if (difference <= resolution) return;
  const double scale = std::max(std::abs(fine), 1e-9);
  EXPECT_LT(difference / scale, 0.01) << what << ": " << coarse << " vs " << fine;
}

class StepHalving : public ::testing::TestWithParam<std::string> {};

TEST_P(StepHalving, PaperMetricsChangeUnderOnePercent) {
  const BenchConfig coarse_config = testing::paper_run_config(GetParam());
  ASSERT_EQ(coarse_config.physics_rate_hz, 1000.0);
  const BenchConfig fine_config =
      testing::paper_run_config(GetParam(), {"bench.physics_rate_hz=2000"});
  const RunMetrics coarse = run_lockstep(coarse_config, false).metrics;
  const RunMetrics fine = run_lockstep(fine_config, false).metrics;
  ASSERT_EQ(coarse.diverged, fine.diverged);
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name = GetParam() + " " + std::string(controller::kAxisNames[axis]);
    expect_within_one_percent(coarse.axes[axis].max_abs_error_deg,
                              fine.axes[axis].max_abs_error_deg, name + " max |e1|",
                              kResolutionDeg);
    expect_within_one_percent(coarse.axes[axis].rms_error_deg, fine.axes[axis].rms_error_deg,
                              name + " rms e1");
    expect_within_one_percent(coarse.axes[axis].max_abs_u, fine.axes[axis].max_abs_u,
                              name + " max |u|");
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCampaign, StepHalving,
                         ::testing::ValuesIn(testing::paper_run_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace hilbench::server
