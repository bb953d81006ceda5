#include "hilbench/fc_node/arming_supervisor.hpp"

#include <cmath>

#include "hilbench/can/nodes/rc_sticks.hpp"

namespace hilbench::fc_node {
namespace {

std::int64_t to_ns(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

}  // namespace

ArmingSupervisor::ArmingSupervisor(const FailsafeConfig& config)
    : config_(config),
      imu_timeout_ns_(to_ns(config.imu_timeout_s)),
      rc_timeout_ns_(to_ns(config.rc_timeout_s)) {}

void ArmingSupervisor::on_imu_sample(std::int64_t now_ns) {
  has_imu_ = true;
  last_imu_ns_ = now_ns;
}

void ArmingSupervisor::on_rc_frame(std::int64_t now_ns, bool receiver_failsafe) {
  has_rc_ = true;
  last_rc_ns_ = now_ns;
  receiver_failsafe_ = receiver_failsafe;
  if (armed_ && receiver_failsafe) enter(FailsafeReason::kRcFailsafe, config_.rc_reaction);
}

void ArmingSupervisor::on_arm_switch(std::int64_t now_ns, std::uint16_t pwm_us) {
  if (pwm_us <= can::rc::kArmLowPwm) {
    if (armed_) disarm();
    switch_low_seen_ = true;
    return;
  }
  if (pwm_us < can::rc::kArmHighPwm || armed_ || !switch_low_seen_) return;
  // A rising edge. It is spent either way: a refused one needs the switch cycled again.
  switch_low_seen_ = false;
  // The frame carrying the edge is a valid RC frame, so the RC triggers are clear by now;
  // the IMU must be talking too.
  if (imu_silent(now_ns) || receiver_failsafe_) {
    ++counters_.arming_refused;
    return;
  }
  armed_ = true;
  ++counters_.armings;
  failsafe_ = FailsafeReason::kNone;  // the latch ends here, and only here
}

void ArmingSupervisor::check(std::int64_t now_ns) {
  if (!armed_) return;
  if (imu_silent(now_ns)) enter(FailsafeReason::kImuSilent, config_.imu_reaction);
  // (enter() may have disarmed: a disarmed controller has no further failsafe to enter.)
  if (armed_ && rc_lost(now_ns)) enter(FailsafeReason::kRcLost, config_.rc_reaction);
}

std::int64_t ArmingSupervisor::next_check_ns(std::int64_t now_ns) const {
  if (!armed_) return kNoCheckDue;
  std::int64_t next = kNoCheckDue;
  const auto consider = [&](bool seen, std::int64_t last_ns, std::int64_t timeout_ns) {
    const std::int64_t due = last_ns + timeout_ns + 1;  // exactly the timeout is not yet silence
    if (seen && due > now_ns && due < next) next = due;
  };
  consider(has_imu_, last_imu_ns_, imu_timeout_ns_);
  consider(has_rc_, last_rc_ns_, rc_timeout_ns_);
  return next;
}

void ArmingSupervisor::restart() {
  ArmingCounters kept = counters_;
  if (armed_) ++kept.disarmings;
  *this = ArmingSupervisor(config_);
  counters_ = kept;
}

bool ArmingSupervisor::imu_silent(std::int64_t now_ns) const {
  return !has_imu_ || now_ns - last_imu_ns_ > imu_timeout_ns_;
}

bool ArmingSupervisor::rc_lost(std::int64_t now_ns) const {
  return !has_rc_ || now_ns - last_rc_ns_ > rc_timeout_ns_;
}

void ArmingSupervisor::enter(FailsafeReason reason, FailsafeReaction reaction) {
  // Already descending: only a trigger that wants the motors off changes anything.
  const bool escalates = in_failsafe() && reaction_ == FailsafeReaction::kLevelAndDescend &&
                         reaction == FailsafeReaction::kMotorsOff;
  if (in_failsafe() && !escalates) return;
  failsafe_ = reason;
  reaction_ = reaction;
  ++counters_.failsafe_entries[static_cast<std::size_t>(reason)];
  if (reaction == FailsafeReaction::kMotorsOff) disarm();
}

void ArmingSupervisor::disarm() {
  armed_ = false;
  ++counters_.disarmings;
}

}  // namespace hilbench::fc_node
