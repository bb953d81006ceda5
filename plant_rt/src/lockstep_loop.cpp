#include "hilbench/plant/lockstep_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hilbench::plant {
namespace {

std::uint64_t divider(double physics_rate_hz, double rate_hz, const char* what) {
  const double ratio = physics_rate_hz / rate_hz;
  const double rounded = std::round(ratio);
  if (!(rate_hz > 0) || rounded < 1 || std::abs(ratio - rounded) > 1e-9) {
    throw std::invalid_argument(std::string(what) + " rate " + std::to_string(rate_hz) +
                                " Hz must divide the physics rate " +
                                std::to_string(physics_rate_hz) + " Hz");
  }
  return static_cast<std::uint64_t>(rounded);
}

}  // namespace

LockstepLoop::LockstepLoop(const HexarotorPlant& plant, const ImuModel& imu,
                           const MagnetometerModel& mag, const DisturbanceModel& disturbances,
                           const LockstepRates& rates)
    : plant_(plant),
      imu_(imu),
      mag_(mag),
      disturbances_(disturbances),
      period_s_(1.0 / rates.physics_rate_hz),
      imu_divider_(divider(rates.physics_rate_hz, rates.imu_rate_hz, "IMU")),
      mag_divider_(divider(rates.physics_rate_hz, rates.mag_rate_hz, "magnetometer")) {}

LockstepState LockstepLoop::initial_state(const PlantState& plant_state, std::uint64_t seed) const {
  LockstepState state;
  state.plant = plant_state;
  // Independent streams per generator, all derived from the one run seed.
  state.imu = imu_.initial_state(seed * 4 + 1);
  state.mag = mag_.initial_state(seed * 4 + 2);
  state.disturbance.random = seed_random(seed * 4 + 3);
  return state;
}

void LockstepLoop::step_once(LockstepState& state, FlightControllerPort& port) const {
  const double time_s = static_cast<double>(state.tick) * period_s_;
  ExternalInput external;
  const DisturbanceOverStep disturbance =
      disturbances_.sample_step(state.disturbance, time_s, period_s_);
  external.disturbance_rad_s2 = disturbance.start_rad_s2;
  external.disturbance_varies_over_step = true;
  external.disturbance_mid_step_rad_s2 = disturbance.mid_rad_s2;
  external.disturbance_end_step_rad_s2 = disturbance.end_rad_s2;
  external.wind_ned_m_s = disturbances_.advance_wind(state.disturbance, period_s_);
  const Eigen::Vector3d specific_force =
      plant_.specific_force_body_m_s2(state.plant, state.actuators, external);

  if (state.tick % imu_divider_ == 0) {
    port.on_imu_sample(
        imu_.sample(state.imu, time_s, state.plant.omega_body_rad_s, specific_force));
  }
  if (state.tick % mag_divider_ == 0) {
    port.on_mag_sample(time_s, mag_.sample_gauss(state.mag, state.plant.q_world_from_body));
  }
  port.on_physics_tick(time_s, state.plant, state.actuators);

  imu_.accumulate(state.imu, state.plant.omega_body_rad_s, specific_force, period_s_);
  plant_.step(state.plant, state.actuators, external, period_s_);
  state.plant.time_s = static_cast<double>(state.tick + 1) * period_s_;
  ++state.tick;
}

}  // namespace hilbench::plant
