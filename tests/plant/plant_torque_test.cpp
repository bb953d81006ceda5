// Rotor torque signs, effectiveness, disturbances, gyroscopic coupling and linearization at hover.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "hilbench/plant/hexarotor_plant.hpp"
#include "plant_test_helpers.hpp"

namespace hilbench::plant {
namespace {

/// Hover with each command offset by delta_k, rotor speeds matching the commands (w' = 0).
Eigen::Vector3d angular_accel_with_offsets(const HexarotorPlant& plant,
                                           const std::array<int, kRotorCount>& delta) {
  PlantState state = plant.hover_state(50.0);
  ActuatorInput input = test::uniform_command(test::rounded_hover_command(plant));
  for (int k = 0; k < kRotorCount; ++k) input.esc_command[k] += delta[k];
  test::match_rotor_speeds(plant, input, state);
  return plant.angular_acceleration_body_rad_s2(state, input, ExternalInput{});
}

TEST(PlantTorque, SignConventions) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  // Rotors 3, 4, 5 sit at y < 0 (azimuth 210, 270, 330 deg): faster -> right wing down.
  const Eigen::Vector3d roll = angular_accel_with_offsets(plant, {0, 0, 0, 200, 200, 200});
  EXPECT_GT(roll.x(), 1.0);
  // Rotors 0 and 5 sit at x > 0 (azimuth 30, 330 deg): faster -> nose up.
  const Eigen::Vector3d pitch = angular_accel_with_offsets(plant, {200, 0, 0, 0, 0, 200});
  EXPECT_GT(pitch.y(), 1.0);
  EXPECT_NEAR(pitch.x(), 0.0, 1e-9);
  // Even rotors (CCW seen from above) faster -> nose right.
  const Eigen::Vector3d yaw = angular_accel_with_offsets(plant, {200, 0, 200, 0, 200, 0});
  EXPECT_GT(yaw.z(), 0.1);
  EXPECT_NEAR(yaw.x(), 0.0, 1e-9);
  EXPECT_NEAR(yaw.y(), 0.0, 1e-9);
}

TEST(PlantTorque, SpinningUpEvenRotorsYawsRightAlsoThroughReaction) {
  // Transient: commands raised on even rotors while speeds are still at hover; the motor reaction
  // J_r s_k w_k' has the same sign as the drag torque.
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState state = plant.hover_state(50.0);
  ActuatorInput input = test::uniform_command(test::rounded_hover_command(plant));
  test::match_rotor_speeds(plant, input, state);
  for (int k = 0; k < kRotorCount; k += 2) input.esc_command[k] += 500;
  EXPECT_GT(plant.angular_acceleration_body_rad_s2(state, input, ExternalInput{}).z(), 1.0);
}

TEST(PlantTorque, DisturbanceGivesExactlyWWithNominalInertia) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState state = plant.hover_state(50.0);
  const ActuatorInput input = test::uniform_command(test::rounded_hover_command(plant));
  test::match_rotor_speeds(plant, input, state);
  ExternalInput external;
  external.disturbance_rad_s2 = Eigen::Vector3d(2.0, 10.0, 20.0);  // paper order
  const Eigen::Vector3d accel = plant.angular_acceleration_body_rad_s2(state, input, external);
  EXPECT_NEAR(accel.x(), 10.0, 1e-9);  // roll
  EXPECT_NEAR(accel.y(), 2.0, 1e-9);   // pitch
  EXPECT_NEAR(accel.z(), 20.0, 1e-9);  // yaw
}

TEST(PlantTorque, GyroscopicCouplingFromRotorMomentum) {
  // omega = p e_x with net rotor momentum h_z e_z: -omega x h = p h_z e_y, so pitch accel p
  // h_z/Jyy.
  const VehicleParams vehicle;
  const HexarotorPlant plant(vehicle, Perturbation{});
  PlantState state = plant.hover_state(50.0);
  ActuatorInput input = test::uniform_command(4000);
  for (int k = 0; k < kRotorCount; k += 2) input.esc_command[k] = 6000;
  test::match_rotor_speeds(plant, input, state);
  double h_z = 0.0;
  for (int k = 0; k < kRotorCount; ++k) {
    h_z -= rotor_yaw_sign(k) * vehicle.rotor.inertia_kg_m2 * state.rotor_speed_rad_s[k];
  }
  ASSERT_GT(std::abs(h_z), 1e-3);
  const Eigen::Vector3d at_rest = plant.angular_acceleration_body_rad_s2(state, input, {});
  constexpr double kP = 2.0;
  state.omega_body_rad_s = Eigen::Vector3d(kP, 0.0, 0.0);
  const Eigen::Vector3d rolling = plant.angular_acceleration_body_rad_s2(state, input, {});
  EXPECT_NEAR(rolling.y() - at_rest.y(), kP * h_z / vehicle.inertia_diag_kg_m2.y(), 1e-9);
  EXPECT_GT(std::abs(rolling.y() - at_rest.y()), 0.1);
}

/// Thrust offsets dT (sum zero) producing the pure body torque tau through the hex-X geometry:
/// minimum-norm solution of A dT = [0, tau], rows: sum T, roll -y T, pitch x T, yaw s k_m/k_f T.
std::array<double, kRotorCount> thrust_pattern(const VehicleParams& v, const Eigen::Vector3d& tau) {
  Eigen::Matrix<double, 4, kRotorCount> a;
  const double km_over_kf =
      v.rotor.drag_coefficient_nm_per_rad2_s2 / v.rotor.thrust_coefficient_n_per_rad2_s2;
  for (int k = 0; k < kRotorCount; ++k) {
    const Eigen::Vector3d r = rotor_position_m(v, k);
    a.col(k) << 1.0, -r.y(), r.x(), rotor_yaw_sign(k) * km_over_kf;
  }
  const Eigen::Vector4d target(0.0, tau.x(), tau.y(), tau.z());
  const Eigen::Matrix<double, kRotorCount, 1> dt =
      a.transpose() * (a * a.transpose()).ldlt().solve(target);
  std::array<double, kRotorCount> out{};
  for (int k = 0; k < kRotorCount; ++k) out[k] = dt(k);
  return out;
}

void expect_linear_response(const Perturbation& perturbation) {
  VehicleParams nominal;
  nominal.rotor.inertia_kg_m2 = 0.0;  // no spin-up reaction: the thrusts are set directly
  const HexarotorPlant plant(nominal, perturbation);
  VehicleParams truth = nominal;
  truth.mass_kg *= perturbation.mass_scale;
  truth.inertia_diag_kg_m2 *= perturbation.inertia_scale;
  truth.rotor.thrust_coefficient_n_per_rad2_s2 *= perturbation.thrust_coefficient_scale;
  truth.rotor.drag_coefficient_nm_per_rad2_s2 *= perturbation.drag_coefficient_scale;
  const Eigen::Vector3d effectiveness_body(1.0 + perturbation.effectiveness_delta(1),
                                           1.0 + perturbation.effectiveness_delta(0),
                                           1.0 + perturbation.effectiveness_delta(2));
  const double hover_thrust = truth.mass_kg * truth.gravity_m_s2 / kRotorCount;
  const ActuatorInput input = test::uniform_command(test::rounded_hover_command(plant));
  for (const Eigen::Vector3d& tau :
       {Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(0, 0.07, 0), Eigen::Vector3d(0, 0, 0.015),
        Eigen::Vector3d(0.03, -0.02, 0.01)}) {
    const auto pattern = thrust_pattern(truth, tau);
    PlantState state = plant.hover_state(50.0);
    for (int k = 0; k < kRotorCount; ++k) {
      state.rotor_speed_rad_s[k] =
          std::sqrt((hover_thrust + pattern[k]) / truth.rotor.thrust_coefficient_n_per_rad2_s2);
    }
    const Eigen::Vector3d accel = plant.angular_acceleration_body_rad_s2(state, input, {});
    const Eigen::Vector3d expected =
        effectiveness_body.cwiseProduct(tau).cwiseQuotient(truth.inertia_diag_kg_m2);
    EXPECT_LT((accel - expected).norm(), 1e-6 * expected.norm()) << accel.transpose();
    // Pure torque pattern: the total thrust, hence the vertical force, is unchanged.
    EXPECT_NEAR(plant.specific_force_body_m_s2(state, input, {}).z(), -truth.gravity_m_s2, 1e-9);
  }
}

TEST(PlantTorque, LinearizationAtHoverIsTorqueOverInertia) { expect_linear_response({}); }

TEST(PlantTorque, LinearizationWithPerturbedEffectivenessAndInertia) {
  Perturbation p;
  p.effectiveness_delta = Eigen::Vector3d(0.3, -0.2, 0.1);  // paper order: pitch, roll, yaw
  p.inertia_scale = 1.25;
  p.mass_scale = 0.9;
  p.thrust_coefficient_scale = 1.1;
  p.drag_coefficient_scale = 0.8;
  expect_linear_response(p);
}

}  // namespace
}  // namespace hilbench::plant
