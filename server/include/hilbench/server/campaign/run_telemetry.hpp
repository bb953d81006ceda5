#pragma once
// A run's telemetry as the campaign runner received it over DDS, one series per topic, times in
// bench seconds (stamp_ns / 1e9, counted from the bench's last RESET). The checks
// (checks.hpp) judge a run from this and nothing else.
#include <array>
#include <string>
#include <vector>

namespace hilbench::server::campaign {

/// hilbench/vehicle_state joined with the latest hilbench/rc_reference and
/// hilbench/controller_state at or before it.
struct AttitudeSample {
  double t_s = 0.0;
  std::array<double, 3> angle_deg{};      ///< paper order [pitch, roll, yaw]
  std::array<double, 3> reference_deg{};  ///< the pilot's reference
  double altitude_m = 0.0;
  double altitude_reference_m = 0.0;
  int failsafe = 0;  ///< hilbench::Failsafe; 0 none
  bool fc_armed = false;
  /// reference - the flight controller's own estimate, when it reported one (controller_state
  /// error_from_controller); yaw wrapped.
  std::array<double, 3> controller_error_deg{};
  bool has_controller_error = false;
};

struct EscSample {
  double t_s = 0.0;
  std::array<int, 6> command_raw{};
  std::array<bool, 6> timed_out{};
  std::array<float, 6> rpm{};
};

/// One closed-loop-latency window of hilbench/timing_statistics.
struct LatencySample {
  double t_s = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};

struct EventSample {
  double t_s = 0.0;
  std::string code;  ///< e.g. "fault_injected", "esc_timeout"
  std::string message;
};

struct RunTelemetry {
  std::vector<AttitudeSample> attitude;
  std::vector<EscSample> esc;
  std::vector<LatencySample> latency;
  std::vector<EventSample> events;
};

/// The tracking error reference - angle of one axis, yaw wrapped into (-180, 180].
double tracking_error_deg(const AttitudeSample& s, int axis);

/// Writes the attitude series (and the ESC commands held from the latest ESC sample) as CSV with
/// a header: t_s, pitch_deg, roll_deg, yaw_deg, ref_pitch_deg, ref_roll_deg, ref_yaw_deg,
/// altitude_m, ref_altitude_m, failsafe, cmd_1..cmd_6, ctrl_err_{pitch,roll,yaw}_deg (the
/// controller's own error, nan where it reported none) (scripts/plot_campaign_run.py reads it).
void write_telemetry_csv(const std::string& path, const RunTelemetry& telemetry);

}  // namespace hilbench::server::campaign
