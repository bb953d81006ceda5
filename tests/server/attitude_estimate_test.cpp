// hilbench.debug.AttitudeEstimate end to end on the in-process bus: hexa-fc's node sends the
// attitude its controller was fed after each step, the bench keeps the latest in its telemetry
// (fresh for kFcEstimateMaxAge_ns of bench time, forgotten at RESET and at a controller
// restart), and can.attitude_estimate false sends none.
#include "hilbench/can/nodes/attitude_estimate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "realtime_bench_harness.hpp"
#include "server_test_support.hpp"

namespace hilbench::server {
namespace {

using testing::kConfigDir;
constexpr double kDegPerRad = 180.0 / M_PI;
// The message's rounding (half a unit of 1e-4 rad), in degrees, and a little for the sums.
constexpr double kRoundingDeg = 0.5e-4 * kDegPerRad + 1e-9;

RealtimeBenchOptions publishing() {
  RealtimeBenchOptions o;
  o.publish = true;
  o.tap_frames = true;  // the CAN log, for the frame count
  return o;
}

class AttitudeEstimateTest : public ::testing::Test {
 protected:
  void make(bool send_estimate = true) {
    config_ = build_bench_config(load_config_dir(kConfigDir));
    config_.can.attitude_estimate = send_estimate;
    h_ = std::make_unique<testing::InprocBench>(config_, publishing(), true);
  }
  std::uint64_t ticks_of(double s) const {
    return static_cast<std::uint64_t>(std::llround(s * config_.physics_rate_hz));
  }
  /// Ticks until a new telemetry sample arrives; returns the estimate the node had computed by
  /// the tick before it (the frames of a step reach the bench before its next tick).
  Eigen::Vector3d tick_to_next_sample() {
    Eigen::Vector3d before = h_->fc()->attitude_estimate_rad();
    for (int i = 0; i < 1000; ++i) {
      const std::uint64_t count = h_->telemetry_count();
      h_->tick();
      if (h_->telemetry_count() != count) return before;
      before = h_->fc()->attitude_estimate_rad();
    }
    ADD_FAILURE() << "no telemetry sample in 1000 ticks";
    return before;
  }
  void post(BenchCommand c) {
    c.id = ++id_;
    ASSERT_TRUE(h_->bench().commands().try_push(c));
  }

  BenchConfig config_;
  std::unique_ptr<testing::InprocBench> h_;
  std::uint32_t id_ = 0;
};

TEST_F(AttitudeEstimateTest, TelemetryCarriesTheControllersEstimateNotTheTruth) {
  make();
  BenchCommand hover;  // level, heading 0, at 10 m
  hover.kind = BenchCommandKind::kSetReference;
  hover.values = {0.0, 0.0, 0.0, 10.0};
  post(hover);
  h_->ticks(ticks_of(8.0));  // off the stand, hovering (the default references are sines)
  ASSERT_TRUE(h_->fc()->armed());
  ASSERT_FALSE(h_->telemetry().on_test_stand);
  double max_diff_deg[3] = {0, 0, 0};
  double max_truth_gap_deg[3] = {0, 0, 0};
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector3d node_rad = tick_to_next_sample();
    const TelemetrySample& s = h_->telemetry();
    ASSERT_TRUE(s.have_fc_estimate);
    for (int i = 0; i < 3; ++i) {
      max_diff_deg[i] =
          std::max(max_diff_deg[i], std::abs(s.fc_estimate_deg[i] - node_rad[i] * kDegPerRad));
      max_truth_gap_deg[i] =
          std::max(max_truth_gap_deg[i], std::abs(s.fc_estimate_deg[i] - s.euler_deg[i]));
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(max_diff_deg[i], kRoundingDeg) << "axis " << i << ": what the node computed";
    // The Mahony estimator's own error: there, and small in a hover.
    EXPECT_GT(max_truth_gap_deg[i], kRoundingDeg) << "axis " << i << " equals the truth";
    EXPECT_LT(max_truth_gap_deg[i], 1.0) << "axis " << i;
  }
  std::printf(
      "estimate vs node: max %.5f %.5f %.5f deg; estimate vs truth: max %.4f %.4f %.4f deg\n",
      max_diff_deg[0], max_diff_deg[1], max_diff_deg[2], max_truth_gap_deg[0], max_truth_gap_deg[1],
      max_truth_gap_deg[2]);
  EXPECT_GT(h_->fc()->counters().attitude_estimates_sent, ticks_of(3.0));
}

TEST_F(AttitudeEstimateTest, GoesStaleWhenTheControllerStopsAndFreshAgainWhenItGoesOn) {
  make();
  h_->ticks(ticks_of(2.0));
  ASSERT_TRUE(h_->telemetry().have_fc_estimate);
  h_->set_fc_running(false);
  const std::int64_t stopped_ns = h_->telemetry().sim_ns;
  // Still the last one up to kFcEstimateMaxAge_ns after it arrived, then none.
  while (h_->telemetry().sim_ns - stopped_ns < kFcEstimateMaxAge_ns - 20'000'000) {
    tick_to_next_sample();
    ASSERT_TRUE(h_->telemetry().have_fc_estimate) << h_->telemetry().sim_ns - stopped_ns;
  }
  h_->ticks(ticks_of(0.15));
  tick_to_next_sample();
  const TelemetrySample& s = h_->telemetry();
  EXPECT_FALSE(s.have_fc_estimate);
  EXPECT_EQ(s.fc_estimate_deg[0], 0.0);
  EXPECT_EQ(s.fc_estimate_deg[1], 0.0);
  EXPECT_EQ(s.fc_estimate_deg[2], 0.0);
  h_->set_fc_running(true);
  h_->ticks(ticks_of(0.05));
  const Eigen::Vector3d node_rad = tick_to_next_sample();
  ASSERT_TRUE(h_->telemetry().have_fc_estimate);
  EXPECT_NEAR(h_->telemetry().fc_estimate_deg[0], node_rad[0] * kDegPerRad, kRoundingDeg);
}

TEST_F(AttitudeEstimateTest, ResetForgetsTheEstimateAtOnce) {
  make();
  h_->ticks(ticks_of(2.0));
  ASSERT_TRUE(h_->telemetry().have_fc_estimate);
  h_->set_fc_running(false);  // nothing new arrives: only RESET can clear it this soon
  BenchCommand reset;
  reset.kind = BenchCommandKind::kReset;
  post(reset);
  tick_to_next_sample();
  EXPECT_FALSE(h_->telemetry().have_fc_estimate);
  EXPECT_LT(h_->telemetry().sim_ns, 2'000'000'000 + kFcEstimateMaxAge_ns);
}

TEST_F(AttitudeEstimateTest, AfterARestartOnlyTheRestartedEstimatorCounts) {
  make();
  h_->ticks(ticks_of(3.0));
  ASSERT_TRUE(h_->telemetry().have_fc_estimate);
  BenchCommand restart;
  restart.kind = BenchCommandKind::kInjectFault;
  restart.fault.kind = FaultKind::kFcRestart;
  post(restart);
  for (int i = 0; i < 5 && h_->fc()->counters().restarts == 0; ++i) h_->tick();
  ASSERT_EQ(h_->fc()->counters().restarts, 1u);
  const Eigen::Vector3d node_rad = tick_to_next_sample();
  ASSERT_LE(h_->fc()->control_state().controller_steps, 20u);
  const TelemetrySample& s = h_->telemetry();
  ASSERT_TRUE(s.have_fc_estimate);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.fc_estimate_deg[i], node_rad[i] * kDegPerRad, kRoundingDeg) << "axis " << i;
  }
}

TEST_F(AttitudeEstimateTest, SwitchedOffSendsNoneAndTelemetryHasNone) {
  make(false);
  h_->ticks(ticks_of(2.0));
  EXPECT_EQ(h_->fc()->counters().attitude_estimates_sent, 0u);
  EXPECT_GT(h_->fc()->counters().steps, ticks_of(1.0));
  EXPECT_FALSE(h_->telemetry().have_fc_estimate);
}

// The bus load it costs: the frames per second of bench time with it and without it.
TEST_F(AttitudeEstimateTest, ExtraFramesPerSecondAtTheDefaultConfig) {
  double frames_per_s[2] = {0, 0};
  for (int on = 0; on < 2; ++on) {
    make(on == 1);
    h_->ticks(ticks_of(2.0));
    const std::uint64_t before = h_->frames();
    h_->ticks(ticks_of(2.0));
    frames_per_s[on] = static_cast<double>(h_->frames() - before) / 2.0;
  }
  const double extra = frames_per_s[1] - frames_per_s[0];
  // One classic frame: 6 payload bytes and the tail byte, extended 29-bit ID: 64 + 56 bits
  // before stuffing, plus 3 bits of interframe space.
  const double bits = 64 + 8 * 7 + 3;
  std::printf(
      "frames/s on the bus: %.1f without, %.1f with AttitudeEstimate: %.1f extra (controller "
      "%.0f Hz), about %.1f %% of %.0f kbit/s before bit stuffing\n",
      frames_per_s[0], frames_per_s[1], extra, config_.attitude.rate_hz,
      100.0 * extra * bits / config_.can.bitrate_bps, config_.can.bitrate_bps / 1e3);
  EXPECT_NEAR(extra, config_.attitude.rate_hz, 0.01 * config_.attitude.rate_hz);
}

}  // namespace
}  // namespace hilbench::server
