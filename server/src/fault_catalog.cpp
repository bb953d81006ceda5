#include "hilbench/server/fault_catalog.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "hilbench/dsdl/registry.hpp"

namespace hilbench::server {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Motor indices follow the mixer's numbering, 1..6 (docs/CONVENTIONS.md).
constexpr FaultParameter kMotor{"motor", 1, 6, true, kNaN};
constexpr FaultParameter kMotorLoss[] = {kMotor, {"thrust_fraction", 0, 1, false, 0.0}};
constexpr FaultParameter kMotorOnly[] = {kMotor};
constexpr FaultParameter kImuBias[] = {
    {"gyro_x_rad_s", -10, 10, false, 0.0}, {"gyro_y_rad_s", -10, 10, false, 0.0},
    {"gyro_z_rad_s", -10, 10, false, 0.0}, {"accel_x_m_s2", -50, 50, false, 0.0},
    {"accel_y_m_s2", -50, 50, false, 0.0}, {"accel_z_m_s2", -50, 50, false, 0.0}};
constexpr FaultParameter kImuNoise[] = {{"gyro_noise_rad_s", 0, 10, false, 0.0},
                                        {"accel_noise_m_s2", 0, 50, false, 0.0}};
constexpr FaultParameter kGyroSaturation[] = {{"limit_rad_s", 0, 100, false, kNaN}};
constexpr FaultParameter kMag[] = {{"x_gauss", -10, 10, false, 0.0},
                                   {"y_gauss", -10, 10, false, 0.0},
                                   {"z_gauss", -10, 10, false, 0.0}};
constexpr FaultParameter kRate[] = {{"rate", 0, 1, false, 1.0}};
constexpr FaultParameter kDelay[] = {{"delay_ms", 0, 1000, false, kNaN},
                                     {"rate", 0, 1, false, 1.0}};
constexpr FaultParameter kBusOff[] = {{"duration_s", 0, 60, false, kNaN}};
// Priority 0 wins every arbitration (docs/can-interface.md); a babbler at 0 starves the bus.
constexpr FaultParameter kBabbling[] = {{"rate_hz", 1, 20000, false, kNaN},
                                        {"priority", 0, 31, true, 0.0}};
constexpr FaultParameter kBusLoad[] = {{"load_percent", 0, 100, false, kNaN}};
constexpr FaultParameter kOverrun[] = {{"stall_ms", 0, 1000, false, kNaN}};

constexpr FaultInfo kCatalog[] = {
    {FaultKind::kMotorLoss, "motor_loss", "rotor gives thrust_fraction of its thrust (0: lost)",
     kMotorLoss, false},
    {FaultKind::kMotorStuck, "motor_stuck", "ESC holds its current command, ignores new ones",
     kMotorOnly, false},
    {FaultKind::kEscError, "esc_error", "ESC reports errors in its Status", kMotorOnly, false},
    {FaultKind::kEscSilent, "esc_silent", "ESC sends no Status and ignores commands", kMotorOnly,
     false},
    {FaultKind::kImuSilent, "imu_silent", "no RawIMU frames", {}, false},
    {FaultKind::kImuFrozen, "imu_frozen", "the last IMU sample repeated", {}, false},
    {FaultKind::kImuBias, "imu_bias", "a step in gyro and accelerometer bias", kImuBias, false},
    {FaultKind::kImuNoise, "imu_noise", "extra white noise on gyro and accelerometer", kImuNoise,
     false},
    {FaultKind::kGyroSaturation, "gyro_saturation", "gyro rates clipped at limit_rad_s",
     kGyroSaturation, false},
    {FaultKind::kMagDisturbance, "mag_disturbance", "an offset on the magnetic field", kMag, false},
    {FaultKind::kCanDrop, "can_drop", "frames of the target dropped", kRate, true},
    {FaultKind::kCanDelay, "can_delay", "frames of the target delayed by delay_ms", kDelay, true},
    {FaultKind::kCanDuplicate, "can_duplicate", "frames of the target sent twice", kRate, true},
    {FaultKind::kCanCorrupt, "can_corrupt", "one payload bit of frames of the target flipped",
     kRate, true},
    {FaultKind::kBusOff, "bus_off", "the vehicle's nodes neither send nor receive", kBusOff, false},
    {FaultKind::kBabblingNode, "babbling_node", "a node floods the bus at rate_hz", kBabbling,
     false},
    {FaultKind::kBusLoad, "bus_load", "extra low-priority frames loading the bus", kBusLoad, false},
    {FaultKind::kFcRestart,
     "fc_restart",
     "RestartNode request to the flight controller",
     {},
     false},
    {FaultKind::kFcOverrun, "fc_overrun", "the flight controller stalls one loop by stall_ms",
     kOverrun, false},
};

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

std::span<const FaultInfo> fault_catalog() { return kCatalog; }

const FaultInfo& fault_info(FaultKind kind) { return kCatalog[static_cast<std::size_t>(kind)]; }

std::optional<FaultKind> fault_kind_from_name(std::string_view name) {
  for (const FaultInfo& f : kCatalog) {
    if (f.name == name) return f.kind;
  }
  return std::nullopt;
}

std::string check_fault_parameters(FaultKind kind, std::span<const double> values) {
  const FaultInfo& info = fault_info(kind);
  for (std::size_t i = 0; i < info.parameters.size(); ++i) {
    const FaultParameter& p = info.parameters[i];
    const double v = i < values.size() ? values[i] : p.default_value;
    const std::string head = std::string(info.name) + ": " + std::string(p.name) + " = ";
    if (!std::isfinite(v)) return head + number(v) + " is not a finite number";
    if (v < p.min || v > p.max) {
      return head + number(v) + " is outside [" + number(p.min) + ", " + number(p.max) + "]";
    }
    if (p.integer && v != std::floor(v)) return head + number(v) + " is not a whole number";
  }
  return "";
}

std::string check_fault_target(std::string_view target) {
  if (target == "all") return "";
  if (target.starts_with("id:")) {
    const std::string digits(target.substr(3));
    char* end = nullptr;
    errno = 0;
    const unsigned long long id = std::strtoull(digits.c_str(), &end, 0);
    if (digits.empty() || *end != '\0' || errno != 0 || id > 0x1FFFFFFFULL) {
      return "target '" + std::string(target) +
             "': an id must be a 29-bit CAN ID, e.g. id:0x0403E90A";
    }
    return "";
  }
  for (const dsdl::TypeInfo& t : dsdl::kTypes) {
    if (t.full_name == target) return "";
  }
  return "target '" + std::string(target) +
         "' is not \"all\", id:0x... or a DroneCAN data type of the bench (e.g. "
         "uavcan.equipment.ahrs.RawIMU)";
}

}  // namespace hilbench::server
