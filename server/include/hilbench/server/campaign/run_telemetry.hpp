#pragma once
// A run's telemetry as the campaign runner received it over DDS, one series per topic, times in
// bench seconds (stamp_ns / 1e9, counted from the bench's last RESET). The checks
// (checks.hpp) judge a run from this and nothing else.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hilbench::server::campaign {

/// hilbench/vehicle_state joined with the pilot's reference at its stamp (reference_at) and the
/// latest hilbench/controller_state at or before it.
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

/// One statistics window of the physics loop (hilbench/timing_statistics, top level): how late
/// the real-time bench ran (realtime_validity.hpp).
struct RealtimeWindow {
  double t_s = 0.0;                 ///< the window's stamp: its end, in bench time
  double wake_max_ms = 0.0;         ///< the latest wake-up against its deadline in the window
  std::uint64_t skipped_ticks = 0;  ///< cumulative since the bench started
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
  std::vector<RealtimeWindow> realtime;  ///< in the order they arrived (not sorted)
  std::vector<EventSample> events;
};

/// One hilbench/rc_reference sample.
struct ReferencePoint {
  double t_s = 0.0;
  std::array<double, 3> reference_deg{};  ///< paper order [pitch, roll, yaw]
  double altitude_m = 0.0;
};

/// The pilot's reference at t_s from its samples (sorted by time): linear between the two
/// samples around t_s (yaw the shorter way round, then wrapped into (-180, 180]), the last one
/// after them; nullopt before the first. The bench publishes the reference at the RC rate
/// (50 Hz) and vehicle_state faster (250 Hz): holding the sample before would count the
/// reference's own motion since as tracking error (up to 20 ms of it, 0.2 deg on the paper's
/// 20 deg yaw sine), and much more after a sample lost on the way (best effort). Between the
/// samples of a smooth reference the line is within r'' dt^2 / 8 of it (5e-4 deg for the
/// paper's sines); a step is spread over the one RC period it falls in.
/// `cursor` carries the search from one call to the next (0 to start; times non-decreasing).
/// `breaks_s` (sorted): times where the reference program changed (the runner's step starts),
/// across which nothing is interpolated: before a break the sample before holds, from it the
/// sample after.
std::optional<ReferencePoint> reference_at(const std::vector<ReferencePoint>& samples, double t_s,
                                           std::size_t& cursor,
                                           const std::vector<double>& breaks_s = {});

/// The tracking error reference - angle of one axis, yaw wrapped into (-180, 180].
double tracking_error_deg(const AttitudeSample& s, int axis);

/// Writes the attitude series (and the ESC commands held from the latest ESC sample) as CSV with
/// a header: t_s, pitch_deg, roll_deg, yaw_deg, ref_pitch_deg, ref_roll_deg, ref_yaw_deg,
/// altitude_m, ref_altitude_m, failsafe, cmd_1..cmd_6, ctrl_err_{pitch,roll,yaw}_deg (the
/// controller's own error, nan where it reported none) (scripts/plot_campaign_run.py reads it).
void write_telemetry_csv(const std::string& path, const RunTelemetry& telemetry);

}  // namespace hilbench::server::campaign
