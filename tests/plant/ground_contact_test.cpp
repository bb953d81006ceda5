// Ground at z = 0: resting, touchdown and lift-off.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "hilbench/plant/hexarotor_plant.hpp"
#include "plant_test_helpers.hpp"

namespace hilbench::plant {
namespace {

constexpr double kDt = 0.001;

TEST(GroundContact, RestsOnGroundWithRotorsOff) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState state = plant.ground_state();
  EXPECT_TRUE(state.on_ground);
  const ActuatorInput off{};
  EXPECT_NEAR(
      (plant.specific_force_body_m_s2(state, off, {}) - Eigen::Vector3d(0, 0, -9.80665)).norm(),
      0.0, 1e-12);
  for (int i = 0; i < 1000; ++i) plant.step(state, off, ExternalInput{}, kDt);
  EXPECT_EQ(state.position_ned_m.z(), 0.0);
  EXPECT_EQ(state.velocity_ned_m_s.norm(), 0.0);
  EXPECT_TRUE(state.on_ground);
  EXPECT_NEAR(plant.specific_force_body_m_s2(state, off, {}).z(), -9.80665, 1e-12);
}

TEST(GroundContact, StaysOnGroundBelowHoverThrustAndLiftsOffAtFullThrust) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState state = plant.ground_state();
  const ActuatorInput idle = test::uniform_command(test::rounded_hover_command(plant) - 200);
  for (int i = 0; i < 500; ++i) plant.step(state, idle, ExternalInput{}, kDt);
  EXPECT_TRUE(state.on_ground);
  EXPECT_EQ(state.position_ned_m.z(), 0.0);

  const ActuatorInput full = test::uniform_command(kEscCommandMax);
  for (int i = 0; i < 1000; ++i) plant.step(state, full, ExternalInput{}, kDt);
  EXPECT_FALSE(state.on_ground);
  EXPECT_LT(state.position_ned_m.z(), -0.5);
  EXPECT_LT(state.velocity_ned_m_s.z(), 0.0);
}

TEST(GroundContact, TouchdownLevelsAttitudeKeepingYawAndStops) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState state;
  state.position_ned_m = Eigen::Vector3d(1.0, 2.0, -0.5);
  state.q_world_from_body = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  state.omega_body_rad_s = Eigen::Vector3d(0.2, 0.1, 0.0);
  for (int i = 0; i < 2000; ++i) plant.step(state, ActuatorInput{}, ExternalInput{}, kDt);
  EXPECT_TRUE(state.on_ground);
  EXPECT_EQ(state.position_ned_m.z(), 0.0);
  EXPECT_EQ(state.velocity_ned_m_s.norm(), 0.0);
  EXPECT_EQ(state.omega_body_rad_s.norm(), 0.0);
  const Eigen::Vector3d euler = euler_paper_rad(state.q_world_from_body);
  EXPECT_NEAR(euler(0), 0.0, 1e-12);
  EXPECT_NEAR(euler(1), 0.0, 1e-12);
  EXPECT_GT(std::abs(euler(2)), 0.5);  // yaw kept (it drifts a little with the body rates)
}

}  // namespace
}  // namespace hilbench::plant
