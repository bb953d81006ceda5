// The flight controller against a lockstep bench: its clock is the bench's
// (hilbench.debug.BenchClock, once per physics tick), so its IMU-silence failsafe counts bench
// time. That hexa-fc --lockstep gives the node that clock (and so a bench held between advances
// is no silence) is its main's: bench.system.campaign_lockstep_fc_mcast holds the bench between
// every ADVANCE of an armed run.
#include <gtest/gtest.h>

#include "bus_probe.hpp"
#include "fc_node_fixture.hpp"
#include "hilbench/dsdl/hilbench/debug/BenchClock.hpp"

namespace hilbench::fc_node {
namespace {

using dsdl::hilbench::debug::BenchClock;
using testing::kArmedSticks;
using testing::kDisarmedSticks;
using testing::kMs;

class LockstepClockTest : public testing::FcNodeTest {
 protected:
  LockstepClockTest() { bench_clock_ = true; }

  /// The bench's clock frame; the in-process bus stamps frames with wall_ns_ (which the node
  /// must not use).
  void send_clock(std::int64_t bench_ns) {
    BenchClock c;
    c.bench_time_usec = static_cast<std::uint64_t>(bench_ns / 1000);
    bus_.set_time_ns(wall_ns_);
    can::testing::send_message(probe_.link(), c, 127, clock_tid_++ & 31, 6);
    bus_.deliver_pending();
  }
  /// One bench tick at bench_ns: its clock frame first, then the IMU sample (unless silent) and
  /// RC every 20 ms; the node polled and stepped at its own clock, as hexa-fc --lockstep does.
  void tick(std::int64_t bench_ns, bool imu = true) {
    send_clock(bench_ns);
    if (imu) send_level_imu(bench_ns);
    if (bench_ns % (20 * kMs) == 0) send_rc(kArmedSticks, bench_ns);
    const std::int64_t now = fc_->bench_clock_ns();
    fc_->poll(now);
    if (imu) fc_->step(now);
    bus_.deliver_pending();
  }
  void arm_and_fly_to(std::int64_t to_ns) {
    send_clock(0);
    send_level_imu(0);
    send_rc(kDisarmedSticks, 0);
    send_rc(kArmedSticks, 0);
    for (std::int64_t t = kMs; t <= to_ns; t += kMs) tick(t);
  }
  std::int64_t wall_ns_ = 5'000'000'000'000;  // frames' arrival stamps: far from bench time
  std::uint8_t clock_tid_ = 0;
};

TEST_F(LockstepClockTest, TheNodesClockIsTheLatestBenchClock) {
  EXPECT_EQ(fc_->bench_clock_ns(), 0);
  send_clock(1234 * kMs);
  EXPECT_EQ(fc_->bench_clock_ns(), 1234 * kMs);
  EXPECT_EQ(fc_->counters().bench_clocks, 1u);
  send_clock(5 * kMs);  // a bench started again: its time starts again
  EXPECT_EQ(fc_->bench_clock_ns(), 5 * kMs);
}

TEST_F(LockstepClockTest, ImuSilenceIsAFailsafeAfter50MsOfBenchTime) {
  arm_and_fly_to(100 * kMs);
  ASSERT_TRUE(fc_->armed());
  // The IMU silent from 101 ms: still armed at 150 ms of bench time (50 ms since the last
  // sample), in failsafe by 151 ms (failsafe.imu_timeout_s 0.05).
  for (std::int64_t t = 101 * kMs; t <= 150 * kMs; t += kMs) tick(t, /*imu=*/false);
  EXPECT_EQ(fc_->failsafe(), FailsafeReason::kNone);
  EXPECT_TRUE(fc_->armed());
  tick(151 * kMs, /*imu=*/false);
  EXPECT_EQ(fc_->failsafe(), FailsafeReason::kImuSilent);
  EXPECT_FALSE(fc_->armed());
}

}  // namespace
}  // namespace hilbench::fc_node
