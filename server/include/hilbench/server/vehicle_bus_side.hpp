#pragma once
// The vehicle's side of a DroneCAN bench, for lockstep and real-time runs alike: the emulated
// nodes (ESCs, IMU, magnetometer, RC receiver, battery, true-state AHRS) fed from the plant, the
// bench's "pilot" that turns the run's reference into RC sticks, and the power model behind the
// ESC and battery telemetry. Frames go out through the transport given; received frames come in
// through accept(). Nothing here allocates after construction.
//
// Per physics tick t, before_controller():
//   1. true-state runs: the AHRS node publishes the truth (ahrs.Solution) on controller ticks
//   2. RC period: the pilot publishes the sticks: the reference r(t) as angles, r'(t) on the
//      feed-forward channels, and a throttle from an altitude hold on the true altitude (the
//      flight controller has no altitude sensor on this bus)
//   3. ESC telemetry, battery, NodeStatus when due
#include <cstdint>

#include "hilbench/can/nodes/vehicle_nodes.hpp"
#include "hilbench/controller/altitude_hold.hpp"
#include "hilbench/fc_node/flight_controller_node.hpp"
#include "hilbench/plant/hexarotor_plant.hpp"
#include "hilbench/plant/imu_model.hpp"
#include "hilbench/plant/power_model.hpp"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/reference_program.hpp"

namespace hilbench::server {

/// The node configuration the bench config implies (IDs, rates, ESC behaviour).
can::VehicleNodesConfig vehicle_nodes_config(const BenchConfig& config);
fc_node::FlightControllerNodeConfig flight_controller_node_config(const BenchConfig& config);
/// hexa-fc's loop rule: one control step per round(sensors.imu.rate_hz / controller.rate_hz)
/// IMU samples received, at least 1 (hexa_fc_main.cpp steps on it; a lockstep bench waits on it).
std::uint64_t flight_controller_imu_divider(const BenchConfig& config);
plant::PowerParams power_params(const BenchConfig& config);

class VehicleBusSide {
 public:
  VehicleBusSide(const BenchConfig& config, const plant::HexarotorPlant& plant,
                 can::Transport& transport);

  void accept(const can::CanFrame& frame, std::int64_t now_ns) { nodes_.accept(frame, now_ns); }
  void publish_imu(const plant::ImuSample& sample, std::int64_t now_ns);
  /// RESET: the ESCs forget their last commands (a flight controller stopped while armed, e.g.
  /// restarted by a bench that owns it, must not release the vehicle from its stand).
  void forget_esc_commands() {
    for (int k = 0; k < can::kVehicleEscCount; ++k) nodes_.esc(k).forget_command();
  }
  /// The flight controller of the model in use (a model change may switch the true-state AHRS
  /// and change the controller's rate, which the arm switch's rule counts commands at).
  void set_flight_controller(bool true_state_feedback, double controller_rate_hz) {
    true_state_feedback_ = true_state_feedback;
    controller_rate_hz_ = controller_rate_hz;
  }
  void publish_mag(const Eigen::Vector3d& field_body_gauss, std::int64_t now_ns);
  void before_controller(double time_s, std::int64_t now_ns, const plant::PlantState& truth,
                         const plant::ActuatorInput& actuators, bool controller_tick);
  std::array<int, can::kVehicleEscCount> esc_commands(std::int64_t now_ns) {
    return nodes_.esc_commands(now_ns);
  }
  /// The altitude the pilot holds at the last RC frame.
  double altitude_reference_m() const { return altitude_ref_m_; }
  const can::VehicleNodes& nodes() const { return nodes_; }
  /// What the pilot flies (configured signals by default); the real-time bench changes it.
  ReferenceProgram& program() { return program_; }
  const ReferenceProgram& program() const { return program_; }
  /// The set-point of the last RC frame.
  const PilotSetpoint& setpoint() const { return setpoint_; }
  /// The throttle stick of the last RC frame, 0..1.
  double throttle_fraction() const { return throttle_fraction_; }
  bool esc_timed_out(int k) const { return nodes_.esc(k).timed_out(); }
  /// Injected ESC faults (fault_state.hpp), in effect at once.
  void set_esc_faults(int k, const can::EscFaults& faults, std::int64_t now_ns) {
    nodes_.esc(k).set_faults(faults, now_ns);
  }
  double battery_voltage_v() const { return power_reading_.voltage_v; }
  double battery_current_a() const { return power_reading_.current_a; }

 private:
  void publish_sticks(double time_s, const plant::PlantState& truth, std::int64_t now_ns);

  const BenchConfig& config_;
  bool true_state_feedback_;   ///< publish ahrs.Solution on controller ticks
  double controller_rate_hz_;  ///< controller.rate_hz of the model in use
  can::VehicleNodes nodes_;
  controller::AltitudeHold pilot_;
  controller::AltitudeHoldState pilot_state_{};
  plant::PowerModel power_;
  plant::PowerState power_state_{};
  double rc_period_s_;
  double physics_period_s_;
  double altitude_ref_m_ = 0.0;
  ReferenceProgram program_{};
  PilotSetpoint setpoint_{};
  double throttle_fraction_ = 0.0;
  plant::PowerReading power_reading_{};
  bool switch_up_ = false;  ///< the arm switch went up for good (publish_sticks)
};

}  // namespace hilbench::server
