#pragma once
// hilbench.debug.AttitudeEstimate (can_bridge/dsdl/hilbench/debug/20303.AttitudeEstimate.uavcan):
// the flight controller's attitude estimate, Euler angles in the paper's order [pitch, roll,
// yaw], as saturated int16 in units of 1e-4 rad. Sent by hexa-fc after every control step,
// decoded by the bench into its telemetry (docs/can-interface.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace hilbench::can::attitude_estimate {

inline constexpr std::uint16_t kDataTypeId = 20303;
inline constexpr double kRadPerUnit = 1e-4;

/// An angle in radians to the message's units: rounded to the nearest unit, saturated at the
/// int16 range (+-3.2767 rad), NaN as 0.
inline std::int16_t to_units(double rad) {
  if (!std::isfinite(rad)) return rad > 0 ? INT16_MAX : (rad < 0 ? INT16_MIN : 0);
  const double u = std::round(rad / kRadPerUnit);
  return static_cast<std::int16_t>(std::clamp(u, double{INT16_MIN}, double{INT16_MAX}));
}

inline double to_rad(std::int16_t units) { return static_cast<double>(units) * kRadPerUnit; }

}  // namespace hilbench::can::attitude_estimate
