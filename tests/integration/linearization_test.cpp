// The default vehicle, linearized numerically at hover through the whole actuation chain the
// controller drives (mixer -> integer ESC commands -> steady rotor speeds -> 6-DOF dynamics),
// has the paper's nominal effectiveness aN per unit of u (issue: within 2 %).
#include <gtest/gtest.h>

#include <cmath>

#include "hilbench/controller/axes.hpp"
#include "hilbench/controller/hex_mixer.hpp"
#include "hilbench/plant/hexarotor_plant.hpp"
#include "integration_helpers.hpp"

namespace hilbench::server {
namespace {

// Paper-order angular acceleration of the plant when the mixer is asked for (thrust, u), rotors
// settled at the commanded speeds (the steady-state effectiveness the controller sees).
Eigen::Vector3d angular_acceleration_for(const BenchConfig& config, const Eigen::Vector3d& u) {
  const plant::HexarotorPlant plant(config.vehicle, config.perturbation);
  const controller::HexMixer mixer(flight_control_config(config).mixer);
  const controller::MixerOutput mixed =
      mixer.mix(config.vehicle.mass_kg * config.vehicle.gravity_m_s2, u);
  EXPECT_FALSE(mixed.saturated());
  plant::PlantState state = plant.hover_state(10.0);
  plant::ActuatorInput actuators;
  actuators.esc_command = mixed.esc_command;
  for (int k = 0; k < plant::kRotorCount; ++k) {
    state.rotor_speed_rad_s[k] =
        config.vehicle.rotor.max_speed_rad_s * mixed.esc_command[k] / plant::kEscCommandMax;
  }
  return controller::paper_from_body(
      plant.angular_acceleration_body_rad_s2(state, actuators, plant::ExternalInput{}));
}

// Central difference with a step of 3 units of u: large enough that ESC quantization (one count
// is ~0.3 % of hover thrust) stays well inside the tolerance, small enough to stay linear.
Eigen::Matrix3d effectiveness_matrix(const BenchConfig& config) {
  constexpr double kStep = 3.0;
  Eigen::Matrix3d b;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d du = kStep * Eigen::Vector3d::Unit(axis);
    b.col(axis) = (angular_acceleration_for(config, du) - angular_acceleration_for(config, -du)) /
                  (2.0 * kStep);
  }
  return b;
}

TEST(Linearization, DefaultVehicleHasThePapersNominalEffectiveness) {
  const BenchConfig config = build_bench_config(load_config_dir(testing::kConfigDir));
  const Eigen::Matrix3d b = effectiveness_matrix(config);
  const Eigen::Vector3d paper_a_nominal(2.9630, 1.8286, 0.3626);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(b(axis, axis), paper_a_nominal[axis], 0.02 * paper_a_nominal[axis])
        << controller::kAxisNames[axis];
    for (int other = 0; other < 3; ++other) {
      if (other != axis) {
        EXPECT_LT(std::abs(b(axis, other)), 0.02 * paper_a_nominal[axis]);
      }
    }
  }
}

TEST(Linearization, EffectivenessPerturbationScalesEachAxis) {
  BenchConfig config = build_bench_config(load_config_dir(testing::kConfigDir));
  config.perturbation.effectiveness_delta = {0.5, -0.4, 0.8};
  const Eigen::Matrix3d b = effectiveness_matrix(config);
  for (int axis = 0; axis < 3; ++axis) {
    const double expected =
        config.attitude.a_nominal[axis] * (1.0 + config.perturbation.effectiveness_delta[axis]);
    EXPECT_NEAR(b(axis, axis), expected, 0.02 * expected) << controller::kAxisNames[axis];
  }
}

TEST(Linearization, InertiaPerturbationDividesTheEffectiveness) {
  BenchConfig config = build_bench_config(load_config_dir(testing::kConfigDir));
  config.perturbation.inertia_scale = 1.25;
  const Eigen::Matrix3d b = effectiveness_matrix(config);
  for (int axis = 0; axis < 3; ++axis) {
    const double expected = config.attitude.a_nominal[axis] / 1.25;
    EXPECT_NEAR(b(axis, axis), expected, 0.02 * expected) << controller::kAxisNames[axis];
  }
}

}  // namespace
}  // namespace hilbench::server
