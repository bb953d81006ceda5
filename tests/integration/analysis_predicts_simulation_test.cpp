// `hilbench analyze` (linear sampled-data model with the motor lag) and the nonlinear lockstep
// simulation agree on which controller settings are unstable: f_l = 1000, f_s = 200 at 1 kHz is
// stable with Tustin and unstable with ZOH (and with forward Euler at 500 Hz); the simulation of
// the unstable settings ends in permanent saturation and large errors, the stable one does not.
#include <gtest/gtest.h>

#include "hilbench/controller/sampled_data_analysis.hpp"
#include "integration_helpers.hpp"

namespace hilbench::server {
namespace {

struct Setting {
  const char* discretization;
  const char* rate_hz;
  bool stable;
};

bool analysis_says_stable(const BenchConfig& config) {
  controller::SampledDataOptions options;
  options.actuator_time_constant_s = config.vehicle.rotor.motor_time_constant_s;
  return controller::analyze_at_configured_rate(config.attitude, options).stable_everywhere();
}

TEST(AnalysisPredictsSimulation, StableAndUnstableSettingsBehaveAsPredicted) {
  for (const Setting s : {Setting{"tustin", "1000", true}, Setting{"zoh", "1000", false},
                          Setting{"euler", "500", false}}) {
    const BenchConfig config = testing::paper_run_config(
        "d_rc_large_delta_plus", {std::string("controller.discretization=") + s.discretization,
                                  std::string("controller.rate_hz=") + s.rate_hz});
    EXPECT_EQ(analysis_says_stable(config), s.stable) << s.discretization << " " << s.rate_hz;
    const RunMetrics m = run_lockstep(config, false).metrics;
    const double settled_s = m.simulated_time_s - config.settle_time_s;
    if (s.stable) {
      EXPECT_LT(m.saturation_time_s, 0.05 * settled_s) << s.discretization;
      for (int axis = 0; axis < 3; ++axis) EXPECT_LT(m.axes[axis].max_abs_error_deg, 1.0);
    } else {
      EXPECT_GT(m.saturation_time_s, 0.5 * settled_s) << s.discretization;
      EXPECT_GT(m.axes[0].max_abs_error_deg, 5.0) << s.discretization;
    }
  }
}

}  // namespace
}  // namespace hilbench::server
