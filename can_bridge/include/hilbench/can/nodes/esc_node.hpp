#pragma once
// An emulated DroneCAN ESC (one per motor), behaving like AP_Periph's ESC firmware
// (docs/dronecan-protocol.md §9-10):
//   - esc.RawCommand: takes cmd[esc_index] only; a command shorter than esc_index + 1 means
//     "nothing for me" (motor stops, like Sapog); negative values clamp to 0 (no reversing);
//     values above 8191 cannot occur (int14 saturates in the codec).
//   - command timeout: no RawCommand for command_timeout_s (0 = never) stops the motor.
//   - optional gating: with arming_gate, the motor stays at 0 until the flight controller says
//     ArmingStatus FULLY_ARMED (255) or SafetyState SAFETY_OFF (255); the opposite message
//     stops it again.
//   - esc.Status at status_rate_hz and esc.StatusExtended at status_extended_rate_hz (0 = off)
//     with the telemetry the plant side supplies (rpm, voltage, current, temperature in K).
//   - injected faults (EscFaults, set by the bench): silent (sends nothing, not even NodeStatus,
//     and ignores every frame; the command timeout then stops the motor), stuck (applies the
//     command it applied when the fault came, whatever it is sent, timeout or not) and
//     report_errors (error_count + 1 at every esc.Status; it never goes down again).
// Everything the node does happens in accept()/poll(); no allocation after construction.
#include <cstdint>
#include <optional>

#include "hilbench/can/nodes/node_core.hpp"

namespace hilbench::can {

enum class ArmingGate { kNone, kArmingStatus, kSafetyState };

struct EscNodeConfig {
  std::uint8_t node_id = 21;
  std::uint8_t esc_index = 0;  ///< position in RawCommand.cmd and esc.Status.esc_index
  double status_rate_hz = 50.0;
  double status_extended_rate_hz = 5.0;
  double command_timeout_s = 0.2;
  ArmingGate arming_gate = ArmingGate::kNone;
  std::string instance = "hilbench";  ///< salt of the unique ID
};

/// What the motor model says right now; NaN = unknown (sent as NaN, as the DSDL asks).
struct EscTelemetry {
  double rpm = 0.0;
  double voltage_v = 0.0;
  double current_a = 0.0;
  double temperature_k = 0.0;
  double motor_temperature_degc = 0.0;
  double power_rating_pct = 0.0;  ///< 0..100: command / full scale
};

/// Faults a bench injects into this ESC (all off: a healthy ESC).
struct EscFaults {
  bool silent = false;
  bool stuck = false;
  bool report_errors = false;
};

struct EscCounters {
  std::uint64_t commands = 0;             ///< RawCommand transfers that carried our index
  std::uint64_t commands_not_for_us = 0;  ///< RawCommand shorter than our index + 1
  std::uint64_t negative_clamped = 0;
  std::uint64_t timeouts = 0;  ///< times the command timeout stopped the motor
  std::uint64_t gated = 0;     ///< commands ignored while not armed / safety on
};

class EscNode {
 public:
  EscNode(const EscNodeConfig& config, Transport& transport, bool can_fd);

  void accept(const CanFrame& frame, std::int64_t now_ns);
  /// NodeStatus and telemetry when due.
  void poll(std::int64_t now_ns, const EscTelemetry& telemetry);
  /// The command the motor sees now (0..8191), after timeout and gating.
  int command(std::int64_t now_ns);
  /// Forgets the last RawCommand (the motor stops until the next one): the bench's RESET, after
  /// which nothing a flight controller commanded before counts.
  void forget_command() {
    has_command_ = false;
    command_ = 0;
    timed_out_ = false;
  }
  /// True while the command timeout holds the motor stopped (until the next RawCommand).
  bool timed_out() const { return timed_out_; }
  /// Takes effect at once; a stuck fault holds command(now_ns) as it is now.
  void set_faults(const EscFaults& faults, std::int64_t now_ns);
  const EscFaults& faults() const { return faults_; }
  std::uint32_t error_count() const { return error_count_; }

  const EscCounters& counters() const { return counters_; }
  const NodeCore& core() const { return core_; }
  std::uint8_t esc_index() const { return config_.esc_index; }

 private:
  EscNodeConfig config_;
  NodeCore core_;
  EscCounters counters_{};
  int command_ = 0;
  bool has_command_ = false;
  std::int64_t last_command_ns_ = 0;
  bool timed_out_ = false;
  bool armed_ = false;
  std::uint32_t error_count_ = 0;
  EscFaults faults_{};
  int stuck_command_ = 0;
  std::int64_t next_status_ns_ = 0;
  std::int64_t next_extended_ns_ = 0;
};

}  // namespace hilbench::can
