#pragma once
// The faults active on the bench (fault_catalog.hpp names them), kept and applied on the
// real-time thread. The command thread turns an INJECT_FAULT / CLEAR_FAULT into a FaultCommand
// (parse_fault_target() turns the target text into numbers there); the real-time thread hands it
// to inject()/clear() at the start of the tick that applies it, so a fault acts from that tick on.
// Plain fixed-size state: nothing here allocates, locks, logs or touches the disk after
// construction.
//
// Semantics, per kind (one instance of each kind at a time; the motor faults one per motor; a
// new INJECT of an active kind replaces its parameters; CLEAR_FAULT clears every instance of a
// kind, "all" and RESET clear everything):
//   motor_loss       the plant scales rotor k's thrust and torque by thrust_fraction
//                    (ActuatorInput::rotor_health); the ESC and its telemetry carry on as before
//   motor_stuck      ESC k applies the command it applied when the fault came, whatever it is
//                    sent and despite its command timeout (a seized or latched driver)
//   esc_error        ESC k adds 1 to esc.Status error_count at every Status it sends (the count
//                    never goes down again, as on a real ESC)
//   esc_silent       ESC k sends nothing (no esc.Status, StatusExtended or NodeStatus) and
//                    ignores every frame, so its command timeout stops the motor as it would
//   imu_silent       no RawIMU transfer
//   imu_frozen       the values of the last sample sent before the fault go out again at the
//                    IMU rate (the node's timestamp still advances)
//   imu_bias         the offsets added to gyro and accelerometer (latest and, times the
//                    interval, the integrals)
//   imu_noise        white Gaussian noise of the given standard deviation added to every sample
//                    (latest and integral), drawn from plant::RandomState seeded by the bench's
//                    seed: the same run gives the same noise
//   gyro_saturation  gyro latest clipped to +/-limit_rad_s, the integral to limit * interval
//                    (applied after bias and noise, as the sensor's range would)
//   mag_disturbance  the offset [gauss] added to every magnetometer sample
//   can_drop, can_delay, can_duplicate, can_corrupt
//                    applied to frames the vehicle's nodes send and to frames they receive that
//                    match the target; each matching frame draws a uniform number from the
//                    fault's own deterministic source and is affected when it is below rate
//                    (rate 1: every frame, 0: none). In that order: a dropped frame is gone; a
//                    corrupted one has one payload bit flipped (the tail byte is left alone, so
//                    it still parses as a DroneCAN frame); a delayed one waits in a fixed ring of
//                    kDelayRingFrames frames and goes on at the first tick at or after its due
//                    time (sent + delay_ms in bench time; a full ring drops the frame and counts
//                    it); a duplicated one goes twice. Frames already in the ring when the fault
//                    is cleared still go out at their due time.
//   bus_off          for duration_s of bench time the nodes send nothing (send() refuses) and
//                    receive nothing, then recover by themselves (an event says so)
//   babbling_node    a node no device uses (RealtimeBench::babbling_node_id(), 126 unless
//                    taken) sends rate_hz single-frame hilbench.debug.BusFiller messages a second
//                    at the priority given, within one frame per tick of rate_hz * elapsed time
//   bus_load         another unused node (bus_load_node_id(), 125) sends BusFiller frames of
//                    priority 31 whose bus time (can.bitrate_bps, can.data_bitrate_bps,
//                    can.load_stuffing: as the bus statistics count it) fills load_percent of
//                    every tick, on top of the traffic already there
//   fc_restart       one-shot: the bench's maintenance node (maintenance_node_id(), 127 as the
//                    DroneCAN GUI tool) sends uavcan.protocol.RestartNode with the DSDL's magic
//                    number to can.fc_node_id in the tick that applies it; the response shows as
//                    the event fc_restart_response. Not left active (CLEAR_FAULT: "was not active")
//   fc_overrun       one-shot: the maintenance node sends hilbench.debug.InjectOverrun {stall_ms}
//                    (a broadcast); a flight controller that knows it stalls its next loop
// The bus-traffic and flight-controller faults are frames from other nodes than the vehicle's:
// the frame faults and bus_off do not act on them.
// The CAN log (frames()) records the wire: a dropped sent frame is not in it, a dropped received
// one is.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

#include "hilbench/can/can_frame.hpp"
#include "hilbench/plant/imu_model.hpp"
#include "hilbench/plant/random.hpp"
#include "hilbench/server/fault_catalog.hpp"
#include "hilbench/server/fault_command.hpp"

namespace hilbench::server {

/// What the ESC node k must do (VehicleBusSide passes it on to can::EscNode).
struct EscFaultFlags {
  bool silent = false;
  bool stuck = false;
  bool report_errors = false;
};

/// What a CAN frame fault decided for one frame.
struct FrameFaultDecision {
  bool drop = false;
  bool duplicate = false;
  bool delay = false;
  std::int64_t delay_ns = 0;
  int flip_bit = -1;  ///< payload bit to flip (bit 0 = LSB of data[0]); -1: none
};

class FaultState {
 public:
  explicit FaultState(std::uint64_t seed);

  /// Makes the fault active (or replaces its parameters) from bench time now_ns.
  void inject(const FaultCommand& command, std::int64_t now_ns);
  /// Clears every instance of kind; false when none was active.
  bool clear(FaultKind kind);
  /// Clears every fault; false when none was active.
  bool clear_all();
  bool active(FaultKind kind) const { return active_[index(kind)]; }
  bool any_active() const;

  /// The bench time of the tick being run: ends a bus-off whose time is up (true then, once).
  bool advance(std::int64_t now_ns);
  std::int64_t now_ns() const { return now_ns_; }

  // -- motor / ESC (motor k = 0..5 here, 1..6 in the catalogue)
  double rotor_health(int k) const { return thrust_fraction_[static_cast<std::size_t>(k)]; }
  EscFaultFlags esc_flags(int k) const;

  // -- sensors
  /// Applies the sensor faults to an IMU sample; false when nothing is to be sent (imu_silent).
  bool apply_imu(plant::ImuSample& sample);
  void apply_mag(Eigen::Vector3d& field_body_gauss) const;

  // -- bus traffic (valid while the kind is active)
  double babbling_rate_hz() const { return commands_[index(FaultKind::kBabblingNode)].values[0]; }
  std::uint8_t babbling_priority() const;
  /// load_percent / 100.
  double bus_load_fraction() const {
    return commands_[index(FaultKind::kBusLoad)].values[0] / 100.0;
  }

  // -- CAN frames
  bool bus_off() const { return active(FaultKind::kBusOff); }
  /// The frame faults' decision for one frame (sent or received); draws from the CAN source.
  FrameFaultDecision decide(const can::CanFrame& frame);
  /// Flips payload bit `bit` of frame (see FrameFaultDecision::flip_bit).
  static void flip_payload_bit(can::CanFrame& frame, int bit);

  /// Writes "name p1=v1 p2=v2 ..." (and the target for CAN faults) into out; no allocation.
  static void describe(const FaultCommand& command, char* out, std::size_t size);

 private:
  static std::size_t index(FaultKind kind) { return static_cast<std::size_t>(kind); }
  bool draw(FaultKind kind);

  static constexpr std::size_t kKinds = static_cast<std::size_t>(FaultKind::kFcOverrun) + 1;
  std::array<bool, kKinds> active_{};
  std::array<FaultCommand, kKinds> commands_{};
  std::array<double, kFaultMotorCount> thrust_fraction_{1, 1, 1, 1, 1, 1};
  std::array<bool, kFaultMotorCount> stuck_{};
  std::array<bool, kFaultMotorCount> errors_{};
  std::array<bool, kFaultMotorCount> silent_{};
  plant::ImuSample last_sent_{};  ///< the last IMU sample that went out
  plant::ImuSample frozen_{};
  plant::RandomState sensor_random_;
  plant::RandomState can_random_;
  std::int64_t now_ns_ = 0;
  std::int64_t bus_off_until_ns_ = 0;
};

}  // namespace hilbench::server
