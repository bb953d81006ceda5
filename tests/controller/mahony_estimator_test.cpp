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

TEST(MahonyEstimator, RejectsNegativeGains) {
  MahonyParams p;
  p.integral_gain = -1.0;
  EXPECT_THROW(MahonyEstimator(p, kField), std::invalid_argument);
}

}  // namespace
}  // namespace hilbench::controller
