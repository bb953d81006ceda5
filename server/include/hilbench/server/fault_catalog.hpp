#pragma once
// The faults a bench can inject, by name, with their parameters: the one list that the DDS
// command INJECT_FAULT (Command.idl), the campaign files' `faults:` entries and the bench's fault
// injector agree on. Compare ArduPilot's SIM_* parameters and CANoe's frame manipulation.
//
// On the wire an INJECT_FAULT command carries name = the fault's name, values[i] = parameter i
// in the order listed here (unused trailing values 0) and text = the target of a CAN fault
// (a DroneCAN data type's full name, e.g. "uavcan.equipment.ahrs.RawIMU", "id:0x1234" for one
// 29-bit CAN ID, or "all"); CLEAR_FAULT carries name = a fault's name or "all".
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hilbench::server {

enum class FaultKind : std::uint8_t {
  // motor/ESC
  kMotorLoss,   ///< rotor k gives thrust_fraction of its thrust (0: lost)
  kMotorStuck,  ///< ESC k holds the command it had; later commands are ignored
  kEscError,    ///< ESC k reports errors in its Status (error_count grows)
  kEscSilent,   ///< ESC k sends no Status and ignores commands (then times out)
  // sensors
  kImuSilent,       ///< no RawIMU frames
  kImuFrozen,       ///< the last sample is sent again and again
  kImuBias,         ///< a step in gyro and accelerometer bias
  kImuNoise,        ///< extra white noise on gyro and accelerometer
  kGyroSaturation,  ///< gyro rates clipped at limit_rad_s
  kMagDisturbance,  ///< an offset added to the magnetic field
  // CAN
  kCanDrop,       ///< frames of the target dropped with probability rate
  kCanDelay,      ///< frames of the target delayed by delay_ms with probability rate
  kCanDuplicate,  ///< frames of the target sent twice with probability rate
  kCanCorrupt,    ///< a payload bit of frames of the target flipped with probability rate
  kBusOff,        ///< the vehicle's nodes neither send nor receive for duration_s
  kBabblingNode,  ///< a node floods the bus with frames of priority at rate_hz
  kBusLoad,       ///< extra low-priority frames that load the bus by load_percent
  // flight controller
  kFcRestart,  ///< uavcan.protocol.RestartNode to the flight controller
  kFcOverrun,  ///< the flight controller is told to stall one loop by stall_ms
};

struct FaultParameter {
  std::string_view name;  ///< e.g. "motor", "rate"; unit in the name where there is one
  double min = 0.0;
  double max = 0.0;
  bool integer = false;
  double default_value = 0.0;  ///< used when a campaign file leaves it out (NaN: required)
};

struct FaultInfo {
  FaultKind kind;
  std::string_view name;  ///< e.g. "motor_loss"
  std::string_view description;
  std::span<const FaultParameter> parameters;  ///< at most 6, in wire order
  bool takes_target = false;                   ///< CAN frame faults: text names the frames
};

/// Every fault, in FaultKind order.
std::span<const FaultInfo> fault_catalog();
const FaultInfo& fault_info(FaultKind kind);
/// nullopt when no fault has that name.
std::optional<FaultKind> fault_kind_from_name(std::string_view name);

/// Checks values against the catalogue; returns "" when valid, else one line naming the
/// parameter, its value and its range (e.g. "motor_loss: motor = 7 is outside [1, 6]").
std::string check_fault_parameters(FaultKind kind, std::span<const double> values);
/// Checks a CAN fault's target text ("all", "id:0x..." up to 29 bits, or a known DroneCAN data
/// type's full name); returns "" when valid, else why not.
std::string check_fault_target(std::string_view target);

}  // namespace hilbench::server
