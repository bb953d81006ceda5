// Evaluation of the hexarotor vector field (equations in hexarotor_plant.hpp).
#include "hexarotor_dynamics.hpp"

#include <algorithm>

#include "axes_internal.hpp"

namespace hilbench::plant::detail {
namespace {

constexpr int kP = kPositionIndex;
constexpr int kV = kVelocityIndex;
constexpr int kQ = kQuaternionIndex;
constexpr int kOmega = kOmegaIndex;
constexpr int kRotor = kRotorIndex;

Eigen::Quaterniond quaternion_of(const StateVector& x) {
  return Eigen::Quaterniond(x(kQ), x(kQ + 1), x(kQ + 2), x(kQ + 3));
}

/// Thrust T_k = health_k k_f w_k^2 of rotor k.
double rotor_thrust_n(const DynamicsModel& model, const StateVector& x, const HeldInputs& inputs,
                      int k) {
  const double w = x(kRotor + k);
  return inputs.health[k] * model.true_params.rotor.thrust_coefficient_n_per_rad2_s2 * w * w;
}

// Rotor thrust + linear drag on the air-relative velocity, body axes, for a given attitude.
Eigen::Vector3d body_force_at(const DynamicsModel& model, const Eigen::Matrix3d& r_world_from_body,
                              const StateVector& x, const HeldInputs& inputs,
                              double total_thrust_n) {
  const Eigen::Vector3d air_velocity_body =
      r_world_from_body.transpose() * (x.segment<3>(kV) - inputs.wind_ned_m_s);
  Eigen::Vector3d force = -model.true_params.linear_drag_n_per_m_s.cwiseProduct(air_velocity_body);
  force.z() -= total_thrust_n;
  return force;
}

}  // namespace

DynamicsModel make_dynamics_model(const VehicleParams& true_params,
                                  const Eigen::Vector3d& effectiveness_delta_paper) {
  DynamicsModel model;
  model.true_params = true_params;
  model.effectiveness_body = Eigen::Vector3d::Ones() + body_from_paper(effectiveness_delta_paper);
  for (int k = 0; k < kRotorCount; ++k) {
    model.rotor_position_m[k] = rotor_position_m(true_params, k);
    model.yaw_sign[k] = rotor_yaw_sign(k);
  }
  model.inverse_inertia_1_kg_m2 = true_params.inertia_diag_kg_m2.cwiseInverse();
  model.inverse_mass_1_kg = 1.0 / true_params.mass_kg;
  model.inverse_motor_time_constant_1_s = 1.0 / true_params.rotor.motor_time_constant_s;
  model.drag_to_thrust_m = true_params.rotor.drag_coefficient_nm_per_rad2_s2 /
                           true_params.rotor.thrust_coefficient_n_per_rad2_s2;
  return model;
}

HeldInputs make_held_inputs(const DynamicsModel& model, const ActuatorInput& actuators,
                            const ExternalInput& external) {
  HeldInputs inputs;
  for (int k = 0; k < kRotorCount; ++k) {
    const int command = std::clamp(actuators.esc_command[k], 0, kEscCommandMax);
    inputs.steady_speed_rad_s[k] =
        model.true_params.rotor.max_speed_rad_s * command / static_cast<double>(kEscCommandMax);
    inputs.health[k] = std::clamp(actuators.rotor_health[k], 0.0, 1.0);
  }
  inputs.disturbance_torque_body_nm =
      disturbance_torque_body_nm(model, external.disturbance_rad_s2);
  inputs.wind_ned_m_s = external.wind_ned_m_s;
  return inputs;
}

Eigen::Vector3d disturbance_torque_body_nm(const DynamicsModel& model,
                                           const Eigen::Vector3d& disturbance_paper_rad_s2) {
  // J_true w (body order): with the nominal inertia this adds exactly w to omega'.
  return model.true_params.inertia_diag_kg_m2.cwiseProduct(
      body_from_paper(disturbance_paper_rad_s2));
}

StateVector pack(const PlantState& state) {
  StateVector x;
  x.segment<3>(kP) = state.position_ned_m;
  x.segment<3>(kV) = state.velocity_ned_m_s;
  x(kQ) = state.q_world_from_body.w();
  x.segment<3>(kQ + 1) = state.q_world_from_body.vec();
  x.segment<3>(kOmega) = state.omega_body_rad_s;
  for (int k = 0; k < kRotorCount; ++k) x(kRotor + k) = state.rotor_speed_rad_s[k];
  return x;
}

void unpack(const StateVector& x, PlantState& state) {
  state.position_ned_m = x.segment<3>(kP);
  state.velocity_ned_m_s = x.segment<3>(kV);
  state.q_world_from_body = quaternion_of(x).normalized();
  state.omega_body_rad_s = x.segment<3>(kOmega);
  for (int k = 0; k < kRotorCount; ++k) state.rotor_speed_rad_s[k] = x(kRotor + k);
}

double total_thrust_n(const DynamicsModel& model, const StateVector& x, const HeldInputs& inputs) {
  double thrust_n = 0.0;
  for (int k = 0; k < kRotorCount; ++k) thrust_n += rotor_thrust_n(model, x, inputs, k);
  return thrust_n;
}

Eigen::Vector3d body_force_n(const DynamicsModel& model, const StateVector& x,
                             const HeldInputs& inputs) {
  // Intermediate RK4 stages carry a slightly non-unit quaternion; rotate with its unit version.
  const Eigen::Matrix3d r_world_from_body = quaternion_of(x).normalized().toRotationMatrix();
  return body_force_at(model, r_world_from_body, x, inputs, total_thrust_n(model, x, inputs));
}

StateVector derivative(const DynamicsModel& model, const StateVector& x, const HeldInputs& inputs) {
  const VehicleParams& vp = model.true_params;
  const Eigen::Quaterniond q = quaternion_of(x);
  const Eigen::Matrix3d r_world_from_body = q.normalized().toRotationMatrix();
  const Eigen::Vector3d omega = x.segment<3>(kOmega);

  // Rotor torques (FRD): r_k x (0, 0, -T_k) = (-y_k T_k, x_k T_k, 0), drag reaction s_k Q_k e_z.
  // The rotor lag w_k' and the rotor momentum h = J_r sum_k (-s_k) w_k e_z (an even rotor spins
  // CCW seen from above, i.e. about -z_body) enter the body equation below.
  const double km_over_kf = model.drag_to_thrust_m;
  Eigen::Vector3d rotor_torque = Eigen::Vector3d::Zero();
  double rotor_momentum_z = 0.0;
  double reaction_torque_z = 0.0;
  double total_thrust = 0.0;
  StateVector xdot;
  for (int k = 0; k < kRotorCount; ++k) {
    const double thrust = rotor_thrust_n(model, x, inputs, k);
    total_thrust += thrust;
    const Eigen::Vector3d& r = model.rotor_position_m[k];
    const double s = model.yaw_sign[k];
    rotor_torque += Eigen::Vector3d(-r.y() * thrust, r.x() * thrust, s * km_over_kf * thrust);
    const double w = x(kRotor + k);
    const double w_dot = (inputs.steady_speed_rad_s[k] - w) * model.inverse_motor_time_constant_1_s;
    xdot(kRotor + k) = w_dot;
    rotor_momentum_z -= s * vp.rotor.inertia_kg_m2 * w;
    // Spinning a rotor up changes h; the motor's reaction on the body is -h' = J_r s_k w_k' e_z.
    reaction_torque_z += s * vp.rotor.inertia_kg_m2 * w_dot;
  }

  const Eigen::Vector3d& inertia = vp.inertia_diag_kg_m2;
  const Eigen::Vector3d angular_momentum =
      inertia.cwiseProduct(omega) + Eigen::Vector3d(0.0, 0.0, rotor_momentum_z);
  // The effectiveness perturbation scales everything the rotors do to the body on an axis,
  // the spin-up reaction included (it acts like a yaw lead term of the drag torque).
  const Eigen::Vector3d torque = model.effectiveness_body.cwiseProduct(
                                     rotor_torque + Eigen::Vector3d(0.0, 0.0, reaction_torque_z)) +
                                 inputs.disturbance_torque_body_nm - omega.cross(angular_momentum);

  xdot.segment<3>(kP) = x.segment<3>(kV);
  xdot.segment<3>(kV) = Eigen::Vector3d(0.0, 0.0, vp.gravity_m_s2) +
                        r_world_from_body *
                            body_force_at(model, r_world_from_body, x, inputs, total_thrust) *
                            model.inverse_mass_1_kg;
  // q' = 1/2 q (x) [0, omega]  (Hamilton product, scalar first).
  const Eigen::Vector3d qv = q.vec();
  xdot(kQ) = -0.5 * qv.dot(omega);
  xdot.segment<3>(kQ + 1) = 0.5 * (q.w() * omega + qv.cross(omega));
  xdot.segment<3>(kOmega) = torque.cwiseProduct(model.inverse_inertia_1_kg_m2);
  return xdot;
}

}  // namespace hilbench::plant::detail
