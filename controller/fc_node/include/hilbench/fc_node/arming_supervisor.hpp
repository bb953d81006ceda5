#pragma once
// Who decides whether the motors may spin: arming on the pilot's switch, the pre-arm checks,
// the failsafe triggers and their latching. Plain logic on timestamps, no CAN: the flight
// controller node feeds it what it receives and asks it what to do.
//
// Arming
//   - Only on a rising edge of the arm switch that this flight controller saw itself: a valid RC
//     frame with the switch low (<= 1300 us), later one with it high (>= 1700 us). A flight
//     controller (re)started while the switch is already high stays disarmed until the switch
//     goes low and high again: a restarted flight controller re-arms only on command.
//   - The switch low disarms at once (the pilot's kill switch wins over everything).
//   - Refused (counted in arming_refused) while a trigger is active: no valid RawIMU within
//     imu_timeout_s (or none yet). A refused edge is spent: the pilot cycles the switch again.
// Failsafe (only while armed; disarmed, an active trigger just blocks arming)
//   - IMU silent: no valid RawIMU for more than imu_timeout_s        -> imu_reaction
//   - RC lost:    no RCInput at all for more than rc_timeout_s       -> rc_reaction
//   - RC failsafe: an RCInput with STATUS_FAILSAFE                   -> rc_reaction
//   kMotorsOff disarms. kLevelAndDescend stays armed; a trigger asking for kMotorsOff escalates
//   it (reason and reaction replaced), one asking for the same or less is ignored.
//   The failsafe latches: it ends only when the pilot re-arms (switch low, then high) with every
//   trigger cleared. Its reason stays visible (NodeStatus) until then, disarmed or not.
// The time-based triggers fire in check(now); silence of exactly the timeout is not yet silence.
#include <array>
#include <cstdint>

#include "hilbench/fc_node/failsafe.hpp"

namespace hilbench::fc_node {

struct ArmingCounters {
  /// Failsafe entries (and escalations) by reason, indexed by FailsafeReason.
  std::array<std::uint64_t, kFailsafeReasonCount> failsafe_entries{};
  std::uint64_t arming_refused = 0;  ///< rising edges refused by a pre-arm check
  std::uint64_t armings = 0;
  std::uint64_t disarmings = 0;  ///< by the switch or by a motors_off failsafe
};

class ArmingSupervisor {
 public:
  explicit ArmingSupervisor(const FailsafeConfig& config);

  /// A valid (finite) IMU sample.
  void on_imu_sample(std::int64_t now_ns);
  /// A decoded RCInput; receiver_failsafe: its STATUS_FAILSAFE flag.
  void on_rc_frame(std::int64_t now_ns, bool receiver_failsafe);
  /// The arm channel of a valid (not failsafe) RC frame, in PWM us.
  void on_arm_switch(std::int64_t now_ns, std::uint16_t pwm_us);
  /// The time-based triggers (IMU and RC silence).
  void check(std::int64_t now_ns);
  /// The earliest time after now_ns at which check() would latch a silence trigger that has not
  /// fired yet (last IMU sample + imu_timeout + 1 ns, last RCInput + rc_timeout + 1 ns);
  /// kNoCheckDue while disarmed or when no such time lies ahead. A caller that sleeps between
  /// periodic checks wakes then as well, so that silence is acted on when it begins rather than
  /// at the next period. O(1).
  std::int64_t next_check_ns(std::int64_t now_ns) const;
  static constexpr std::int64_t kNoCheckDue = INT64_MAX;
  /// As after power-up (a RestartNode): disarmed, no failsafe latched, no switch position, IMU
  /// or RC frame seen yet, so arming takes a fresh low-then-high edge. The counters are kept
  /// (they describe the process, not the control state).
  void restart();

  bool armed() const { return armed_; }
  FailsafeReason failsafe() const { return failsafe_; }
  FailsafeReaction failsafe_reaction() const { return reaction_; }
  bool in_failsafe() const { return failsafe_ != FailsafeReason::kNone; }
  /// Armed and flying the failsafe descent (the references and thrust are the failsafe's).
  bool descending() const {
    return armed_ && in_failsafe() && reaction_ == FailsafeReaction::kLevelAndDescend;
  }
  /// No valid IMU sample for more than imu_timeout_s (or none yet).
  bool imu_silent(std::int64_t now_ns) const;
  /// No RCInput for more than rc_timeout_s (or none yet).
  bool rc_lost(std::int64_t now_ns) const;
  const ArmingCounters& counters() const { return counters_; }
  const FailsafeConfig& config() const { return config_; }

 private:
  void enter(FailsafeReason reason, FailsafeReaction reaction);
  void disarm();

  FailsafeConfig config_;
  std::int64_t imu_timeout_ns_;
  std::int64_t rc_timeout_ns_;
  bool armed_ = false;
  bool switch_low_seen_ = false;  ///< since start or since the last rising edge
  FailsafeReason failsafe_ = FailsafeReason::kNone;
  FailsafeReaction reaction_ = FailsafeReaction::kLevelAndDescend;
  bool has_imu_ = false;
  std::int64_t last_imu_ns_ = 0;
  bool has_rc_ = false;
  std::int64_t last_rc_ns_ = 0;
  bool receiver_failsafe_ = false;
  ArmingCounters counters_{};
};

}  // namespace hilbench::fc_node
