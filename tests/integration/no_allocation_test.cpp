// The whole lockstep loop (plant, sensors, disturbances, estimator, attitude controller, altitude
// hold, mixer, metrics, logging into reserved storage; over DroneCAN also every node's encode,
// frames, bus and reassembly) does not allocate: a run's allocation count, all of it set-up, does
// not grow with its simulated duration.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>

#include "common/counting_allocator.hpp"
#include "hilbench/server/fault_state.hpp"
#include "integration_helpers.hpp"
#include "server/realtime_bench_harness.hpp"

namespace hilbench::server {
namespace {

long allocations_of_run(const BenchConfig& config, bool keep_log) {
  const long before = hilbench::testing::allocation_count();
  const RunResult result = run_lockstep(config, keep_log);
  EXPECT_FALSE(result.metrics.diverged);
  return hilbench::testing::allocation_count() - before;
}

TEST(NoAllocation, CounterSeesAllocations) {
  const long before = hilbench::testing::allocation_count();
  int* volatile p = new int(3);
  delete p;
  EXPECT_EQ(hilbench::testing::allocation_count() - before, 1);
}

TEST(NoAllocation, CounterSeesMallocAndEigenHeapMatrices) {
  long before = hilbench::testing::allocation_count();
  void* volatile p = std::malloc(64);
  std::free(p);
  EXPECT_EQ(hilbench::testing::allocation_count() - before, 1);
  before = hilbench::testing::allocation_count();
  {
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(8, 8);  // heap storage via Eigen's malloc
    EXPECT_EQ(m.trace(), 8.0);
  }
  EXPECT_GE(hilbench::testing::allocation_count() - before, 1);
}

TEST(NoAllocation, LockstepLoopAllocationsDoNotGrowWithDuration) {
  for (const char* run : {"d_rc_large_delta_plus", "e_hover_experiment"}) {
    for (const bool keep_log : {false, true}) {
      const BenchConfig short_run = testing::paper_run_config(run, {"bench.duration_s=6"});
      const BenchConfig long_run = testing::paper_run_config(run, {"bench.duration_s=18"});
      EXPECT_EQ(allocations_of_run(short_run, keep_log), allocations_of_run(long_run, keep_log))
          << run << (keep_log ? " with log" : " without log");
    }
  }
}

// Over DroneCAN the first second is busier than the rest: every node is heard, asked for its
// GetNodeInfo and answers. A run that ends inside it allocates exactly as much as a long one.
TEST(NoAllocation, DronecanStartUpAndDiscoveryDoNotAllocate) {
  const BenchConfig short_run = testing::paper_run_config(
      "e_hover_experiment", {"bench.duration_s=0.3", "bench.settle_time_s=0.1"});
  const BenchConfig long_run = testing::paper_run_config(
      "e_hover_experiment", {"bench.duration_s=12", "bench.settle_time_s=0.1"});
  ASSERT_EQ(short_run.can.link, LockstepLink::kDronecan);
  EXPECT_EQ(allocations_of_run(short_run, true), allocations_of_run(long_run, true));
}

}  // namespace
}  // namespace hilbench::server

// The real-time bench's tick (plant, sensors, the vehicle's nodes and their frames, the pilot,
// telemetry, timing, frame and event pushes, command application) on the in-process bus with
// hexa-fc's flight controller node: after a warm-up, ticks allocate nothing, whether 2 s or 6 s
// of them, with commands applied between them. What the harness does around each tick (bus
// delivery, the flight controller, draining the queues as the pump would) is counted too.

namespace hilbench::server {
namespace {

struct TimedCommand {
  double at_fraction;  ///< of the window
  BenchCommandKind kind;
  std::array<double, 4> values;
  int profile;
};

constexpr TimedCommand kCommandSchedule[] = {
    {0.10, BenchCommandKind::kSetReference, {3.0, -2.0, 5.0, 10.0}, 0},
    {0.20, BenchCommandKind::kPause, {}, 0},
    {0.30, BenchCommandKind::kResume, {}, 0},
    {0.40, BenchCommandKind::kSetRcProfile, {}, 1},
    {0.55, BenchCommandKind::kDisarm, {}, 0},
    {0.60, BenchCommandKind::kArm, {}, 0},
    {0.70, BenchCommandKind::kSetRcProfile, {}, 0},
    {0.80, BenchCommandKind::kReset, {}, 0},
    {0.90, BenchCommandKind::kSetReference, {-4.0, 4.0, -10.0, 8.0}, 0},
};

class RealtimeBenchWindow {
 public:
  explicit RealtimeBenchWindow(testing::InprocBench& harness) : harness_(harness) {}
  /// Runs `ticks` ticks with the command schedule; returns the allocations they made.
  long run(std::uint64_t ticks) {
    std::size_t next = 0;
    const long before = hilbench::testing::allocation_count();
    for (std::uint64_t i = 0; i < ticks; ++i) {
      const std::size_t count = sizeof kCommandSchedule / sizeof kCommandSchedule[0];
      while (next < count && static_cast<double>(i) >=
                                 kCommandSchedule[next].at_fraction * static_cast<double>(ticks)) {
        BenchCommand c;
        c.id = ++id_;
        c.kind = kCommandSchedule[next].kind;
        c.values = kCommandSchedule[next].values;
        c.profile = kCommandSchedule[next].profile;
        if (!harness_.bench().commands().try_push(c)) ++refused_;
        ++posted_;
        ++next;
      }
      harness_.tick();
    }
    return hilbench::testing::allocation_count() - before;
  }
  std::uint64_t posted() const { return posted_; }
  std::uint64_t refused() const { return refused_; }

 private:
  testing::InprocBench& harness_;
  std::uint32_t id_ = 0;
  std::uint64_t posted_ = 0;
  std::uint64_t refused_ = 0;
};

TEST(NoAllocation, RealtimeBenchTickDoesNotAllocateAfterAWarmUp) {
  const BenchConfig config = build_bench_config(load_config_dir(testing::kConfigDir));
  RealtimeBenchOptions options;
  options.publish = true;
  options.tap_frames = true;
  auto harness = std::make_unique<testing::InprocBench>(config, options, true);
  RealtimeBenchWindow window(*harness);
  const std::uint64_t second = harness->ticks_per_second();

  window.run(2 * second);  // warm-up: start-up, node discovery, every command once
  ASSERT_TRUE(harness->telemetry().flight_controller_seen || harness->fc()->armed())
      << "the flight controller never flew the vehicle";
  const std::uint64_t telemetry_before = harness->telemetry_count();
  const std::uint64_t frames_before = harness->frames();
  const std::uint64_t timings_before = harness->timings();
  const std::size_t outcomes_before = harness->outcome_count();

  const long short_window = window.run(2 * second);
  const long long_window = window.run(6 * second);
  EXPECT_EQ(short_window, 0) << "allocations in 2 s of ticks";
  EXPECT_EQ(long_window, 0) << "allocations in 6 s of ticks";
  EXPECT_EQ(short_window, long_window);

  // The windows did what they claim: every push and every command happened.
  const std::size_t commands = sizeof kCommandSchedule / sizeof kCommandSchedule[0];
  EXPECT_EQ(window.refused(), 0u);
  EXPECT_EQ(harness->outcome_count() - outcomes_before, 2 * commands);
  EXPECT_EQ(harness->timings() - timings_before, 8 * second);
  EXPECT_GT(harness->telemetry_count() - telemetry_before, 8 * second / 10);
  EXPECT_GT(harness->frames() - frames_before, 8 * second);
  EXPECT_GT(harness->events(), 0u);
  EXPECT_EQ(harness->bench().telemetry_dropped(), 0u);
  EXPECT_EQ(harness->bench().frames_dropped(), 0u);
  EXPECT_EQ(harness->bench().timing_dropped(), 0u);
}

// Every fault active at once (sensor, ESC, plant and all the CAN frame faults on every frame,
// the delay ring filling and emptying, a bus-off and its recovery, the babbling node and the bus
// load, a flight-controller restart and overrun), injected and
// cleared inside the measured windows: the ticks still allocate nothing.
std::vector<BenchCommand> fault_commands() {
  struct Spec {
    const char* name;
    std::array<double, 6> values;
    const char* target;
  };
  const Spec specs[] = {
      {"motor_loss", {2, 0.5}, ""},
      {"motor_stuck", {3}, ""},
      {"esc_error", {4}, ""},
      {"esc_silent", {5}, ""},
      {"imu_frozen", {}, ""},
      {"imu_bias", {0.01, 0, 0, 0, 0, 0.1}, ""},
      {"imu_noise", {0.01, 0.1}, ""},
      {"gyro_saturation", {5}, ""},
      {"mag_disturbance", {0.1, 0, 0}, ""},
      {"can_drop", {0.1}, "all"},
      {"can_delay", {5, 0.5}, "all"},
      {"can_duplicate", {0.2}, "all"},
      {"can_corrupt", {0.1}, "uavcan.equipment.esc.Status"},
      {"bus_off", {0.02}, ""},
      {"babbling_node", {2000, 5}, ""},
      {"bus_load", {20}, ""},
      {"fc_restart", {}, ""},  // the flight controller node in the harness answers and restarts
      {"fc_overrun", {1}, ""},
  };
  std::vector<BenchCommand> out;
  for (const Spec& s : specs) {
    BenchCommand c;
    c.kind = BenchCommandKind::kInjectFault;
    c.fault.kind = *fault_kind_from_name(s.name);
    c.fault.values = s.values;
    if (fault_info(c.fault.kind).takes_target) c.fault.target = *parse_fault_target(s.target);
    out.push_back(c);
  }
  return out;
}

long run_with_faults(testing::InprocBench& harness, const std::vector<BenchCommand>& injects,
                     std::uint64_t ticks, std::uint32_t& id) {
  const long before = hilbench::testing::allocation_count();
  for (std::uint64_t i = 0; i < ticks; ++i) {
    if (i == 0 || i == ticks / 2) {
      for (BenchCommand c : injects) {
        c.id = ++id;
        EXPECT_TRUE(harness.bench().commands().try_push(c));
      }
    }
    if (i == ticks / 4 || i == 3 * ticks / 4) {
      BenchCommand clear;
      clear.id = ++id;
      clear.kind = BenchCommandKind::kClearFault;
      clear.fault.kind = FaultKind::kImuFrozen;
      EXPECT_TRUE(harness.bench().commands().try_push(clear));
      clear.id = ++id;
      clear.fault.kind = FaultKind::kEscSilent;
      EXPECT_TRUE(harness.bench().commands().try_push(clear));
    }
    harness.tick();
  }
  return hilbench::testing::allocation_count() - before;
}

TEST(NoAllocation, RealtimeBenchTickWithFaultsActiveDoesNotAllocate) {
  const BenchConfig config = build_bench_config(load_config_dir(testing::kConfigDir));
  auto harness = std::make_unique<testing::InprocBench>(config, RealtimeBenchOptions{}, true);
  const std::vector<BenchCommand> injects = fault_commands();
  const std::uint64_t second = harness->ticks_per_second();
  std::uint32_t id = 0;
  harness->ticks(2 * second);
  run_with_faults(*harness, injects, 2 * second, id);  // warm-up: every fault path once
  const std::size_t outcomes_before = harness->outcome_count();
  const std::size_t events_before = harness->event_count();
  const long short_window = run_with_faults(*harness, injects, 2 * second, id);
  const long long_window = run_with_faults(*harness, injects, 6 * second, id);
  EXPECT_EQ(short_window, 0) << "allocations in 2 s of ticks with faults";
  EXPECT_EQ(long_window, 0) << "allocations in 6 s of ticks with faults";
  EXPECT_EQ(harness->outcome_count() - outcomes_before, 2 * (2 * injects.size() + 4));
  EXPECT_GT(harness->event_count(), events_before) << "fault events were emitted";
  for (std::size_t i = outcomes_before; i < harness->outcome_count(); ++i) {
    EXPECT_TRUE(harness->outcome(i).done) << text_of(harness->outcome(i).message);
  }
}

}  // namespace
}  // namespace hilbench::server
