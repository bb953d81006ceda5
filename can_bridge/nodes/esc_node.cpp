#include "hilbench/can/nodes/esc_node.hpp"

#include <algorithm>
#include <cmath>

#include "hilbench/can/nodes/periodic.hpp"
#include "hilbench/dsdl/ardupilot/indication/SafetyState.hpp"
#include "hilbench/dsdl/uavcan/equipment/esc/RawCommand.hpp"
#include "hilbench/dsdl/uavcan/equipment/esc/Status.hpp"
#include "hilbench/dsdl/uavcan/equipment/esc/StatusExtended.hpp"
#include "hilbench/dsdl/uavcan/equipment/safety/ArmingStatus.hpp"

namespace hilbench::can {
namespace {

namespace esc = dsdl::uavcan::equipment::esc;
using dsdl::ardupilot::indication::SafetyState;
using dsdl::uavcan::equipment::safety::ArmingStatus;

constexpr Subscription kSubscriptions[] = {
    {TransferKind::kMessage, esc::RawCommand::kDefaultDataTypeId, esc::RawCommand::kSignature},
    {TransferKind::kMessage, ArmingStatus::kDefaultDataTypeId, ArmingStatus::kSignature},
    {TransferKind::kMessage, SafetyState::kDefaultDataTypeId, SafetyState::kSignature},
};

// An integer telemetry field from a value that may be unknown (NaN): 0 then, else clamped to
// the field's range (float16 fields carry NaN as it is; integers cannot).
double bounded(double value, double lo, double hi) {
  return std::isfinite(value) ? std::clamp(value, lo, hi) : 0.0;
}

NodeIdentity esc_identity(const EscNodeConfig& config) {
  NodeIdentity id;
  id.node_id = config.node_id;
  id.name = "org.hilbench.esc";
  id.unique_id = derive_unique_id(config.instance, id.name, config.node_id);
  id.node_status_priority = priority::kLow;
  return id;
}

}  // namespace

EscNode::EscNode(const EscNodeConfig& config, Transport& transport, bool can_fd)
    : config_(config), core_(esc_identity(config), transport, can_fd, kSubscriptions) {
  // Without a gate the ESC is "armed" from power-up, like AP_Periph without a safety switch.
  armed_ = config.arming_gate == ArmingGate::kNone;
}

void EscNode::set_faults(const EscFaults& faults, std::int64_t now_ns) {
  if (faults.stuck && !faults_.stuck) stuck_command_ = command(now_ns);
  faults_ = faults;
}

void EscNode::accept(const CanFrame& frame, std::int64_t now_ns) {
  if (faults_.silent) return;  // a dead node hears nothing
  const ReceivedTransfer* t = core_.accept(frame, now_ns);
  if (t == nullptr) return;
  const std::uint16_t dtid = t->header.data_type_id;
  if (dtid == esc::RawCommand::kDefaultDataTypeId) {
    esc::RawCommand msg;
    if (!decode_transfer(*t, msg)) {
      core_.count_decode_error();
      return;
    }
    if (msg.cmd.size() <= config_.esc_index) {
      ++counters_.commands_not_for_us;
      command_ = 0;  // "no command for me": stop, as Sapog does
      return;
    }
    int value = msg.cmd[config_.esc_index];
    if (value < 0) {
      ++counters_.negative_clamped;
      value = 0;
    }
    if (!armed_) {
      ++counters_.gated;
      value = 0;
    } else {
      ++counters_.commands;
    }
    command_ = value;
    has_command_ = true;
    timed_out_ = false;
    last_command_ns_ = now_ns;
  } else if (dtid == ArmingStatus::kDefaultDataTypeId) {
    ArmingStatus msg;
    if (!decode_transfer(*t, msg)) {
      core_.count_decode_error();
      return;
    }
    if (config_.arming_gate == ArmingGate::kArmingStatus) {
      armed_ = msg.status == ArmingStatus::STATUS_FULLY_ARMED;
      if (!armed_) command_ = 0;
    }
  } else if (dtid == SafetyState::kDefaultDataTypeId) {
    SafetyState msg;
    if (!decode_transfer(*t, msg)) {
      core_.count_decode_error();
      return;
    }
    if (config_.arming_gate == ArmingGate::kSafetyState) {
      armed_ = msg.status == SafetyState::STATUS_SAFETY_OFF;
      if (!armed_) command_ = 0;
    }
  }
}

int EscNode::command(std::int64_t now_ns) {
  if (faults_.stuck) return stuck_command_;
  if (!has_command_) return 0;
  if (config_.command_timeout_s > 0.0 && !timed_out_ &&
      static_cast<double>(now_ns - last_command_ns_) > config_.command_timeout_s * 1e9) {
    timed_out_ = true;
    ++counters_.timeouts;
  }
  return timed_out_ ? 0 : command_;
}

void EscNode::poll(std::int64_t now_ns, const EscTelemetry& telemetry) {
  if (faults_.silent) return;
  core_.poll(now_ns);
  if (due(now_ns, next_status_ns_, config_.status_rate_hz)) {
    if (faults_.report_errors) ++error_count_;
    esc::Status status;
    status.error_count = error_count_;
    status.voltage = static_cast<float>(telemetry.voltage_v);
    status.current = static_cast<float>(telemetry.current_a);
    status.temperature = static_cast<float>(telemetry.temperature_k);
    // int18 saturates in the codec; round to the nearest rpm here.
    status.rpm =
        static_cast<std::int32_t>(std::lround(bounded(telemetry.rpm, -131072.0, 131071.0)));
    status.power_rating_pct =
        static_cast<std::uint8_t>(std::lround(bounded(telemetry.power_rating_pct, 0.0, 127.0)));
    status.esc_index = config_.esc_index;
    core_.publish(status, priority::kLow, now_ns);
  }
  if (config_.status_extended_rate_hz > 0.0 &&
      due(now_ns, next_extended_ns_, config_.status_extended_rate_hz)) {
    esc::StatusExtended ext;
    const int pct = static_cast<int>(std::lround(100.0 * command(now_ns) / 8191.0));
    ext.input_pct = static_cast<std::uint8_t>(std::clamp(pct, 0, 100));
    ext.output_pct = ext.input_pct;
    ext.motor_temperature_degC = static_cast<std::int16_t>(
        std::lround(bounded(telemetry.motor_temperature_degc, -256.0, 255.0)));
    ext.motor_angle = 0;
    ext.status_flags = 0;
    ext.esc_index = config_.esc_index;
    core_.publish(ext, priority::kLow, now_ns);
  }
}

}  // namespace hilbench::can
