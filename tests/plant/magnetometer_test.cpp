// Magnetometer: the body-frame field follows the attitude; hard iron and noise add on.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "hilbench/plant/imu_model.hpp"

namespace hilbench::plant {
namespace {

TEST(Magnetometer, FieldRotatesWithAttitude) {
  MagParams p;
  p.field_ned_gauss = Eigen::Vector3d(0.21, 0.0, 0.43);
  const MagnetometerModel mag(p);
  MagState state = mag.initial_state(3);
  EXPECT_LT((mag.sample_gauss(state, Eigen::Quaterniond::Identity()) - p.field_ned_gauss).norm(),
            1e-15);
  // Nose east (yaw +90 deg): body x east, body y south, so north shows up on -y.
  const Eigen::Quaterniond east(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_LT((mag.sample_gauss(state, east) - Eigen::Vector3d(0.0, -0.21, 0.43)).norm(), 1e-12);
  // Nose up 90 deg: body x points up, so the downward component shows up on -x.
  const Eigen::Quaterniond up(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
  EXPECT_LT((mag.sample_gauss(state, up) - Eigen::Vector3d(-0.43, 0.0, 0.21)).norm(), 1e-12);
}

TEST(Magnetometer, HardIronAndNoise) {
  MagParams p;
  p.hard_iron_gauss = Eigen::Vector3d(0.05, -0.02, 0.01);
  p.noise_std_gauss = 0.003;
  const MagnetometerModel mag(p);
  MagState state = mag.initial_state(11);
  constexpr int kN = 50000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector3d e =
        mag.sample_gauss(state, Eigen::Quaterniond::Identity()) - p.field_ned_gauss;
    sum += e;
    sum_sq += e.cwiseAbs2();
  }
  const Eigen::Vector3d mean = sum / kN;
  EXPECT_LT((mean - p.hard_iron_gauss).norm(), 1e-4);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(std::sqrt(sum_sq(axis) / kN - mean(axis) * mean(axis)) / 0.003, 1.0, 0.05);
  }
  MagParams bad;
  bad.rate_hz = 0.0;
  EXPECT_THROW(MagnetometerModel{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace hilbench::plant
