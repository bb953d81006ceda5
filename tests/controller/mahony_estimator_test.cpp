#include "hilbench/controller/mahony_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "hilbench/controller/euler.hpp"

namespace hilbench::controller {
namespace {

constexpr double kG = 9.80665;
const Eigen::Vector3d kField(0.21, 0.0, 0.43);

// What ideal sensors read at rest for the given attitude.
Eigen::Vector3d accel_at_rest(const Eigen::Quaterniond& q) {
  return q.conjugate() * Eigen::Vector3d(0, 0, -kG);
}
Eigen::Vector3d mag_reading(const Eigen::Quaterniond& q) { return q.conjugate() * kField; }

TEST(MahonyEstimator, InitializesRollPitchYawFromAccelAndMag) {
  const MahonyEstimator est(MahonyParams{}, kField);
  const Eigen::Vector3d truth(0.2, -0.3, 1.0);  // pitch, roll, yaw
  const Eigen::Quaterniond q = quaternion_from_euler_paper(truth);
  EstimatorState s;
  const Eigen::Vector3d mag = mag_reading(q);
  est.initialize(s, accel_at_rest(q), &mag);
  EXPECT_LT((euler_paper_from_quaternion(s.q_world_from_body) - truth).norm(), 1e-9);
}

TEST(MahonyEstimator, ConvergesFromAWrongAttitudeAndLearnsTheGyroBias) {
  MahonyParams p;
  p.proportional_gain = 2.0;
  p.integral_gain = 0.3;
  p.mag_weight = 0.5;
  const MahonyEstimator est(p, kField);
  const Eigen::Quaterniond truth = quaternion_from_euler_paper({0.05, -0.1, 0.3});
  const Eigen::Vector3d bias(0.01, -0.02, 0.015);
  EstimatorState s;
  s.q_world_from_body = quaternion_from_euler_paper({0.3, 0.3, -0.2});
  s.initialized = true;
  const Eigen::Vector3d mag = mag_reading(truth);
  for (int k = 0; k < 60000; ++k) {  // 60 s at 1 kHz, vehicle at rest
    est.update(s, bias, accel_at_rest(truth), &mag, 1e-3);
  }
  const Eigen::Vector3d error =
      euler_paper_from_quaternion(s.q_world_from_body) - euler_paper_from_quaternion(truth);
  EXPECT_LT(error.cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((s.gyro_bias_rad_s - bias).norm(), 1e-4);
}

TEST(MahonyEstimator, FollowsARotationWithAPerfectGyro) {
  const MahonyEstimator est(MahonyParams{}, kField);
  EstimatorState s;
  Eigen::Quaterniond truth = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d mag0 = mag_reading(truth);
  est.initialize(s, accel_at_rest(truth), &mag0);
  const Eigen::Vector3d rate(0.0, 0.0, 0.5);  // yaw rate, accel stays consistent
  for (int k = 0; k < 2000; ++k) {
    truth = truth * Eigen::Quaterniond(Eigen::AngleAxisd(0.5e-3, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d mag = mag_reading(truth);
    est.update(s, rate, accel_at_rest(truth), &mag, 1e-3);
  }
  EXPECT_LT(s.q_world_from_body.angularDistance(truth), 1e-6);
}

TEST(MahonyEstimator, IgnoresTheAccelerometerOutsideTheGate) {
  const MahonyEstimator est(MahonyParams{}, kField);
  EstimatorState s;
  s.initialized = true;
  // Free fall: the accelerometer reads ~0 and must not pull the attitude anywhere.
  for (int k = 0; k < 1000; ++k)
    est.update(s, Eigen::Vector3d::Zero(), {0.3, 0.0, -0.1}, nullptr, 1e-3);
  EXPECT_LT(s.q_world_from_body.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
}

// A multirotor tilted by 1 deg of roll that the estimate misses, from rest: its accelerometer
// reads thrust and linear drag only (a_xy = -mu v), so the quasi-static term sees the tilt only as
// the drag builds up; the drag-aided one through the velocity it predicts.
double roll_error_after_deg(const MahonyParams& p, double seconds) {
  const MahonyEstimator est(p, kField);
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(1.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d down = truth.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d mu = p.linear_drag_per_mass_1_s;
  EstimatorState s;
  s.initialized = true;
  s.time_since_initialization_s = p.startup_time_s;  // past the start-up gains
  Eigen::Vector2d v = Eigen::Vector2d::Zero();       // body x y [m/s]; body z held at 0
  const double dt = 1e-3;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const Eigen::Vector3d accel(-mu.x() * v.x(), -mu.y() * v.y(), -kG * down.z());
    v += dt * (accel.head<2>() + kG * down.head<2>());
    const Eigen::Vector3d mag = mag_reading(truth);
    est.update(s, Eigen::Vector3d::Zero(), accel, &mag, dt);
  }
  return s.q_world_from_body.angularDistance(truth) * 180.0 / M_PI;
}

TEST(MahonyEstimator, DragAidingSeesATiltBeforeTheDragBuildsUp) {
  MahonyParams p;
  p.mag_weight = 0.0;
  p.integral_gain = 0.0;  // the observers alone (the bias integrator learns either lag as bias)
  const double quasi_static = roll_error_after_deg(p, 15.0);
  p.drag_velocity_gain_1_s = 0.6;  // poles -0.3 +- 0.3j rad/s with k_p k_d = 0.3
  const double drag_aided = roll_error_after_deg(p, 15.0);
  EXPECT_GT(quasi_static, 0.15);  // the drag builds up with 1/mu = 8 s (measured 0.175 deg)
  EXPECT_LT(drag_aided, 0.05);    // measured 0.013 deg
}

TEST(MahonyEstimator, MeanRateOverTheControllerPeriod) {
  MahonyParams p;
  p.mean_rate_over_period = true;
  const MahonyEstimator est(p, kField);
  EstimatorState s;
  s.initialized = true;
  for (double w : {1e-3, 2e-3, 3e-3}) est.update(s, {0.0, 0.0, w}, {0, 0, -kG}, nullptr, 1e-3);
  EXPECT_NEAR(est.mean_rate_rad_s(s).z(), 2e-3, 1e-12);
  MahonyEstimator::restart_mean_rate(s);
  EXPECT_EQ(est.mean_rate_rad_s(s), s.corrected_rate_rad_s);  // no sample since: the last one
  p.mean_rate_over_period = false;
  EXPECT_NEAR(MahonyEstimator(p, kField).mean_rate_rad_s(s).z(), 3e-3, 1e-12);
}

TEST(MahonyEstimator, RejectsNegativeGains) {
  MahonyParams p;
  p.integral_gain = -1.0;
  EXPECT_THROW(MahonyEstimator(p, kField), std::invalid_argument);
}

}  // namespace
}  // namespace hilbench::controller
