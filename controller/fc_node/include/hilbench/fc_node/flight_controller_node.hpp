#pragma once
// The reference flight controller as a DroneCAN node: it knows the vehicle only through the
// frames it receives, exactly as firmware on real hardware would.
//
//   in:  ahrs.RawIMU                  -> estimator (latest gyro and accelerometer, the sample's
//                                        integration interval as dt)
//        ahrs.MagneticFieldStrength2  -> estimator (yaw)
//        dronecan.sensors.rc.RCInput  -> attitude references, collective thrust, arming
//                                        (mapping in hilbench/can/nodes/rc_sticks.hpp)
//        ahrs.Solution                -> only with use_ahrs_solution: perfect-state feedback for
//                                        the paper's simulations (bypasses the estimator)
//   out: esc.RawCommand (priority 7, as ArduPilot) at every step(): the mixer's commands while
//        armed, zeros while disarmed (ArduPilot with the safety off does the same)
//        hilbench.debug.LatencyTag (priority 9, after each RawCommand, when send_latency_tag):
//        the timestamp of the last RawIMU the step used and the command's transfer ID
//        hilbench.debug.AttitudeEstimate (20303, priority 10, after each step's RawCommand and
//        LatencyTag, when send_attitude_estimate): the attitude the step's controller was fed
//        (the estimator's; the AHRS solution with use_ahrs_solution), [pitch, roll, yaw]
//        safety.ArmingStatus and ardupilot.indication.SafetyState (SAFETY_OFF) at 2 Hz, and
//        ArmingStatus at once at the first poll() after a disarm
//        NodeStatus at 1 Hz (priority 31), GetNodeInfo answered; health and vendor status code
//        say the failsafe (hilbench/fc_node/failsafe.hpp). Also at once, outside the 1 Hz
//        schedule, when the failsafe latches or ends or the health or mode changes (in the
//        poll() or step() that saw it), but never twice within the DSDL's
//        MIN_BROADCASTING_PERIOD_MS (2 ms): a change inside that window goes out when it ends
//   services: uavcan.protocol.RestartNode (5) answered ok = true when the magic number is
//        right (false otherwise, nothing done); then the control state restarts as at power-up:
//        estimator, compensator and integrators, references and sticks, the arming supervisor
//        (disarmed, failsafe latch cleared, no switch position seen: arming needs the switch
//        low, then high, again), NodeStatus uptime from 0. Kept: the node ID, the transfer-ID
//        counters, the nodes discovered and every counter
//   fault hook: hilbench.debug.InjectOverrun (20301) makes the next step() busy-wait stall_ms
//        (at most kMaxStallMs) before it computes: an overrun of the loop, on the loop's thread
//   arming and failsafe: hilbench/fc_node/arming_supervisor.hpp (rising edge of the arm switch;
//        IMU silence, RC silence and the receiver's failsafe flag while armed; latched until
//        re-armed). In level_and_descend the references are roll = pitch = 0 and the yaw
//        reference step() last used, the thrust descend_thrust_fraction * m g (the mass and
//        gravity of the stack's own parameters). While the IMU is silent no sample triggers a
//        step: the caller steps on a timer when wants_timer_step() says so, and the controller
//        then flies the last estimate (frozen: nothing corrects it, its integrators wind up on
//        an error it cannot see change; hence motors_off is the IMU default).
//   discovery: like ArduPilot's node checks, every node heard in NodeStatus is asked for its
//        GetNodeInfo (one request per 100 ms; unanswered after 1 s: asked again, 3 times at
//        most); the answers fill discovered_nodes()
//
// Between RC frames each angle reference is extrapolated with its rate channel (first-order
// hold, at most max_extrapolation_s). Immutable configuration; the control state lives inside
// (one node = one controller instance). accept(), step() and poll() do not allocate.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hilbench/can/nodes/node_core.hpp"
#include "hilbench/controller/flight_control_stack.hpp"
#include "hilbench/fc_node/arming_supervisor.hpp"
#include "hilbench/fc_node/failsafe.hpp"

namespace hilbench::fc_node {

struct FlightControllerNodeConfig {
  std::uint8_t node_id = 10;
  double rc_max_tilt_deg = 30.0;
  double rc_max_yaw_deg = 45.0;
  double rc_max_rate_deg_s = 45.0;
  double max_extrapolation_s = 0.1;
  double nominal_imu_period_s = 1e-3;  ///< dt for a RawIMU whose interval says "invalid" (<= 0)
  bool use_ahrs_solution = false;
  /// Send hilbench.debug.LatencyTag after each RawCommand (the IMU sample it was computed from),
  /// for the bench's closed-loop latency measurement (docs/timing.md).
  bool send_latency_tag = true;
  /// Send hilbench.debug.AttitudeEstimate after each step (the attitude the controller was fed),
  /// for the bench's tracking error as the controller sees it (docs/can-interface.md).
  bool send_attitude_estimate = true;
  double arming_status_rate_hz = 2.0;
  FailsafeConfig failsafe{};
  std::string instance = "hilbench";
};

/// A node found on the bus: from its NodeStatus, then its GetNodeInfo answer.
struct DiscoveredNode {
  std::uint8_t node_id = 0;
  bool info_requested = false;
  bool info_received = false;
  std::array<char, 80>
      name_chars{};  ///< from GetNodeInfo (fixed storage: accept() never allocates)
  std::size_t name_length = 0;
  std::array<std::uint8_t, 16> unique_id{};
  std::uint8_t requests = 0;  ///< GetNodeInfo requests sent (retried until answered, at most 3)
  std::int64_t last_request_ns = 0;
  std::string_view name() const { return {name_chars.data(), name_length}; }
};

struct FlightControllerCounters {
  std::uint64_t imu_samples = 0;
  std::uint64_t mag_samples = 0;
  std::uint64_t rc_frames = 0;
  std::uint64_t ahrs_solutions = 0;
  std::uint64_t steps = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_rejected = 0;  ///< the transport refused the frame
  std::uint64_t latency_tags_sent = 0;
  std::uint64_t attitude_estimates_sent = 0;
  std::uint64_t rejected_samples = 0;  ///< sensor values NaN/Inf (unknown) or not a rotation
  std::uint64_t node_info_requests = 0;
  std::uint64_t node_info_responses = 0;
  std::uint64_t restarts = 0;           ///< RestartNode requests obeyed
  std::uint64_t restarts_refused = 0;   ///< ... refused (wrong magic number)
  std::uint64_t overruns_injected = 0;  ///< InjectOverrun stalls served
  std::uint64_t status_on_change = 0;   ///< NodeStatus sent at once on a change
  std::uint64_t bench_clocks = 0;       ///< hilbench.debug.BenchClock frames (lockstep benches)
  std::int64_t max_step_ns = 0;         ///< the longest step() (steady clock), stalls included
};

class FlightControllerNode {
 public:
  FlightControllerNode(const FlightControllerNodeConfig& config,
                       const controller::FlightControlStack& stack, can::Transport& transport,
                       bool can_fd);

  void accept(const can::CanFrame& frame, std::int64_t now_ns);
  /// The CAN filters for what this node consumes, for Transport::set_filters().
  std::vector<can::CanFilter> acceptance_filters() const;
  /// One control-loop iteration on the samples received so far; sends RawCommand.
  const controller::FlightControlOutput& step(std::int64_t now_ns);
  /// The time-based failsafe checks (IMU and RC silence); NodeStatus, ArmingStatus and
  /// SafetyState when due; node discovery. Call it often (every frame, and on a timer at the
  /// controller rate, so that silence is noticed while nothing arrives).
  void poll(std::int64_t now_ns);
  /// When poll() would next latch a silence failsafe (ArmingSupervisor::next_check_ns;
  /// ArmingSupervisor::kNoCheckDue: none due): a caller whose timer runs slower than the
  /// silence timeouts also wakes then.
  std::int64_t next_check_ns(std::int64_t now_ns) const { return arming_.next_check_ns(now_ns); }
  /// True while the controller must step on the caller's timer: descending in failsafe while no
  /// IMU sample arrives to trigger the steps.
  bool wants_timer_step(std::int64_t now_ns) const {
    return arming_.descending() && arming_.imu_silent(now_ns);
  }

  /// The latest bench time a lockstep bench broadcast (hilbench.debug.BenchClock) [ns]; 0 until
  /// one is heard. A lockstep caller passes it as now_ns everywhere (hexa-fc --lockstep), so
  /// that silence is measured in bench time.
  std::int64_t bench_clock_ns() const { return bench_clock_ns_; }

  bool armed() const { return arming_.armed(); }
  /// The receiver's failsafe flag in the last RCInput.
  bool rc_failsafe() const { return rc_failsafe_; }
  /// The latched failsafe (kNone: none); see arming_supervisor.hpp.
  FailsafeReason failsafe() const { return arming_.failsafe(); }
  FailsafeReaction failsafe_reaction() const { return arming_.failsafe_reaction(); }
  /// NodeStatus health: OK, WARNING while descending in failsafe, ERROR after motors_off.
  can::NodeHealth health() const;
  /// Failsafe entries by reason, refused armings, armings and disarmings.
  const ArmingCounters& arming_counters() const { return arming_.counters(); }
  std::uint64_t failsafe_entries(FailsafeReason reason) const {
    return arming_.counters().failsafe_entries[static_cast<std::size_t>(reason)];
  }
  /// The reference the last step() used (from the sticks).
  const controller::AttitudeReference& reference() const { return reference_; }
  double thrust_demand_n() const { return thrust_n_; }
  const controller::FlightControlOutput& last_output() const { return output_; }
  /// The attitude the last step()'s controller was fed ([pitch, roll, yaw], rad): what
  /// hilbench.debug.AttitudeEstimate carries (before its 1e-4 rad rounding).
  const Eigen::Vector3d& attitude_estimate_rad() const { return output_.measurement.angle_rad; }
  const controller::FlightControlState& control_state() const { return state_; }
  const FlightControllerCounters& counters() const { return counters_; }
  /// Nodes heard so far (up to kMaxDiscoveredNodes), in the order they were first heard.
  std::span<const DiscoveredNode> discovered_nodes() const {
    return {discovered_.data(), discovered_count_};
  }
  static constexpr std::size_t kMaxDiscoveredNodes = 32;
  static constexpr std::uint16_t kMaxStallMs = 1000;
  const can::NodeCore& core() const { return core_; }
  const FlightControllerNodeConfig& config() const { return config_; }

 private:
  void on_raw_imu(const can::ReceivedTransfer& t, std::int64_t now_ns);
  void on_mag(const can::ReceivedTransfer& t);
  void on_rc(const can::ReceivedTransfer& t, std::int64_t now_ns);
  void on_solution(const can::ReceivedTransfer& t);
  void on_node_status(const can::ReceivedTransfer& t);
  void on_node_info(const can::ReceivedTransfer& t);
  void on_restart_request(const can::ReceivedTransfer& t, std::int64_t now_ns);
  void on_inject_overrun(const can::ReceivedTransfer& t);
  void on_bench_clock(const can::ReceivedTransfer& t);
  /// Everything a power-up starts afresh (RestartNode).
  void restart_control(std::int64_t now_ns);
  /// Hands the current health, mode and failsafe code to NodeStatus, and publishes it at once
  /// when it differs from what went out last (within the DSDL's minimum period).
  void announce_status(std::int64_t now_ns);

  FlightControllerNodeConfig config_;
  const controller::FlightControlStack& stack_;
  can::NodeCore core_;
  controller::FlightControlState state_{};
  controller::FlightControlOutput output_{};
  controller::AttitudeReference reference_{};
  controller::AttitudeMeasurement solution_{};
  bool has_solution_ = false;
  Eigen::Vector3d stick_angle_rad_ = Eigen::Vector3d::Zero();  ///< paper order
  Eigen::Vector3d stick_rate_rad_s_ = Eigen::Vector3d::Zero();
  std::int64_t stick_time_ns_ = 0;
  std::uint64_t last_imu_timestamp_usec_ = 0;  ///< of the last RawIMU the estimator took
  bool imu_received_ = false;
  double throttle_fraction_ = 0.0;
  double thrust_n_ = 0.0;
  ArmingSupervisor arming_;
  bool rc_failsafe_ = false;
  bool descending_ = false;          ///< step() flew the failsafe descent last time
  double descend_yaw_rad_ = 0.0;     ///< the yaw reference held while descending
  bool armed_at_last_poll_ = false;  ///< to send ArmingStatus at once after a disarm
  std::int64_t next_arming_ns_ = 0;
  std::int64_t next_discovery_ns_ = 0;
  std::array<DiscoveredNode, kMaxDiscoveredNodes> discovered_{};
  std::size_t discovered_count_ = 0;
  FlightControllerCounters counters_{};
  struct AnnouncedStatus {
    can::NodeHealth health = can::NodeHealth::kOk;
    can::NodeMode mode = can::NodeMode::kOperational;
    std::uint16_t vendor = 0;
    friend bool operator==(const AnnouncedStatus&, const AnnouncedStatus&) = default;
  };
  AnnouncedStatus announced_{};  ///< what the last NodeStatus on change said
  std::int64_t bench_clock_ns_ = 0;
  std::int64_t pending_stall_ns_ = 0;  ///< InjectOverrun: the next step() waits this long
};

}  // namespace hilbench::fc_node
