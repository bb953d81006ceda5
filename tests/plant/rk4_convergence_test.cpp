// RK4 is fourth order: halving dt divides the global error by about 2^4 = 16.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "hilbench/plant/hexarotor_plant.hpp"
#include "plant_test_helpers.hpp"

namespace hilbench::plant {
namespace {

/// A smooth 0.5 s maneuver from hover: asymmetric commands (rotor lag, roll/pitch/yaw torques),
/// initial body rates (gyroscopic and Euler coupling), wind (drag) and a disturbance.
PlantState run_maneuver(double dt_s) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  PlantState state = plant.hover_state(100.0);
  state.omega_body_rad_s = Eigen::Vector3d(0.5, -0.3, 0.2);
  state.velocity_ned_m_s = Eigen::Vector3d(1.0, 0.5, -0.2);
  ActuatorInput input;
  input.esc_command = {6500, 4800, 5200, 5900, 4500, 5600};
  ExternalInput external;
  external.disturbance_rad_s2 = Eigen::Vector3d(1.0, -2.0, 0.5);
  external.wind_ned_m_s = Eigen::Vector3d(3.0, -2.0, 0.0);
  const int steps = static_cast<int>(std::lround(0.5 / dt_s));
  for (int i = 0; i < steps; ++i) plant.step(state, input, external, dt_s);
  return state;
}

double state_error(const PlantState& a, const PlantState& b) {
  double error = (a.position_ned_m - b.position_ned_m).norm() +
                 (a.velocity_ned_m_s - b.velocity_ned_m_s).norm() +
                 a.q_world_from_body.angularDistance(b.q_world_from_body) +
                 (a.omega_body_rad_s - b.omega_body_rad_s).norm();
  for (int k = 0; k < kRotorCount; ++k) {
    error += std::abs(a.rotor_speed_rad_s[k] - b.rotor_speed_rad_s[k]) / 816.5;
  }
  return error;
}

TEST(Rk4Convergence, HalvingStepReducesErrorAboutSixteenfold) {
  const PlantState reference = run_maneuver(1.0 / 16000.0);
  const double coarse = state_error(run_maneuver(1.0 / 250.0), reference);
  const double fine = state_error(run_maneuver(1.0 / 500.0), reference);
  ASSERT_GT(fine, 1e-11);  // well above round-off
  const double ratio = coarse / fine;
  EXPECT_GT(ratio, 13.0) << coarse << " " << fine;
  EXPECT_LT(ratio, 19.0) << coarse << " " << fine;
}

}  // namespace
}  // namespace hilbench::plant
