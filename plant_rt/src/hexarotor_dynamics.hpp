#pragma once
// Continuous-time hexarotor dynamics x' = f(x, u) on a flat state vector (private to plant_rt).
//
// Layout of x (19 values): p_ned [0..2], v_ned [3..5], q_world_from_body (w, x, y, z) [6..9],
// omega_body [10..12], rotor speeds [13..18]. The maths is in hexarotor_plant.hpp; this file only
// evaluates it. Fixed-size Eigen types only: no allocation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "hilbench/plant/detail/dynamics_model.hpp"
#include "hilbench/plant/hexarotor_plant.hpp"
#include "hilbench/plant/vehicle_params.hpp"

namespace hilbench::plant::detail {

inline constexpr int kPositionIndex = 0;
inline constexpr int kVelocityIndex = 3;
inline constexpr int kQuaternionIndex = 6;
inline constexpr int kOmegaIndex = 10;
inline constexpr int kRotorIndex = 13;
inline constexpr int kStateSize = 19;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

/// Inputs held constant over one integration step.
struct HeldInputs {
  std::array<double, kRotorCount> steady_speed_rad_s{};  ///< w_ss,k from the clamped command
  std::array<double, kRotorCount> health{};              ///< clamped to 0..1
  Eigen::Vector3d disturbance_torque_body_nm = Eigen::Vector3d::Zero();  ///< J_true body(w)
  Eigen::Vector3d wind_ned_m_s = Eigen::Vector3d::Zero();
};

DynamicsModel make_dynamics_model(const VehicleParams& true_params,
                                  const Eigen::Vector3d& effectiveness_delta_paper);
HeldInputs make_held_inputs(const DynamicsModel& model, const ActuatorInput& actuators,
                            const ExternalInput& external);

/// J_true body(w): the body torque of a paper-order angular-acceleration disturbance.
Eigen::Vector3d disturbance_torque_body_nm(const DynamicsModel& model,
                                           const Eigen::Vector3d& disturbance_paper_rad_s2);

StateVector pack(const PlantState& state);
/// Writes x into state (quaternion normalized); time and on_ground are left untouched.
void unpack(const StateVector& x, PlantState& state);

/// Non-gravitational force in body axes: rotor thrust plus linear drag on air-relative velocity.
Eigen::Vector3d body_force_n(const DynamicsModel& model, const StateVector& x,
                             const HeldInputs& inputs);
/// Total rotor thrust sum_k T_k [N].
double total_thrust_n(const DynamicsModel& model, const StateVector& x, const HeldInputs& inputs);
/// x' = f(x, u).
StateVector derivative(const DynamicsModel& model, const StateVector& x, const HeldInputs& inputs);

}  // namespace hilbench::plant::detail
