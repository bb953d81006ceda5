// judge_realtime (realtime_validity.hpp): a run is judged only when its real-time bench kept
// real time over it. The windows are the bench's timing_statistics as the runner hears them.
#include "hilbench/server/campaign/realtime_validity.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace hilbench::server::campaign {
namespace {

// One window a second from t = 1 s to t = last_s (bench time), 0.3 ms late at most, no skips,
// the counters carried on from `skipped` (cumulative since the bench started).
std::vector<RealtimeWindow> quiet_run(int last_s, std::uint64_t skipped = 0) {
  std::vector<RealtimeWindow> w;
  for (int t = 1; t <= last_s; ++t) w.push_back({static_cast<double>(t), 0.3, skipped});
  return w;
}

TEST(RealtimeValidity, AQuietRunIsOnTimeAndCovered) {
  const RealtimeValidity v = judge_realtime(quiet_run(10), 2.0, 9.5, 10.0);
  EXPECT_TRUE(v.on_time);
  EXPECT_TRUE(v.covered);
  EXPECT_DOUBLE_EQ(v.worst_wake_ms, 0.3);
  EXPECT_EQ(v.skipped_ticks, 0u);
  EXPECT_TRUE(v.reason.empty());
}

TEST(RealtimeValidity, ALateTickInsideTheRunMakesItNotOnTimeAndSaysHowLate) {
  std::vector<RealtimeWindow> w = quiet_run(10);
  w[4].wake_max_ms = 46.8;  // the window (4 s, 5 s]
  const RealtimeValidity v = judge_realtime(w, 2.0, 9.5, 10.0);
  EXPECT_FALSE(v.on_time);
  EXPECT_DOUBLE_EQ(v.worst_wake_ms, 46.8);
  EXPECT_DOUBLE_EQ(v.worst_window_s, 5.0);
  EXPECT_NE(v.reason.find("46.8 ms"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("limit 10 ms"), std::string::npos) << v.reason;
  // Up to the limit is on time.
  w[4].wake_max_ms = 10.0;
  EXPECT_TRUE(judge_realtime(w, 2.0, 9.5, 10.0).on_time);
}

TEST(RealtimeValidity, WindowsThatCoverPartOfTheRunCountThoseOutsideDoNot) {
  std::vector<RealtimeWindow> w = quiet_run(10);
  w[1].wake_max_ms = 30.0;  // (1 s, 2 s]: before the run starts at 2.5 s
  w[9].wake_max_ms = 30.0;  // (9 s, 10 s]: after it ends at 8.9 s
  EXPECT_TRUE(judge_realtime(w, 2.5, 8.9, 10.0).on_time);
  // (2 s, 3 s] holds the run's first half second; (8 s, 9 s] its end.
  EXPECT_FALSE(judge_realtime(w, 1.5, 8.9, 10.0).on_time);
  EXPECT_FALSE(judge_realtime(w, 2.5, 9.2, 10.0).on_time);
}

TEST(RealtimeValidity, SkippedTicksAreTheRiseOfTheCumulativeCounterOverTheRun) {
  std::vector<RealtimeWindow> w = quiet_run(10, 40);                   // 40 skipped before this run
  for (std::size_t i = 6; i < w.size(); ++i) w[i].skipped_ticks = 65;  // 25 more in (6 s, 7 s]
  const RealtimeValidity v = judge_realtime(w, 2.0, 9.5, 10.0);
  EXPECT_FALSE(v.on_time);
  EXPECT_EQ(v.skipped_ticks, 25u);
  EXPECT_NE(v.reason.find("25 tick(s) skipped"), std::string::npos) << v.reason;
  // Skips before the run do not count.
  EXPECT_TRUE(judge_realtime(w, 7.5, 9.5, 10.0).on_time);
}

TEST(RealtimeValidity, OnlyTheWindowsSinceTheRunsResetCount) {
  // The run before (stamps up to 23 s) was late at 5 s; then RESET: bench time starts over.
  std::vector<RealtimeWindow> w = quiet_run(23);
  w[4].wake_max_ms = 46.8;
  w[10].skipped_ticks = 25;
  for (std::size_t i = 11; i < w.size(); ++i) w[i].skipped_ticks = 25;
  const std::vector<RealtimeWindow> after = quiet_run(10, 25);
  w.insert(w.end(), after.begin(), after.end());
  const RealtimeValidity v = judge_realtime(w, 2.0, 9.5, 10.0);
  EXPECT_TRUE(v.on_time) << v.reason;
  EXPECT_EQ(v.skipped_ticks, 0u);
}

TEST(RealtimeValidity, NotCoveredUntilAWindowAtOrAfterTheEndArrives) {
  const std::vector<RealtimeWindow> w = quiet_run(9);
  EXPECT_FALSE(judge_realtime(w, 2.0, 9.5, 10.0).covered);
  EXPECT_TRUE(judge_realtime(w, 2.0, 9.0, 10.0).covered);
  EXPECT_FALSE(judge_realtime({}, 2.0, 9.0, 10.0).covered);
  EXPECT_TRUE(judge_realtime({}, 2.0, 9.0, 10.0).on_time);  // no evidence against it
}

}  // namespace
}  // namespace hilbench::server::campaign
