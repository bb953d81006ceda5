#pragma once
// Constant data of the dynamics f(x, u), computed once when a HexarotorPlant is built (kept in
// the plant so that no step rebuilds it). Private to plant_rt; in a public header only because
// HexarotorPlant stores it by value.
#include <Eigen/Core>
#include <array>

#include "hilbench/plant/vehicle_params.hpp"

namespace hilbench::plant::detail {

/// Constant geometry and true parameters used by f (precomputed at plant construction).
struct DynamicsModel {
  VehicleParams true_params;
  Eigen::Vector3d effectiveness_body = Eigen::Vector3d::Ones();  ///< 1 + delta, body order
  std::array<Eigen::Vector3d, kRotorCount> rotor_position_m{};
  std::array<double, kRotorCount> yaw_sign{};
  // Reciprocals and ratios used on every evaluation (divisions cost ~20 cycles each).
  Eigen::Vector3d inverse_inertia_1_kg_m2 = Eigen::Vector3d::Ones();
  double inverse_mass_1_kg = 1.0;
  double inverse_motor_time_constant_1_s = 1.0;
  double drag_to_thrust_m = 0.0;  ///< k_m / k_f
};

}  // namespace hilbench::plant::detail
