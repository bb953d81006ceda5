// Whole-plant motion: free fall, hover, rotor lag, quaternion norm.
#include <gtest/gtest.h>

#include <cmath>

#include "hilbench/plant/hexarotor_plant.hpp"
#include "plant_test_helpers.hpp"

namespace hilbench::plant {
namespace {

constexpr double kDt = 0.001;

TEST(PlantMotion, FreeFallWithRotorsOffMatchesGravity) {
  VehicleParams vehicle;
  vehicle.linear_drag_n_per_m_s.setZero();  // pure free fall: z(t) = z0 + g t^2 / 2
  const HexarotorPlant plant(vehicle, Perturbation{});
  PlantState state;
  state.position_ned_m.z() = -100.0;
  const ActuatorInput off{};
  const ExternalInput none{};
  for (int i = 0; i < 2000; ++i) plant.step(state, off, none, kDt);
  const double t = state.time_s;
  EXPECT_NEAR(t, 2.0, 1e-9);
  EXPECT_NEAR(state.position_ned_m.z(), -100.0 + 0.5 * vehicle.gravity_m_s2 * t * t, 1e-9);
  EXPECT_NEAR(state.velocity_ned_m_s.z(), vehicle.gravity_m_s2 * t, 1e-9);
  EXPECT_NEAR(state.position_ned_m.head<2>().norm(), 0.0, 1e-12);
  EXPECT_FALSE(state.on_ground);
  EXPECT_NEAR(plant.specific_force_body_m_s2(state, off, none).norm(), 0.0, 1e-12);
}

TEST(PlantMotion, HoverStateStaysInHover) {
  Perturbation perturbation;
  perturbation.mass_scale = 1.1;
  perturbation.thrust_coefficient_scale = 0.95;
  const HexarotorPlant plant(VehicleParams{}, perturbation);
  PlantState state = plant.hover_state(10.0);
  EXPECT_DOUBLE_EQ(state.position_ned_m.z(), -10.0);
  const ActuatorInput hover = test::uniform_command(test::rounded_hover_command(plant));
  const ExternalInput none{};
  EXPECT_NEAR(plant.specific_force_body_m_s2(state, hover, none).z(), -9.80665, 1e-9);
  for (int i = 0; i < 2000; ++i) plant.step(state, hover, none, kDt);
  // Only the integer rounding of the command (< 1e-4 of the speed) moves it vertically.
  EXPECT_LT((state.position_ned_m - Eigen::Vector3d(0, 0, -10)).norm(), 5e-3);
  EXPECT_LT(state.velocity_ned_m_s.norm(), 5e-3);
  EXPECT_LT(state.omega_body_rad_s.norm(), 1e-9);
  EXPECT_LT(state.q_world_from_body.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
}

TEST(PlantMotion, HoverCommandGivesHoverThrustWithTrueParameters) {
  Perturbation perturbation;
  perturbation.mass_scale = 1.2;
  perturbation.thrust_coefficient_scale = 0.9;
  const VehicleParams vehicle;
  const HexarotorPlant plant(vehicle, perturbation);
  const double w = vehicle.rotor.max_speed_rad_s * plant.hover_command() / kEscCommandMax;
  const double thrust = 6 * 0.9 * vehicle.rotor.thrust_coefficient_n_per_rad2_s2 * w * w;
  EXPECT_NEAR(thrust, 1.2 * vehicle.mass_kg * vehicle.gravity_m_s2, 1e-9);
  EXPECT_NEAR(plant.hover_state(5.0).rotor_speed_rad_s[3], w, 1e-9);
}

TEST(PlantMotion, RotorLagReaches63PercentAtTimeConstant) {
  const VehicleParams vehicle;
  const HexarotorPlant plant(vehicle, Perturbation{});
  PlantState state;
  state.position_ned_m.z() = -1000.0;
  const ActuatorInput full = test::uniform_command(kEscCommandMax);
  const int steps = static_cast<int>(std::lround(vehicle.rotor.motor_time_constant_s / kDt));
  for (int i = 0; i < steps; ++i) plant.step(state, full, ExternalInput{}, kDt);
  for (double w : state.rotor_speed_rad_s) {
    // RK4 with dt / tau = 0.04 is accurate to ~(dt / tau)^4 / 120 per tau: about 1e-8.
    EXPECT_NEAR(w / vehicle.rotor.max_speed_rad_s, 1.0 - std::exp(-1.0), 3e-8);
  }
}

TEST(PlantMotion, EscCommandIsClamped) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState a = plant.hover_state(50.0);
  PlantState b = a;
  ActuatorInput over = test::uniform_command(20000);
  over.esc_command[1] = -5;
  ActuatorInput clamped = test::uniform_command(kEscCommandMax);
  clamped.esc_command[1] = 0;
  for (int i = 0; i < 100; ++i) {
    plant.step(a, over, ExternalInput{}, kDt);
    plant.step(b, clamped, ExternalInput{}, kDt);
  }
  EXPECT_EQ(a.position_ned_m, b.position_ned_m);
  EXPECT_EQ(a.rotor_speed_rad_s, b.rotor_speed_rad_s);
}

TEST(PlantMotion, QuaternionNormStaysOneDuringTumbling) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState state = plant.hover_state(1000.0);
  state.omega_body_rad_s = Eigen::Vector3d(3.0, -2.0, 1.5);
  ActuatorInput input = test::uniform_command(5000);
  input.esc_command[0] = 8000;
  input.esc_command[3] = 1000;
  ExternalInput external;
  external.disturbance_rad_s2 = Eigen::Vector3d(2.0, -10.0, 20.0);
  for (int i = 0; i < 5000; ++i) {
    plant.step(state, input, external, kDt);
    ASSERT_NEAR(state.q_world_from_body.norm(), 1.0, 1e-14);
  }
  EXPECT_GT(state.omega_body_rad_s.norm(), 1.0);
}

TEST(PlantMotion, RejectsInvalidParameters) {
  VehicleParams bad;
  bad.mass_kg = 0.0;
  EXPECT_THROW(HexarotorPlant(bad, Perturbation{}), std::invalid_argument);
  Perturbation too_big;
  too_big.effectiveness_delta.x() = 1.0;
  EXPECT_THROW(HexarotorPlant(VehicleParams{}, too_big), std::invalid_argument);
}

}  // namespace
}  // namespace hilbench::plant
