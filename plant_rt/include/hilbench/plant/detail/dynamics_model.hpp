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
};

}  // namespace hilbench::plant::detail
