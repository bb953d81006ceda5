#include "hilbench/server/vehicle_bus_side.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hilbench/can/nodes/rc_sticks.hpp"
#include "hilbench/controller/axes.hpp"
#include "hilbench/server/reference_signal.hpp"
#include "run_recorder.hpp"

namespace hilbench::server {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
template <typename V>
std::array<double, 3> arr3(const V& v) {
  return {v[0], v[1], v[2]};
}

can::ArmingGate arming_gate(EscArmingGate gate) {
  switch (gate) {
    case EscArmingGate::kArmingStatus:
      return can::ArmingGate::kArmingStatus;
    case EscArmingGate::kSafetyState:
      return can::ArmingGate::kSafetyState;
    case EscArmingGate::kNone:
      break;
  }
  return can::ArmingGate::kNone;
}

}  // namespace

can::VehicleNodesConfig vehicle_nodes_config(const BenchConfig& config) {
  const CanBenchConfig& c = config.can;
  can::VehicleNodesConfig v;
  v.can_fd = c.fd;
  for (int k = 0; k < can::kVehicleEscCount; ++k) {
    can::EscNodeConfig& e = v.escs[static_cast<std::size_t>(k)];
    e.node_id = static_cast<std::uint8_t>(c.esc_first_node_id + k);
    e.esc_index = static_cast<std::uint8_t>(k);
    e.status_rate_hz = c.esc_status_rate_hz;
    e.status_extended_rate_hz = c.esc_status_extended_rate_hz;
    e.command_timeout_s = c.esc_command_timeout_s;
    e.arming_gate = arming_gate(c.esc_arming_gate);
  }
  v.imu.node_id = static_cast<std::uint8_t>(c.imu_node_id);
  v.magnetometer.node_id = static_cast<std::uint8_t>(c.mag_node_id);
  v.ahrs.node_id = static_cast<std::uint8_t>(c.ahrs_node_id);
  v.ahrs_enabled = config.feedback == FeedbackMode::kTrueState;
  v.rc_receiver.node_id = static_cast<std::uint8_t>(c.rc_node_id);
  v.rc_rate_hz = c.rc_rate_hz;
  v.battery.node_id = static_cast<std::uint8_t>(c.battery_node_id);
  v.battery_rate_hz = c.battery_rate_hz;
  return v;
}

fc_node::FlightControllerNodeConfig flight_controller_node_config(const BenchConfig& config) {
  fc_node::FlightControllerNodeConfig f;
  f.node_id = static_cast<std::uint8_t>(config.can.fc_node_id);
  f.rc_max_tilt_deg = config.can.rc_max_tilt_deg;
  f.rc_max_yaw_deg = config.can.rc_max_yaw_deg;
  f.rc_max_rate_deg_s = config.can.rc_max_rate_deg_s;
  f.use_ahrs_solution = config.feedback == FeedbackMode::kTrueState;
  f.send_latency_tag = config.can.latency_tag;
  f.send_attitude_estimate = config.can.attitude_estimate;
  f.nominal_imu_period_s = 1.0 / config.imu.rate_hz;
  f.failsafe = config.failsafe;
  return f;
}

std::uint64_t flight_controller_imu_divider(const BenchConfig& config) {
  return static_cast<std::uint64_t>(
      std::max(1L, std::lround(config.imu.rate_hz / config.attitude.rate_hz)));
}

plant::PowerParams power_params(const BenchConfig& config) {
  plant::PowerParams p;
  p.full_voltage_v = config.can.battery_full_voltage_v;
  p.empty_voltage_v = config.can.battery_empty_voltage_v;
  p.capacity_wh = config.can.battery_capacity_wh;
  p.internal_resistance_ohm = config.can.battery_internal_resistance_ohm;
  p.esc_efficiency = config.can.esc_efficiency;
  return p;
}

VehicleBusSide::VehicleBusSide(const BenchConfig& config, const plant::HexarotorPlant& plant,
                               can::Transport& transport)
    : config_(config),
      true_state_feedback_(config.feedback == FeedbackMode::kTrueState),
      controller_rate_hz_(config.attitude.rate_hz),
      nodes_(vehicle_nodes_config(config), transport),
      pilot_(config.altitude_hold),
      power_(power_params(config), plant.vehicle().rotor.drag_coefficient_nm_per_rad2_s2 *
                                       plant.perturbation().drag_coefficient_scale),
      power_state_(power_.initial_state()),
      rc_period_s_(1.0 / config.can.rc_rate_hz),
      physics_period_s_(1.0 / config.physics_rate_hz) {}

void VehicleBusSide::publish_imu(const plant::ImuSample& sample, std::int64_t now_ns) {
  can::ImuReading r;
  r.rate_gyro_latest_rad_s = arr3(sample.gyro_rad_s);
  r.rate_gyro_integral_rad = arr3(sample.delta_angle_rad);
  r.accelerometer_latest_m_s2 = arr3(sample.accel_m_s2);
  r.accelerometer_integral_m_s = arr3(sample.delta_velocity_m_s);
  // The first sample has no interval behind it: <= 0 says "integrals invalid" (DSDL).
  r.integration_interval_s = sample.integration_interval_s;
  nodes_.imu().publish(r, now_ns);
}

void VehicleBusSide::publish_mag(const Eigen::Vector3d& field_body_gauss, std::int64_t now_ns) {
  nodes_.magnetometer().publish(arr3(field_body_gauss), now_ns);
}

void VehicleBusSide::publish_sticks(double time_s, const plant::PlantState& truth,
                                    std::int64_t now_ns) {
  using controller::kPitch;
  using controller::kRoll;
  using controller::kYaw;
  setpoint_ = program_.at(config_, time_s);
  const controller::AttitudeReference& r = setpoint_.attitude;
  altitude_ref_m_ = setpoint_.altitude_m;
  const double thrust_n = pilot_.step(
      pilot_state_, altitude_ref_m_, setpoint_.climb_rate_m_s, -truth.position_ned_m.z(),
      -truth.velocity_ned_m_s.z(), plant::euler_paper_rad(truth.q_world_from_body), rc_period_s_);
  throttle_fraction_ = thrust_n / config_.altitude_hold.max_thrust_n;

  const CanBenchConfig& c = config_.can;
  can::RcFrame frame;
  auto angle_deg = [&r](int axis) { return kDegPerRad * r.angle_rad[axis]; };
  auto rate_deg_s = [&r](int axis) { return kDegPerRad * r.rate_rad_s[axis]; };
  frame.channels_us[can::rc::kRollChannel] =
      can::rc::centred_pwm(angle_deg(kRoll), c.rc_max_tilt_deg);
  frame.channels_us[can::rc::kPitchChannel] =
      can::rc::centred_pwm(angle_deg(kPitch), c.rc_max_tilt_deg);
  frame.channels_us[can::rc::kYawChannel] = can::rc::centred_pwm(angle_deg(kYaw), c.rc_max_yaw_deg);
  frame.channels_us[can::rc::kThrottleChannel] =
      can::rc::throttle_pwm(thrust_n / config_.altitude_hold.max_thrust_n);
  frame.channels_us[can::rc::kRollRateChannel] =
      can::rc::centred_pwm(rate_deg_s(kRoll), c.rc_max_rate_deg_s);
  frame.channels_us[can::rc::kPitchRateChannel] =
      can::rc::centred_pwm(rate_deg_s(kPitch), c.rc_max_rate_deg_s);
  frame.channels_us[can::rc::kYawRateChannel] =
      can::rc::centred_pwm(rate_deg_s(kYaw), c.rc_max_rate_deg_s);
  // The arm switch, worked as a bench operator would. A flight controller arms only on a rising
  // edge it saw itself (arming_supervisor.hpp), so:
  //  - at t = 0 the pilot flicks it: one frame low, then this frame high. A flight controller
  //    listening from the start (lockstep: its first step comes after these frames) arms at
  //    once, so the run flies exactly as with a switch held high.
  //  - later the switch is high while either the flight controller has commanded exactly every
  //    controller tick since t = 0 (ceil(t f_c) RawCommands before this frame: it was listening
  //    at t = 0 and saw the flick; lockstep), or it has been heard for more than one RC period
  //    (N = ceil(f_max / f_rc) + 1 commands: at f_max or less its N-th comes at least
  //    (N - 1) / f_max >= 1 / f_rc after it began listening, so the frame before was low and
  //    reached it, however late it started: a real-time bench; f_max = 2 kHz covers hexa-fc,
  //    whose controller.rate_hz is at most 2000, and other flight controllers' command rates).
  //    Low otherwise.
  // High for good after that: a flight controller restarted mid-run, or stopped by a failsafe,
  // stays disarmed (it re-arms only on command).
  const can::EscCounters& heard = nodes_.esc(0).counters();
  const std::uint64_t commands = heard.commands + heard.gated + heard.commands_not_for_us;
  const double f_c = controller_rate_hz_;
  const auto since_start = static_cast<std::uint64_t>(std::ceil(time_s * f_c - 1e-6));
  constexpr double kMaxCommandRateHz = 2000.0;  // f_max
  const auto heard_long =
      static_cast<std::uint64_t>(std::ceil(kMaxCommandRateHz / c.rc_rate_hz - 1e-6)) + 1;
  const bool flick = time_s < 0.5 * rc_period_s_;
  if (flick) {
    frame.channels_us[can::rc::kArmChannel] = can::rc::kPwmMin;
    nodes_.rc().publish(frame, now_ns);
  }
  // (== and not >=: a faster flight controller that joined after the flick must not count.)
  // Latched: on a real-time bench a flight controller listening from t = 0 matches ceil(t f_c)
  // at some frames and not at others (its command for the last tick may not have arrived yet),
  // and a switch that followed that would disarm and re-arm it until heard_long (8 armings in
  // the first second measured in the UML guest).
  switch_up_ = switch_up_ || (commands > 0 && commands == since_start) || commands >= heard_long;
  // ... and the bench's own arm switch (ARM/DISARM commands, a mission's end) over all of it:
  // DISARM then ARM is the rising edge a restarted flight controller needs.
  const bool arm = (flick || switch_up_) && setpoint_.armed;
  frame.channels_us[can::rc::kArmChannel] = arm ? can::rc::kPwmMax : can::rc::kPwmMin;
  nodes_.rc().publish(frame, now_ns);
}

void VehicleBusSide::before_controller(double time_s, std::int64_t now_ns,
                                       const plant::PlantState& truth,
                                       const plant::ActuatorInput& actuators,
                                       bool controller_tick) {
  if (controller_tick && true_state_feedback_) {
    const Eigen::Quaterniond& q = truth.q_world_from_body;
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    nodes_.ahrs().publish({q.x(), q.y(), q.z(), q.w()}, arr3(truth.omega_body_rad_s),
                          {kUnknown, kUnknown, kUnknown}, now_ns);
  }
  if (nodes_.rc_due(now_ns)) publish_sticks(time_s, truth, now_ns);

  power_reading_ = power_.step(power_state_, truth.rotor_speed_rad_s, physics_period_s_);
  const plant::PowerReading& power = power_reading_;
  std::array<can::EscTelemetry, can::kVehicleEscCount> escs{};
  for (std::size_t k = 0; k < escs.size(); ++k) {
    can::EscTelemetry& e = escs[k];
    e.rpm = power.rpm[k];
    e.voltage_v = power.voltage_v;
    e.current_a = power.esc_current_a[k];
    e.temperature_k = power.esc_temperature_k[k];
    e.motor_temperature_degc = power.esc_temperature_k[k] - 273.15;
    e.power_rating_pct = 100.0 * actuators.esc_command[k] / 8191.0;
  }
  can::BatteryReading battery;
  battery.voltage_v = power.voltage_v;
  battery.current_a = power.current_a;
  battery.remaining_capacity_wh = power_state_.energy_wh;
  battery.full_charge_capacity_wh = power_.params().capacity_wh;
  battery.state_of_charge = power.state_of_charge;
  nodes_.poll(now_ns, escs, battery);
}

}  // namespace hilbench::server
