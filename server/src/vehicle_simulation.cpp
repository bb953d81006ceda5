#include "vehicle_simulation.hpp"

#include <cmath>

#include "hilbench/controller/euler.hpp"
#include "hilbench/server/vehicle_bus_side.hpp"
#include "run_recorder.hpp"

namespace hilbench::server {

VehicleSimulation::VehicleSimulation(const BenchConfig& config)
    : plant(config.vehicle, config.perturbation),
      imu(config.imu),
      mag(config.mag),
      disturbances(config.disturbance),
      loop(plant, imu, mag, disturbances,
           {config.physics_rate_hz, config.imu.rate_hz, config.mag.rate_hz}),
      true_state_feedback(config.feedback == FeedbackMode::kTrueState),
      controller_rate_hz(config.attitude.rate_hz),
      controller_divider(tick_divider(config.physics_rate_hz, config.attitude.rate_hz)),
      fc_divider(flight_controller_imu_divider(config)) {}

plant::LockstepState VehicleSimulation::initial_state(const BenchConfig& config) const {
  plant::PlantState start;
  if (config.start == StartMode::kGround) {
    start = plant.ground_state();
  } else {
    start = plant.hover_state(config.start_altitude_m);
    start.q_world_from_body =
        controller::quaternion_from_euler_paper(config.initial_euler_deg * (M_PI / 180.0));
  }
  plant::LockstepState state = loop.initial_state(start, config.seed);
  // Rotors of a hover start spin at hover speed; hold the matching command until the first tick.
  if (config.start == StartMode::kHover) {
    state.actuators.esc_command.fill(static_cast<int>(std::lround(plant.hover_command())));
  }
  return state;
}

}  // namespace hilbench::server
