#pragma once
// Nonlinear 6-DOF hexarotor with six first-order-lag rotors, integrated with fixed-step RK4.
//
// State x = (p_ned, v_ned, q_world_from_body, omega_body, w_rotor[6]).
//   p' = v
//   v' = g e_z + R(q) F_body / m,           F_body = [0, 0, -sum T_k] - D (R^T (v - wind))
//   q' = 1/2 q (x) [0, omega]               (renormalized after each step)
//   J omega' = tau - omega x (J omega + h_rotors) - h_rotors'
//            = tau - omega x (J omega + h_rotors)   (h_rotors' enters tau as the reaction)
//     (spinning up an even, CCW rotor pushes the body clockwise seen from above: +z, like its drag)
//     tau = diag(1 + delta_body) (sum_k [r_k x (0,0,-T_k) + s_k Q_k e_z] + J_r sum_k s_k w_k' e_z)
//           + J_true body(w_dist)
//     (delta scales everything the rotors do to the body on an axis, the spin-up reaction too)
//     h_rotors = J_r sum_k (-s_k) w_k e_z  (gyroscopic term; even rotors spin CCW seen from above)
//   w_k' = (w_ss,k - w_k) / tau_motor,     w_ss,k = w_max cmd_k / 8191
//   T_k = health_k k_f w_k^2,  Q_k = health_k k_m w_k^2
// Ground contact at z = 0 (NED, so altitude = -z), checked after each step: if z >= 0 and the
// vehicle is moving down or its upward thrust sum_k T_k cos(tilt) does not exceed its weight, it
// rests: z = 0, velocities and body rates zeroed, attitude levelled keeping yaw, on_ground set.
// Otherwise (lifting off) only z is put back to 0. An inelastic, frictional ground (see step()).
// ESC commands are clamped to 0..8191 and rotor_health to 0..1.
//
// Immutable after construction; step() does not allocate, lock or throw.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "hilbench/plant/detail/dynamics_model.hpp"
#include "hilbench/plant/vehicle_params.hpp"

namespace hilbench::plant {

struct PlantState {
  double time_s = 0.0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_from_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();
  std::array<double, kRotorCount> rotor_speed_rad_s{};
  bool on_ground = false;
};

struct ActuatorInput {
  std::array<int, kRotorCount> esc_command{};  ///< 0 .. 8191, clamped by the plant
  std::array<double, kRotorCount> rotor_health{1, 1, 1,
                                               1, 1, 1};  ///< thrust/torque multiplier 0..1
};

struct ExternalInput {
  Eigen::Vector3d disturbance_rad_s2 = Eigen::Vector3d::Zero();  ///< paper order, at the step start
  /// When set, the disturbance at the middle and the end of the step: RK4 then evaluates the
  /// time-varying disturbance at its stage times (4th order) instead of holding it (1st order).
  bool disturbance_varies_over_step = false;
  Eigen::Vector3d disturbance_mid_step_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d disturbance_end_step_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_ned_m_s = Eigen::Vector3d::Zero();
};

class HexarotorPlant {
 public:
  /// vehicle holds the nominal parameters, perturbation what differs in this run.
  /// Throws std::invalid_argument naming the parameter (non-positive mass, |delta| >= 1, ...).
  HexarotorPlant(const VehicleParams& vehicle, const Perturbation& perturbation);

  /// One RK4 step of dt_s with actuator inputs held over the step (the disturbance may vary,
  /// see ExternalInput).
  void step(PlantState& state, const ActuatorInput& actuators, const ExternalInput& external,
            double dt_s) const;

  /// Specific force (accelerometer truth) in body axes for the state and inputs [m/s^2].
  Eigen::Vector3d specific_force_body_m_s2(const PlantState& state, const ActuatorInput& actuators,
                                           const ExternalInput& external) const;
  /// Angular acceleration in body axes (for linearization tests).
  Eigen::Vector3d angular_acceleration_body_rad_s2(const PlantState& state,
                                                   const ActuatorInput& actuators,
                                                   const ExternalInput& external) const;

  /// At rest in hover at altitude, rotors spinning at the (true, perturbed) hover speed.
  PlantState hover_state(double altitude_m) const;
  /// Resting on the ground, rotors stopped.
  PlantState ground_state() const;
  /// ESC command (real-valued) whose steady speed gives hover thrust for the true parameters.
  double hover_command() const;

  const VehicleParams& vehicle() const { return nominal_; }
  const Perturbation& perturbation() const { return perturbation_; }

 private:
  VehicleParams nominal_;
  Perturbation perturbation_;
  VehicleParams true_;  // nominal with the perturbation's scales applied
  detail::DynamicsModel model_;
};

/// ZYX Euler angles in the paper's order [theta phi psi] = [pitch, roll, yaw] [rad].
Eigen::Vector3d euler_paper_rad(const Eigen::Quaterniond& q_world_from_body);
/// Euler angle rates [theta' phi' psi'] from body rates [p q r] at the given attitude.
Eigen::Vector3d euler_rates_paper_rad_s(const Eigen::Quaterniond& q_world_from_body,
                                        const Eigen::Vector3d& omega_body_rad_s);

}  // namespace hilbench::plant
