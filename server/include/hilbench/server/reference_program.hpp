#pragma once
// What the bench's pilot flies, i.e. what the RC receiver node sends as sticks:
//   config signals  the run's configured references (bench.yaml reference.*, reference_signal.hpp)
//                   and the configured altitude (a take-off ramp on ground starts)
//   hold            angles and altitude set by a command (hilbench serve: SET_REFERENCE)
//   mission         a timed list of set-points, counted from the moment the mission started
//   step program    one campaign step's references (reference_shape.hpp), timed from the
//                   moment it started; its altitude, or the altitude the pilot had before
// plus the arm switch, which the bench's ARM/DISARM commands move.
//
// Mission semantics, waypoints w_0..w_{n-1} with increasing times t_k (t_0 = 0):
//   angle(t)    = angle_k        for t_k <= t < t_{k+1}   (steps, as a pilot's stick)
//   altitude(t) = linear between (t_k, h_k) and (t_{k+1}, h_{k+1}), climb rate its slope
//   armed(t)    = armed_k
//   after t_{n-1}: the last waypoint held, finished() true
// A plain value type with fixed storage: evaluated on the real-time thread, it never allocates.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "hilbench/controller/attitude_controller.hpp"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/reference_shape.hpp"

namespace hilbench::server {

struct MissionWaypoint {
  double time_s = 0.0;
  std::array<double, 3> angle_deg{};  ///< paper order [pitch, roll, yaw]
  double altitude_m = 0.0;
  bool armed = true;
  std::array<char, 24> phase{};  ///< name of the phase that starts here, e.g. "takeoff"
};

inline constexpr std::size_t kMaxMissionWaypoints = 32;

struct Mission {
  std::array<MissionWaypoint, kMaxMissionWaypoints> points{};
  std::size_t count = 0;
  double duration_s() const { return count == 0 ? 0.0 : points[count - 1].time_s; }
  /// Appends a waypoint; throws std::invalid_argument when full or out of time order.
  void add(double time_s, std::array<double, 3> angle_deg, double altitude_m, bool armed,
           std::string_view phase);
};

/// The default mission of `hilbench run` from the ground: take off to hover_altitude_m
/// (0.5 m/s), hover, a step of step_deg on pitch, roll and yaw in turn (2 s out, 3 s back),
/// land (0.4 m/s) and disarm. About 31 s. Steps are short and small because a flight
/// controller that estimates its attitude from IMU and magnetometer alone (no GPS velocity)
/// mistakes a sustained tilt's acceleration for gravity: its estimate drifts from the truth
/// while the vehicle accelerates sideways (hexa-fc's Mahony filter does; see the README).
Mission default_mission(double hover_altitude_m = 2.0, double step_deg = 5.0);

enum class ReferenceMode { kConfigSignals, kHold, kMission, kStepProgram };

struct PilotSetpoint {
  controller::AttitudeReference attitude{};
  double altitude_m = 0.0;
  double climb_rate_m_s = 0.0;
  bool armed = true;
  int phase = -1;  ///< mission waypoint index in force, -1 outside a mission
};

class ReferenceProgram {
 public:
  /// Config signals, armed.
  ReferenceProgram() = default;
  static ReferenceProgram hold(std::array<double, 3> angle_deg, double altitude_m);
  static ReferenceProgram mission(const Mission& mission, double start_time_s);
  /// reference's altitude, or previous_altitude_m where it has none (altitude_m < 0).
  static ReferenceProgram step_program(const StepReference& reference, double start_time_s,
                                       double previous_altitude_m);

  ReferenceMode mode() const { return mode_; }
  /// The set-point at bench time time_s (arm switch as set by set_armed(), AND-ed with the
  /// mission's own arming).
  PilotSetpoint at(const BenchConfig& config, double time_s) const;
  bool finished(double time_s) const {
    return mode_ == ReferenceMode::kMission && time_s >= start_s_ + mission_.duration_s();
  }
  void set_armed(bool armed) { armed_ = armed; }
  bool armed_switch() const { return armed_; }
  const Mission& mission_points() const { return mission_; }
  double start_time_s() const { return start_s_; }

 private:
  ReferenceMode mode_ = ReferenceMode::kConfigSignals;
  std::array<double, 3> hold_deg_{};
  double hold_altitude_m_ = 0.0;
  Mission mission_{};
  StepReference step_{};
  double start_s_ = 0.0;
  bool armed_ = true;
};

}  // namespace hilbench::server
