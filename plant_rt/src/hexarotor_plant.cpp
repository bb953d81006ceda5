// HexarotorPlant: fixed-step RK4 of the vector field in hexarotor_dynamics.cpp plus ground contact.
#include "hilbench/plant/hexarotor_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hexarotor_dynamics.hpp"

namespace hilbench::plant {
namespace {

void require(bool condition, const char* what) {
  if (!condition) throw std::invalid_argument(std::string("HexarotorPlant: ") + what);
}

void validate(const VehicleParams& v, const Perturbation& p) {
  require(v.mass_kg > 0.0, "mass_kg must be > 0");
  require((v.inertia_diag_kg_m2.array() > 0.0).all(), "inertia_diag_kg_m2 must be > 0");
  require(v.arm_length_m > 0.0, "arm_length_m must be > 0");
  require(v.rotor.thrust_coefficient_n_per_rad2_s2 > 0.0,
          "rotor.thrust_coefficient_n_per_rad2_s2 must be > 0");
  require(v.rotor.drag_coefficient_nm_per_rad2_s2 >= 0.0,
          "rotor.drag_coefficient_nm_per_rad2_s2 must be >= 0");
  require(v.rotor.max_speed_rad_s > 0.0, "rotor.max_speed_rad_s must be > 0");
  require(v.rotor.motor_time_constant_s > 0.0, "rotor.motor_time_constant_s must be > 0");
  require(v.rotor.inertia_kg_m2 >= 0.0, "rotor.inertia_kg_m2 must be >= 0");
  require((v.linear_drag_n_per_m_s.array() >= 0.0).all(), "linear_drag_n_per_m_s must be >= 0");
  require(v.gravity_m_s2 > 0.0, "gravity_m_s2 must be > 0");
  require((p.effectiveness_delta.array().abs() < 1.0).all(),
          "perturbation.effectiveness_delta must satisfy |delta| < 1");
  require(p.inertia_scale > 0.0, "perturbation.inertia_scale must be > 0");
  require(p.mass_scale > 0.0, "perturbation.mass_scale must be > 0");
  require(p.thrust_coefficient_scale > 0.0, "perturbation.thrust_coefficient_scale must be > 0");
  require(p.drag_coefficient_scale >= 0.0, "perturbation.drag_coefficient_scale must be >= 0");
}

VehicleParams apply_perturbation(VehicleParams v, const Perturbation& p) {
  v.mass_kg *= p.mass_scale;
  v.inertia_diag_kg_m2 *= p.inertia_scale;
  v.rotor.thrust_coefficient_n_per_rad2_s2 *= p.thrust_coefficient_scale;
  v.rotor.drag_coefficient_nm_per_rad2_s2 *= p.drag_coefficient_scale;
  return v;
}

/// Level attitude with the yaw of q (what a vehicle resting on flat ground has).
Eigen::Quaterniond level_keeping_yaw(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const double yaw_rad = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

/// Speed at which the true parameters give hover thrust: 6 k_f w^2 = m g.
double hover_speed_rad_s(const VehicleParams& v) {
  return std::sqrt(v.mass_kg * v.gravity_m_s2 /
                   (kRotorCount * v.rotor.thrust_coefficient_n_per_rad2_s2));
}

}  // namespace

HexarotorPlant::HexarotorPlant(const VehicleParams& vehicle, const Perturbation& perturbation)
    : nominal_(vehicle),
      perturbation_(perturbation),
      true_(apply_perturbation(vehicle, perturbation)) {
  validate(vehicle, perturbation);
  model_ = detail::make_dynamics_model(true_, perturbation_.effectiveness_delta);
}

void HexarotorPlant::step(PlantState& state, const ActuatorInput& actuators,
                          const ExternalInput& external, double dt_s) const {
  if (!(dt_s > 0.0)) return;
  const detail::DynamicsModel& model = model_;
  const detail::HeldInputs inputs = detail::make_held_inputs(model, actuators, external);
  detail::HeldInputs mid_inputs = inputs;
  detail::HeldInputs end_inputs = inputs;
  if (external.disturbance_varies_over_step) {
    mid_inputs.disturbance_torque_body_nm =
        detail::disturbance_torque_body_nm(model, external.disturbance_mid_step_rad_s2);
    end_inputs.disturbance_torque_body_nm =
        detail::disturbance_torque_body_nm(model, external.disturbance_end_step_rad_s2);
  }

  // Classic RK4; actuator inputs held over the step, the disturbance at the stage times.
  const detail::StateVector x = detail::pack(state);
  const detail::StateVector k1 = detail::derivative(model, x, inputs);
  const detail::StateVector k2 = detail::derivative(model, x + 0.5 * dt_s * k1, mid_inputs);
  const detail::StateVector k3 = detail::derivative(model, x + 0.5 * dt_s * k2, mid_inputs);
  const detail::StateVector k4 = detail::derivative(model, x + dt_s * k3, end_inputs);
  detail::StateVector x_next = x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  // A first-order lag towards w_ss >= 0 never goes negative; guard against RK4 overshoot when
  // dt is large compared with tau_motor.
  for (int k = 0; k < kRotorCount; ++k) {
    x_next(detail::kRotorIndex + k) = std::max(0.0, x_next(detail::kRotorIndex + k));
  }
  detail::unpack(x_next, state);  // renormalizes the quaternion
  state.time_s += dt_s;

  // Ground contact (z = 0, NED): inelastic and frictional. Below or at the ground, the vehicle
  // rests (z = 0, level attitude keeping yaw, zero velocity and body rates) if it is moving down
  // or the upward thrust component sum_k T_k cos(tilt) does not exceed its weight; otherwise it is
  // lifting off and only its position is put back onto the ground.
  if (state.position_ned_m.z() >= 0.0) {
    const detail::StateVector x_end = detail::pack(state);
    const double cos_tilt = state.q_world_from_body.toRotationMatrix()(2, 2);
    const double upward_thrust_n = detail::total_thrust_n(model, x_end, inputs) * cos_tilt;
    const bool lifting =
        state.velocity_ned_m_s.z() < 0.0 && upward_thrust_n > true_.mass_kg * true_.gravity_m_s2;
    state.position_ned_m.z() = 0.0;
    if (lifting) {
      state.on_ground = false;
    } else {
      state.velocity_ned_m_s.setZero();
      state.omega_body_rad_s.setZero();
      state.q_world_from_body = level_keeping_yaw(state.q_world_from_body);
      state.on_ground = true;
    }
  } else {
    state.on_ground = false;
  }
}

Eigen::Vector3d HexarotorPlant::specific_force_body_m_s2(const PlantState& state,
                                                         const ActuatorInput& actuators,
                                                         const ExternalInput& external) const {
  const detail::DynamicsModel& model = model_;
  const detail::HeldInputs inputs = detail::make_held_inputs(model, actuators, external);
  const detail::StateVector x = detail::pack(state);
  const Eigen::Vector3d free_specific_force =
      detail::body_force_n(model, x, inputs) / true_.mass_kg;
  if (state.on_ground) {
    // Resting: the ground reaction cancels gravity, so the accelerometer reads -g e_z (world)
    // unless the vehicle's own forces already accelerate it upwards.
    const Eigen::Matrix3d r = state.q_world_from_body.toRotationMatrix();
    const double free_accel_down = true_.gravity_m_s2 + (r * free_specific_force).z();
    if (free_accel_down >= 0.0) {
      return r.transpose() * Eigen::Vector3d(0.0, 0.0, -true_.gravity_m_s2);
    }
  }
  return free_specific_force;
}

Eigen::Vector3d HexarotorPlant::angular_acceleration_body_rad_s2(
    const PlantState& state, const ActuatorInput& actuators, const ExternalInput& external) const {
  // Free-flight dynamics (ground contact is applied in step(), not here).
  const detail::DynamicsModel& model = model_;
  const detail::HeldInputs inputs = detail::make_held_inputs(model, actuators, external);
  return detail::derivative(model, detail::pack(state), inputs).segment<3>(detail::kOmegaIndex);
}

PlantState HexarotorPlant::hover_state(double altitude_m) const {
  PlantState state;
  state.position_ned_m = Eigen::Vector3d(0.0, 0.0, -altitude_m);
  state.rotor_speed_rad_s.fill(hover_speed_rad_s(true_));
  state.on_ground = altitude_m <= 0.0;
  return state;
}

PlantState HexarotorPlant::ground_state() const {
  PlantState state;
  state.on_ground = true;
  return state;
}

double HexarotorPlant::hover_command() const {
  return kEscCommandMax * hover_speed_rad_s(true_) / true_.rotor.max_speed_rad_s;
}

}  // namespace hilbench::plant
