#pragma once
// The plain values that cross between the bench's real-time thread and its other threads through
// bounded lock-free queues (plant::SpscQueue): commands in; telemetry, tick timing, bus frames,
// events and command outcomes out. All trivially copyable and of fixed size, so a queue slot is
// a copy and nothing allocates on the real-time side.
#include <array>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "hilbench/can/can_frame.hpp"
#include "hilbench/server/fault_command.hpp"
#include "hilbench/server/reference_shape.hpp"

namespace hilbench::server {

/// Copies text into a fixed char array, truncated, always NUL-terminated.
template <std::size_t N>
void copy_text(std::array<char, N>& out, std::string_view text) {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  std::memcpy(out.data(), text.data(), n);
  out[n] = '\0';
}
template <std::size_t N>
std::string_view text_of(const std::array<char, N>& in) {
  return {in.data(), ::strnlen(in.data(), N)};
}

enum class BenchCommandKind : std::uint8_t {
  kReset,
  kArm,
  kDisarm,
  kSetReference,  ///< values: pitch, roll, yaw [deg], altitude [m]: hold them
  kSetRcProfile,  ///< profile: 0 config signals, 1 the default mission
  kSetModel,      ///< new disturbances/perturbations: the model travels separately
  kPause,
  kResume,
  kStartRecording,  ///< handled outside the real-time thread
  kStopRecording,   ///< handled outside the real-time thread
  kShutdown,
  kInjectFault,          ///< fault: kind, values, target (fault_state.hpp says what each does)
  kClearFault,           ///< fault: kind, or all
  kSetReferenceProgram,  ///< reference: one campaign step's references, timed from this tick
  kAdvance,              ///< lockstep: values[0] seconds of bench time to run (realtime_bench.hpp)
};

/// A command that passed validation, for the real-time thread.
struct BenchCommand {
  std::uint32_t id = 0;
  BenchCommandKind kind = BenchCommandKind::kReset;
  std::array<double, 4> values{};
  int profile = 0;
  FaultCommand fault{};
  StepReference reference{};
};

struct CommandOutcome {
  std::uint32_t id = 0;
  std::int64_t sim_ns = 0;  ///< the bench time at which it was applied (the ack's stamp)
  bool done = false;
  std::array<char, 160> message{};
};

/// How old (bench time since it arrived) the flight controller's last AttitudeEstimate may be
/// and still count as its current estimate in TelemetrySample: 0.1 s, 100 control periods of
/// hexa-fc at 1 kHz, 5 at the slowest rate it allows (50 Hz).
inline constexpr std::int64_t kFcEstimateMaxAge_ns = 100'000'000;

/// One snapshot of the vehicle as the bench sees it, at the telemetry rate.
struct TelemetrySample {
  std::uint64_t tick = 0;
  std::int64_t sim_ns = 0;   ///< bench time since the run (re)started
  std::int64_t wall_ns = 0;  ///< CLOCK_REALTIME, for the recording
  // truth
  std::array<double, 3> position_ned_m{};
  std::array<double, 3> velocity_ned_m_s{};
  std::array<double, 3> euler_deg{};  ///< paper order [pitch, roll, yaw]
  std::array<double, 3> body_rate_rad_s{};
  std::array<double, 4> quaternion_wxyz{};
  bool on_ground = false;
  // the last IMU sample sent
  std::array<double, 3> accel_m_s2{};
  std::array<double, 3> gyro_rad_s{};
  double imu_interval_s = 0.0;
  // ESCs and power
  std::array<int, 6> esc_command{};
  std::array<double, 6> rotor_speed_rad_s{};
  std::array<bool, 6> esc_timed_out{};
  std::array<std::uint32_t, 6> esc_timeouts{};
  double battery_voltage_v = 0.0;
  double battery_current_a = 0.0;
  // what the pilot flies
  std::array<double, 3> reference_deg{};
  double altitude_reference_m = 0.0;
  bool arm_switch = false;
  double throttle_fraction = 0.0;
  int mission_phase = -1;
  // the flight controller as the bus shows it (its NodeStatus and ArmingStatus)
  bool fc_node_status_heard = false;
  std::uint8_t fc_health = 0;          ///< NodeStatus health: 0 OK, 1 WARNING, 2 ERROR, 3 CRITICAL
  std::uint16_t fc_vendor_status = 0;  ///< hexa-fc: its failsafe reason (docs/can-interface.md)
  bool fc_arming_heard = false;
  bool fc_armed = false;  ///< safety.ArmingStatus FULLY_ARMED
  /// hilbench.debug.AttitudeEstimate: the flight controller's own attitude estimate (what its
  /// controller was fed), paper order [pitch, roll, yaw], deg (1e-4 rad resolution on the bus).
  /// have_fc_estimate: one arrived within the last kFcEstimateMaxAge_ns of bench time (and after
  /// the last RESET and the last restart of the flight controller); false: fc_estimate_deg is
  /// zero, never a stale value.
  bool have_fc_estimate = false;
  std::array<double, 3> fc_estimate_deg{};
  // bench state
  bool flight_controller_seen = false;
  bool paused = false;
  bool on_test_stand = false;
};

/// The timing of one real-time tick (monotonic clock).
struct TickTimingSample {
  std::int64_t late_ns = 0;  ///< wake-up latency: woke - deadline
  std::int64_t step_ns = 0;  ///< execution time of the tick
  std::int64_t woke_ns = 0;  ///< CLOCK_MONOTONIC at the wake-up (period jitter)
  /// CLOCK_MONOTONIC when this tick's IMU sample went to the bus; 0: no sample in this tick.
  std::int64_t imu_sent_ns = 0;
  std::uint32_t skipped_before = 0;
  bool overrun = false;
};

enum class TimingMarkKind : std::uint8_t {
  kFcCommand,   ///< the FC's RawCommand began to arrive: at_ns its receive time (wall clock)
  kClosedLoop,  ///< a matched closed loop: value_ns bench time, extra_ns the response (wall)
  kRxDelay,     ///< a received frame: value_ns from its kernel receive stamp to the bench's node
};

/// One timing observation the real-time thread makes besides its own tick.
struct TimingMark {
  TimingMarkKind kind = TimingMarkKind::kFcCommand;
  std::uint16_t data_type_id = 0;
  std::int64_t at_ns = 0;
  std::int64_t value_ns = 0;
  std::int64_t extra_ns = -1;
};

/// A frame that crossed the bench's transport, for the CAN log and the bus statistics.
struct FrameRecord {
  can::CanFrame frame{};
  bool transmitted = false;
};

enum class EventSeverity : std::uint8_t { kInfo, kWarning, kError };

struct BenchEvent {
  std::int64_t sim_ns = 0;
  EventSeverity severity = EventSeverity::kInfo;
  std::array<char, 32> code{};
  std::array<char, 160> message{};
};

}  // namespace hilbench::server
