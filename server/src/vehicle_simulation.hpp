#pragma once
// The simulated vehicle of a run, built from its BenchConfig: plant, IMU, magnetometer,
// disturbances and the LockstepLoop that steps them (the same objects whether the loop runs as
// fast as the CPU allows or paced by the wall clock). Private to server/src. Not copyable: the
// loop refers to the models beside it.
#include "hilbench/plant/lockstep_loop.hpp"
#include "hilbench/server/bench_config.hpp"

namespace hilbench::server {

struct VehicleSimulation {
  explicit VehicleSimulation(const BenchConfig& config);
  VehicleSimulation(const VehicleSimulation&) = delete;
  VehicleSimulation& operator=(const VehicleSimulation&) = delete;

  /// The loop's initial state: hover (at the configured attitude) or ground start, rotors of a
  /// hover start at the hover command, generators seeded with bench.seed.
  plant::LockstepState initial_state(const BenchConfig& config) const;

  const plant::HexarotorPlant plant;
  const plant::ImuModel imu;
  const plant::MagnetometerModel mag;
  const plant::DisturbanceModel disturbances;
  const plant::LockstepLoop loop;
  /// What the bench's side of the bus needs of the flight controller this configuration
  /// describes, adopted with the model (a run may change controller.feedback, controller.rate_hz
  /// or sensors.imu.rate_hz): the true-state AHRS on or off, physics ticks per controller step,
  /// and IMU samples per hexa-fc step (its rule, controller/fc_node/app/hexa_fc_main.cpp).
  const bool true_state_feedback;
  const double controller_rate_hz;
  const std::uint64_t controller_divider;
  const std::uint64_t fc_divider;
};

}  // namespace hilbench::server
