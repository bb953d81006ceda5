// ArmingSupervisor: arming on a rising edge, the failsafe triggers and their thresholds, the
// reactions, escalation and the latch. Pure logic on timestamps (the node's tests check the
// same over the bus).
#include "hilbench/fc_node/arming_supervisor.hpp"

#include <gtest/gtest.h>

namespace hilbench::fc_node {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint16_t kLow = 1000;
constexpr std::uint16_t kHigh = 2000;

class ArmingSupervisorTest : public ::testing::Test {
 protected:
  /// The IMU at 1 kHz and a valid RC frame with the switch at pwm, at t.
  void frame(ArmingSupervisor& s, std::int64_t t_ns, std::uint16_t pwm) {
    s.on_imu_sample(t_ns);
    s.on_rc_frame(t_ns, false);
    s.on_arm_switch(t_ns, pwm);
  }
  /// Armed at t = 0 by the flick low-high.
  ArmingSupervisor armed(const FailsafeConfig& config = {}) {
    ArmingSupervisor s(config);
    frame(s, 0, kLow);
    frame(s, 0, kHigh);
    EXPECT_TRUE(s.armed());
    return s;
  }
};

TEST_F(ArmingSupervisorTest, DefaultsAreMotorsOffForImuAndDescendForRc) {
  const FailsafeConfig c;
  EXPECT_EQ(c.imu_timeout_s, 0.05);
  EXPECT_EQ(c.rc_timeout_s, 0.5);
  EXPECT_EQ(c.imu_reaction, FailsafeReaction::kMotorsOff);
  EXPECT_EQ(c.rc_reaction, FailsafeReaction::kLevelAndDescend);
  EXPECT_EQ(c.descend_thrust_fraction, 0.9);
}

TEST_F(ArmingSupervisorTest, ArmsOnlyOnARisingEdgeSeenAfterStart) {
  ArmingSupervisor s{FailsafeConfig{}};
  // Started with the switch already high: stays disarmed however long it stays high.
  for (std::int64_t t = 0; t < 100 * kMs; t += 20 * kMs) frame(s, t, kHigh);
  EXPECT_FALSE(s.armed());
  // Between the thresholds (1300 < pwm < 1700) nothing changes, not even "seen low".
  frame(s, 100 * kMs, 1500);
  frame(s, 120 * kMs, kHigh);
  EXPECT_FALSE(s.armed());
  frame(s, 140 * kMs, 1300);  // low (inclusive threshold)
  EXPECT_FALSE(s.armed());
  frame(s, 160 * kMs, 1700);  // high (inclusive threshold): the rising edge
  EXPECT_TRUE(s.armed());
  EXPECT_EQ(s.counters().armings, 1u);
  frame(s, 180 * kMs, kLow);
  EXPECT_FALSE(s.armed());
  EXPECT_EQ(s.counters().disarmings, 1u);
}

TEST_F(ArmingSupervisorTest, ArmingNeedsALiveImu) {
  ArmingSupervisor s{FailsafeConfig{}};
  s.on_rc_frame(0, false);
  s.on_arm_switch(0, kLow);
  s.on_arm_switch(0, kHigh);  // no IMU sample ever
  EXPECT_FALSE(s.armed());
  EXPECT_EQ(s.counters().arming_refused, 1u);
  s.on_imu_sample(10 * kMs);
  s.on_arm_switch(10 * kMs, kHigh);  // the edge was spent: still high is no new edge
  EXPECT_FALSE(s.armed());
  s.on_arm_switch(20 * kMs, kLow);
  s.on_arm_switch(20 * kMs, kHigh);
  EXPECT_TRUE(s.armed());
  // The IMU heard 60 ms ago is silent: refused again.
  s.on_arm_switch(70 * kMs, kLow);
  s.on_arm_switch(70 * kMs, kHigh);
  EXPECT_FALSE(s.armed());
  EXPECT_EQ(s.counters().arming_refused, 2u);
}

TEST_F(ArmingSupervisorTest, ImuSilenceBeyondTheTimeoutIsAFailsafeAndShorterIsNot) {
  for (const FailsafeReaction reaction :
       {FailsafeReaction::kMotorsOff, FailsafeReaction::kLevelAndDescend}) {
    SCOPED_TRACE(failsafe_reaction_name(reaction).data());
    FailsafeConfig c;
    c.imu_reaction = reaction;
    ArmingSupervisor s = armed(c);
    s.on_rc_frame(40 * kMs, false);
    s.check(40 * kMs);  // 40 ms of silence
    EXPECT_FALSE(s.in_failsafe());
    s.check(50 * kMs);  // exactly the timeout: not yet
    EXPECT_FALSE(s.in_failsafe());
    s.check(60 * kMs);
    EXPECT_EQ(s.failsafe(), FailsafeReason::kImuSilent);
    EXPECT_EQ(s.failsafe_reaction(), reaction);
    EXPECT_EQ(s.armed(), reaction == FailsafeReaction::kLevelAndDescend);
    EXPECT_EQ(s.descending(), reaction == FailsafeReaction::kLevelAndDescend);
    EXPECT_EQ(s.counters().failsafe_entries[1], 1u);
    s.check(70 * kMs);  // still silent: one entry, not one per check
    EXPECT_EQ(s.counters().failsafe_entries[1], 1u);
  }
}

TEST_F(ArmingSupervisorTest, RcSilenceAndTheReceiversFlagTakeTheRcReaction) {
  {
    ArmingSupervisor s = armed();
    for (std::int64_t t = kMs; t <= 500 * kMs; t += kMs) {
      s.on_imu_sample(t);
      s.check(t);
    }
    EXPECT_FALSE(s.in_failsafe());  // 0.5 s: exactly the timeout
    s.on_imu_sample(501 * kMs);
    s.check(501 * kMs);
    EXPECT_EQ(s.failsafe(), FailsafeReason::kRcLost);
    EXPECT_EQ(s.failsafe_reaction(), FailsafeReaction::kLevelAndDescend);
    EXPECT_TRUE(s.armed());
  }
  {
    FailsafeConfig c;
    c.rc_reaction = FailsafeReaction::kMotorsOff;
    ArmingSupervisor s = armed(c);
    s.on_rc_frame(20 * kMs, true);
    EXPECT_EQ(s.failsafe(), FailsafeReason::kRcFailsafe);
    EXPECT_FALSE(s.armed());
    EXPECT_EQ(s.counters().failsafe_entries[3], 1u);
  }
}

TEST_F(ArmingSupervisorTest, TheFailsafeLatchesUntilTheTriggerClearsAndThePilotReArms) {
  ArmingSupervisor s = armed();
  s.on_imu_sample(20 * kMs);
  s.on_rc_frame(20 * kMs, true);  // the receiver lost the transmitter
  ASSERT_EQ(s.failsafe(), FailsafeReason::kRcFailsafe);
  // The link comes back with the switch still high: still in failsafe.
  frame(s, 40 * kMs, kHigh);
  EXPECT_EQ(s.failsafe(), FailsafeReason::kRcFailsafe);
  EXPECT_TRUE(s.descending());
  // Switch low: disarmed, still latched (NodeStatus keeps saying why).
  frame(s, 60 * kMs, kLow);
  EXPECT_FALSE(s.armed());
  EXPECT_EQ(s.failsafe(), FailsafeReason::kRcFailsafe);
  // ... and high with everything clear: armed, failsafe over.
  frame(s, 80 * kMs, kHigh);
  EXPECT_TRUE(s.armed());
  EXPECT_EQ(s.failsafe(), FailsafeReason::kNone);
}

TEST_F(ArmingSupervisorTest, ReArmingIsRefusedWhileTheImuIsStillSilent) {
  FailsafeConfig c;
  c.imu_reaction = FailsafeReaction::kLevelAndDescend;
  ArmingSupervisor s = armed(c);
  s.check(60 * kMs);
  ASSERT_EQ(s.failsafe(), FailsafeReason::kImuSilent);
  s.on_rc_frame(80 * kMs, false);
  s.on_arm_switch(80 * kMs, kLow);
  s.on_arm_switch(80 * kMs, kHigh);  // no IMU since 0
  EXPECT_FALSE(s.armed());
  EXPECT_EQ(s.failsafe(), FailsafeReason::kImuSilent);
  EXPECT_EQ(s.counters().arming_refused, 1u);
}

TEST_F(ArmingSupervisorTest, MotorsOffEscalatesADescentAndNothingElseReplacesIt) {
  ArmingSupervisor s = armed();  // rc: level_and_descend, imu: motors_off
  for (std::int64_t t = kMs; t <= 501 * kMs; t += kMs) {
    s.on_imu_sample(t);
    s.check(t);
  }
  ASSERT_EQ(s.failsafe(), FailsafeReason::kRcLost);
  s.on_rc_frame(510 * kMs, true);  // a second RC trigger: same reaction, ignored
  EXPECT_EQ(s.failsafe(), FailsafeReason::kRcLost);
  EXPECT_EQ(s.counters().failsafe_entries[3], 0u);
  s.check(560 * kMs);  // the IMU silent too: motors off
  EXPECT_EQ(s.failsafe(), FailsafeReason::kImuSilent);
  EXPECT_EQ(s.failsafe_reaction(), FailsafeReaction::kMotorsOff);
  EXPECT_FALSE(s.armed());
  EXPECT_EQ(s.counters().failsafe_entries[2], 1u);
  EXPECT_EQ(s.counters().failsafe_entries[1], 1u);
}

TEST_F(ArmingSupervisorTest, DisarmedNothingEntersAFailsafe) {
  ArmingSupervisor s{FailsafeConfig{}};
  s.check(10'000 * kMs);
  s.on_rc_frame(10'000 * kMs, true);
  EXPECT_FALSE(s.in_failsafe());
  EXPECT_TRUE(s.imu_silent(10'000 * kMs));  // none ever
  EXPECT_FALSE(s.rc_lost(10'500 * kMs));    // 0.5 s after the last frame
  EXPECT_TRUE(s.rc_lost(10'500 * kMs + 1));
}

TEST_F(ArmingSupervisorTest, NextCheckIsTheFirstSilenceDeadlineStillAhead) {
  FailsafeConfig c;  // IMU 50 ms (motors off), RC 0.5 s (descend)
  c.imu_reaction = FailsafeReaction::kLevelAndDescend;
  ArmingSupervisor disarmed{c};
  EXPECT_EQ(disarmed.next_check_ns(0), ArmingSupervisor::kNoCheckDue);
  ArmingSupervisor s = armed(c);  // IMU and RC last seen at 0
  // The IMU's deadline comes first; checking then (and not 1 ns earlier) latches it.
  EXPECT_EQ(s.next_check_ns(10 * kMs), 50 * kMs + 1);
  s.check(50 * kMs);
  EXPECT_FALSE(s.in_failsafe());
  s.check(s.next_check_ns(10 * kMs));
  EXPECT_EQ(s.failsafe(), FailsafeReason::kImuSilent);
  // That deadline has passed: the RC's is next; a new IMU sample moves its own ahead again.
  EXPECT_EQ(s.next_check_ns(60 * kMs), 500 * kMs + 1);
  s.on_imu_sample(470 * kMs);
  EXPECT_EQ(s.next_check_ns(480 * kMs), 500 * kMs + 1);
  EXPECT_EQ(s.next_check_ns(501 * kMs), 520 * kMs + 1);
  // Nothing ahead once both have passed; nothing while disarmed.
  EXPECT_EQ(s.next_check_ns(600 * kMs), ArmingSupervisor::kNoCheckDue);
  s.on_arm_switch(600 * kMs, kLow);
  s.on_rc_frame(600 * kMs, false);
  EXPECT_EQ(s.next_check_ns(600 * kMs), ArmingSupervisor::kNoCheckDue);
}

}  // namespace
}  // namespace hilbench::fc_node
