#pragma once
// All of the vehicle's emulated DroneCAN nodes behind one transport: six ESCs, the IMU, the
// magnetometer, the RC receiver, the battery monitor and (optionally) the true-state AHRS.
// Node IDs and rates are in docs/can-interface.md. Fed with plain numbers by the plant side;
// knows nothing of the plant itself. No allocation after construction.
#include <array>
#include <cstdint>
#include <vector>

#include "hilbench/can/nodes/esc_node.hpp"
#include "hilbench/can/nodes/sensor_nodes.hpp"

namespace hilbench::can {

inline constexpr int kVehicleEscCount = 6;

struct VehicleNodesConfig {
  bool can_fd = false;
  std::array<EscNodeConfig, kVehicleEscCount> escs{};
  SensorNodeConfig imu{30};
  SensorNodeConfig magnetometer{31};
  SensorNodeConfig ahrs{32};
  bool ahrs_enabled = false;
  SensorNodeConfig rc_receiver{40};
  double rc_rate_hz = 50.0;
  SensorNodeConfig battery{50};
  double battery_rate_hz = 1.0;
};

/// Defaults of docs/can-interface.md: ESC k is node 21 + k with index k.
VehicleNodesConfig default_vehicle_nodes_config();

class VehicleNodes {
 public:
  VehicleNodes(const VehicleNodesConfig& config, Transport& transport);

  /// The CAN filters for what these nodes consume (RawCommand, ArmingStatus, SafetyState and
  /// service frames addressed to one of them), for Transport::set_filters().
  std::vector<CanFilter> acceptance_filters() const;

  /// Every received frame goes to every node (each filters what it consumes).
  void accept(const CanFrame& frame, std::int64_t now_ns);
  /// NodeStatus of every node, ESC telemetry and battery when due.
  void poll(std::int64_t now_ns, const std::array<EscTelemetry, kVehicleEscCount>& escs,
            const BatteryReading& battery);
  /// True once per RC period: the caller then publishes the sticks with rc().publish().
  bool rc_due(std::int64_t now_ns);
  /// The motor commands the ESCs apply now (0..8191).
  std::array<int, kVehicleEscCount> esc_commands(std::int64_t now_ns);

  ImuNode& imu() { return imu_; }
  MagnetometerNode& magnetometer() { return magnetometer_; }
  AhrsNode& ahrs() { return ahrs_; }
  const AhrsNode& ahrs() const { return ahrs_; }
  RcReceiverNode& rc() { return rc_; }
  const EscNode& esc(int k) const { return escs_[static_cast<std::size_t>(k)]; }
  EscNode& esc(int k) { return escs_[static_cast<std::size_t>(k)]; }
  const VehicleNodesConfig& config() const { return config_; }

 private:
  static std::array<EscNode, kVehicleEscCount> make_escs(const VehicleNodesConfig& config,
                                                         Transport& transport);
  VehicleNodesConfig config_;
  std::array<EscNode, kVehicleEscCount> escs_;
  ImuNode imu_;
  MagnetometerNode magnetometer_;
  AhrsNode ahrs_;
  RcReceiverNode rc_;
  BatteryNode battery_;
  std::int64_t next_rc_ns_ = 0;
  std::int64_t next_battery_ns_ = 0;
};

}  // namespace hilbench::can
