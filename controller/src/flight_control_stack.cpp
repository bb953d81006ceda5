#include "hilbench/controller/flight_control_stack.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "hilbench/controller/euler.hpp"

namespace hilbench::controller {
namespace {

const FlightControlConfig& validated(const FlightControlConfig& config) {
  if (config.actuation_delay_samples < 0 ||
      config.actuation_delay_samples > kMaxActuationDelaySamples) {
    throw std::invalid_argument("actuation delay must be 0.." +
                                std::to_string(kMaxActuationDelaySamples) + " samples");
  }
  return config;
}

}  // namespace

FlightControlStack::FlightControlStack(const FlightControlConfig& config)
    : config_(validated(config)),
      attitude_(config.attitude),
      estimator_(config.estimator, config.mag_field_ned_gauss),
      altitude_(config.altitude),
      mixer_(config.mixer) {}

void FlightControlStack::on_imu_sample(FlightControlState& state, const Eigen::Vector3d& gyro_rad_s,
                                       const Eigen::Vector3d& accel_m_s2, double dt_s) const {
  const Eigen::Vector3d* mag = state.has_mag ? &state.latest_mag_gauss : nullptr;
  if (!state.estimator.initialized) {
    estimator_.initialize(state.estimator, accel_m_s2, mag);
    state.estimator.corrected_rate_rad_s = gyro_rad_s;
    return;
  }
  // The latest magnetometer sample is held between its (slower) samples, so that the yaw
  // correction gain does not depend on the ratio of the two sensor rates.
  estimator_.update(state.estimator, gyro_rad_s, accel_m_s2, mag, dt_s);
}

void FlightControlStack::on_mag_sample(FlightControlState& state,
                                       const Eigen::Vector3d& field_body_gauss) const {
  state.latest_mag_gauss = field_body_gauss;
  state.has_mag = true;
}

AttitudeMeasurement FlightControlStack::estimated_attitude(const FlightControlState& state) const {
  AttitudeMeasurement m;
  m.angle_rad = euler_paper_from_quaternion(state.estimator.q_world_from_body);
  m.rate_rad_s = euler_rates_paper(m.angle_rad, estimator_.mean_rate_rad_s(state.estimator));
  return m;
}

FlightControlOutput FlightControlStack::control(FlightControlState& state,
                                                const AttitudeReference& reference,
                                                const ThrustDemand& thrust,
                                                const AttitudeMeasurement* true_state) const {
  FlightControlOutput out;
  out.measurement = true_state != nullptr ? *true_state : estimated_attitude(state);
  MahonyEstimator::restart_mean_rate(state.estimator);
  out.command = attitude_.step(state.attitude, reference, out.measurement);
  out.thrust_demand_n =
      thrust.collective_thrust_n >= 0.0
          ? std::min(thrust.collective_thrust_n, altitude_.params().max_thrust_n)
          : altitude_.step(state.altitude, thrust.altitude_ref_m, thrust.climb_rate_ref_m_s,
                           thrust.altitude_m, thrust.climb_rate_m_s, out.measurement.angle_rad,
                           attitude_.period_s());
  out.mixed = mixer_.mix(out.thrust_demand_n, out.command.u);

  const int ring = kMaxActuationDelaySamples + 1;
  const auto k = state.controller_steps;
  const int delay = config_.actuation_delay_samples;
  state.pending[k % ring] = out.mixed;
  if (k < static_cast<std::uint64_t>(delay)) {
    out.applied = state.pending[0];  // nothing older exists yet: hold the first command
  } else {
    out.applied = state.pending[(k - delay) % ring];
  }
  attitude_.record_applied(state.attitude, out.applied.u_applied);
  ++state.controller_steps;
  return out;
}

}  // namespace hilbench::controller
