#pragma once
// Lockstep stepping loop: plant, sensors and disturbances advanced on an integer tick counter at
// the physics rate, as fast as the CPU allows, with the flight controller reached only through a
// FlightControllerPort. Sensor rates must divide the physics rate (checked at construction), so
// every event falls exactly on a tick and a run is reproducible bit for bit for a given seed.
//
// Per tick n (t = n / physics_rate_hz):
//   1. if n % imu_divider == 0: IMU sample from the truth at t and the increments accumulated
//      since the previous sample -> port.on_imu_sample
//   2. if n % mag_divider == 0: magnetometer sample -> port.on_mag_sample
//   3. port.on_physics_tick(t, truth, actuators)  (the controller runs on its own divider there)
//   (the disturbances at t and the wind advanced to t are computed first, for the accelerometer)
//   4. the IMU accumulates the truth at t over the coming step
//   5. RK4 step of 1 / physics_rate_hz, actuators held, disturbances at the RK4 stage times
// No allocation, lock or I/O inside run_ticks().
#include <cstdint>

#include "hilbench/plant/disturbances.hpp"
#include "hilbench/plant/flight_controller_port.hpp"
#include "hilbench/plant/hexarotor_plant.hpp"
#include "hilbench/plant/imu_model.hpp"

namespace hilbench::plant {

struct LockstepRates {
  double physics_rate_hz = 1000.0;
  double imu_rate_hz = 1000.0;
  double mag_rate_hz = 100.0;
};

struct LockstepState {
  std::uint64_t tick = 0;
  PlantState plant{};
  ActuatorInput actuators{};
  ImuState imu{};
  MagState mag{};
  DisturbanceState disturbance{};
};

class LockstepLoop {
 public:
  /// Throws std::invalid_argument when a sensor rate does not divide the physics rate.
  LockstepLoop(const HexarotorPlant& plant, const ImuModel& imu, const MagnetometerModel& mag,
               const DisturbanceModel& disturbances, const LockstepRates& rates);

  /// Initial loop state: plant state given, sensor and disturbance generators seeded from seed.
  LockstepState initial_state(const PlantState& plant_state, std::uint64_t seed) const;

  /// Runs `ticks` physics steps, or until stop() is true after a step. Returns the ticks run.
  template <typename StopPredicate>
  std::uint64_t run_ticks(LockstepState& state, FlightControllerPort& port, std::uint64_t ticks,
                          StopPredicate stop) const {
    for (std::uint64_t i = 0; i < ticks; ++i) {
      step_once(state, port);
      if (stop(state)) return i + 1;
    }
    return ticks;
  }

  void step_once(LockstepState& state, FlightControllerPort& port) const;
  double physics_period_s() const { return period_s_; }
  const HexarotorPlant& plant() const { return plant_; }

 private:
  const HexarotorPlant& plant_;
  const ImuModel& imu_;
  const MagnetometerModel& mag_;
  const DisturbanceModel& disturbances_;
  double period_s_;
  std::uint64_t imu_divider_;
  std::uint64_t mag_divider_;
};

}  // namespace hilbench::plant
