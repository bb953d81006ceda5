// ZYX Euler angles in paper order and their kinematic rates.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "hilbench/plant/hexarotor_plant.hpp"

namespace hilbench::plant {
namespace {

Eigen::Quaterniond from_euler(double theta, double phi, double psi) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()));
}

TEST(Euler, RoundTripInPaperOrder) {
  const Eigen::Vector3d euler = euler_paper_rad(from_euler(0.3, -0.5, 2.0));
  EXPECT_NEAR(euler(0), 0.3, 1e-12);
  EXPECT_NEAR(euler(1), -0.5, 1e-12);
  EXPECT_NEAR(euler(2), 2.0, 1e-12);
}

TEST(Euler, PositiveAnglesMeanRightWingDownNoseUpNoseRight) {
  // Nose up: body +x points up (-z NED). Right wing down: body +y points down (+z NED).
  const Eigen::Quaterniond pitch_up = from_euler(0.2, 0.0, 0.0);
  EXPECT_LT((pitch_up * Eigen::Vector3d::UnitX()).z(), 0.0);
  const Eigen::Quaterniond roll_right = from_euler(0.0, 0.2, 0.0);
  EXPECT_GT((roll_right * Eigen::Vector3d::UnitY()).z(), 0.0);
  const Eigen::Quaterniond yaw_right = from_euler(0.0, 0.0, 0.2);
  EXPECT_GT((yaw_right * Eigen::Vector3d::UnitX()).y(), 0.0);
}

TEST(Euler, RatesAtLevelAttitudeAreBodyRatesReordered) {
  const Eigen::Vector3d rates =
      euler_rates_paper_rad_s(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_NEAR(rates(0), 2.0, 1e-15);
  EXPECT_NEAR(rates(1), 1.0, 1e-15);
  EXPECT_NEAR(rates(2), 3.0, 1e-15);
}

TEST(Euler, RatesMatchFiniteDifferenceOfAngles) {
  const Eigen::Quaterniond q = from_euler(0.4, -0.6, 1.0);
  const Eigen::Vector3d omega(0.3, -0.7, 0.5);
  constexpr double kH = 1e-6;
  // q(t + h) = q exp(omega h / 2): body rates rotate about body axes.
  const Eigen::Quaterniond q_next =
      q * Eigen::Quaterniond(Eigen::AngleAxisd(omega.norm() * kH, omega.normalized()));
  const Eigen::Quaterniond q_prev =
      q * Eigen::Quaterniond(Eigen::AngleAxisd(-omega.norm() * kH, omega.normalized()));
  const Eigen::Vector3d numeric = (euler_paper_rad(q_next) - euler_paper_rad(q_prev)) / (2 * kH);
  EXPECT_LT((numeric - euler_rates_paper_rad_s(q, omega)).norm(), 1e-7);
}

}  // namespace
}  // namespace hilbench::plant
