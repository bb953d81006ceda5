#include "hilbench/server/bench_server.hpp"

#include <chrono>
#include <cmath>
#include <ctime>

#include "hilbench/can/transport/clock.hpp"
#include "hilbench/server/bench_loop.hpp"
#include "hilbench/server/vehicle_bus_side.hpp"

namespace hilbench::server {
namespace {

/// Lockstep (realtime.lockstep): ticks back to back while an ADVANCE has bench time left (each
/// followed by the wait for the flight controller's answer), otherwise the bench is held:
/// commands are applied at once, every 0.5 ms, without stepping. No SCHED_FIFO: nothing here
/// keeps a deadline, and a FIFO thread stepping back to back would starve the flight controller
/// on a small host; memory locking and CPU pinning apply as configured.
plant::SchedulingOutcome run_lockstep_loop(
    RealtimeBench& bench, const BenchConfig& config, const std::atomic<bool>& stop,
    std::uint64_t max_ticks,
    const std::function<void(const plant::SchedulingOutcome&)>& on_scheduled) {
  plant::RealtimeSchedulingConfig scheduling = scheduling_config(config);
  scheduling.fifo_priority = 0;
  plant::SchedulingOutcome outcome = plant::apply_realtime_scheduling(scheduling);
  if (on_scheduled) on_scheduled(outcome);
  std::uint64_t ticks = 0;
  while (!stop.load(std::memory_order_relaxed) && !bench.shutdown_requested() &&
         (max_ticks == 0 || ticks < max_ticks)) {
    if (bench.advance_pending()) {
      plant::TickTiming timing;
      timing.tick = ticks;
      timing.woke_ns = plant::monotonic_now_ns();
      timing.deadline_ns = timing.woke_ns;
      bench.tick(timing);
      bench.wait_for_flight_controller();
      ++ticks;
    } else {
      bench.hold();
      const timespec pause{0, 500'000};
      ::nanosleep(&pause, nullptr);
    }
  }
  return outcome;
}

}  // namespace

BenchServer::BenchServer(const BenchConfig& config, ConfigTree tree, boost::asio::io_context& io,
                         can::Transport& transport, RecordingSettings recording)
    : config_(config),
      recording_(recording),
      bench_(config, io, transport),
      pump_(bench_, 1.0 / config.telemetry.statistics_rate_hz, config.recording.flush_interval_s),
      handler_(std::move(tree), config, bench_, pump_, std::move(recording)) {}

BenchServer::~BenchServer() = default;

double BenchServer::wall_time_s() const {
  const std::int64_t start = started_ns_.load(std::memory_order_acquire);
  return start == 0 ? 0.0 : static_cast<double>(can::monotonic_ns() - start) * 1e-9;
}

CommandReply BenchServer::command(const CommandRequest& request) {
  std::lock_guard lock(command_mutex_);
  return handler_.handle(request);
}

void BenchServer::run(const std::atomic<bool>& stop, double duration_s,
                      const std::function<void(const plant::SchedulingOutcome&)>& on_scheduled) {
  bench_.start();
  if (recording_.enabled) {
    RecordingRequest q;
    q.base_dir = recording_.base_dir;
    q.bench_id = recording_.bench_id;
    q.bus = recording_.bus;
    q.config_lines = recording_.config_lines;
    q.meta = recording_.meta;
    pump_.start_recording(std::move(q));
  }
  std::atomic<bool> stop_all{false};
  std::thread pump_thread([this, &stop_all] { pump_.run(stop_all); });
  const auto max_ticks =
      duration_s > 0.0
          ? static_cast<std::uint64_t>(std::llround(duration_s * config_.physics_rate_hz))
          : 0;
  const std::int64_t start_ns = can::monotonic_ns();
  started_ns_.store(start_ns, std::memory_order_release);
  std::thread rt_thread([&] {
    const auto scheduled = [&](const plant::SchedulingOutcome& o) {
      scheduling_ = o;
      if (on_scheduled) on_scheduled(o);
    };
    if (config_.realtime.lockstep) {
      run_lockstep_loop(bench_, config_, stop, max_ticks, scheduled);
    } else {
      run_bench_loop(bench_, config_, stop, max_ticks, scheduled);
    }
  });
  rt_thread.join();
  wall_s_ = static_cast<double>(can::monotonic_ns() - start_ns) * 1e-9;
  // Let the pump drain and write the last telemetry before the summary.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  last_folder_ = pump_.recording_path();
  if (!last_folder_.empty()) pump_.stop_recording(summary());
  stop_all.store(true, std::memory_order_release);
  pump_thread.join();
}

nlohmann::json BenchServer::summary() const {
  const BenchFlightMetrics& m = bench_.metrics();
  const RunTiming t = pump_.run_timing();
  const double period_s = 1.0 / config_.physics_rate_hz;
  std::uint64_t esc_timeouts = 0;
  for (int k = 0; k < 6; ++k) esc_timeouts += bench_.bus_side().nodes().esc(k).counters().timeouts;
  nlohmann::json types = nlohmann::json::array();
  for (const MessageTypeRate& r : pump_.last_bus_statistics().types) {
    types.push_back({{"type", r.type_name},
                     {"frames_per_s", r.frames_per_s},
                     {"bytes_per_s", r.bytes_per_s},
                     {"load_percent", r.load_percent}});
  }
  // The physics loop's figures as before, and every loop's (timing_analysis.hpp) beside them.
  nlohmann::json timing = {{"ticks", t.ticks},
                           {"overruns", t.overruns},
                           {"skipped_ticks", t.skipped_ticks},
                           {"lost_samples", t.lost_samples},
                           {"wake_p50_us", t.wake_p50_us},
                           {"wake_p99_us", t.wake_p99_us},
                           {"wake_p999_us", t.wake_p999_us},
                           {"wake_max_us", t.wake_max_us},
                           {"step_p50_us", t.step_p50_us},
                           {"step_p99_us", t.step_p99_us},
                           {"step_max_us", t.step_max_us},
                           {"scheduling", scheduling_.summary()}};
  timing.update(pump_.timing_summary());
  const ClosedLoopCounters& c = bench_.closed_loop_counters();
  timing["closed_loop_counts"] = {{"matched", c.matched},
                                  {"tags_unmatched", c.tags_unmatched},
                                  {"commands_untagged", c.commands_untagged},
                                  {"timing_marks_dropped", bench_.marks_dropped()}};
  return {
      {"simulated_s", static_cast<double>(bench_.ticks()) * period_s},
      {"wall_s", wall_s_},
      {"mode", config_.realtime.lockstep ? "lockstep" : "realtime"},
      {"flight_controller_seen_at_s", m.flight_controller_seen_at_s},
      {"flight_s", static_cast<double>(m.flight_ticks) * period_s},
      {"max_abs_error_deg",
       {{"pitch", m.max_abs_error_deg[0]},
        {"roll", m.max_abs_error_deg[1]},
        {"yaw", m.max_abs_error_deg[2]}}},
      {"max_abs_altitude_error_m", m.max_abs_altitude_error_m},
      {"diverged", m.diverged},
      {"esc_timeouts", esc_timeouts},
      {"timing", timing},
      {"bus",
       {{"frames_per_s", pump_.last_bus_statistics().frames_per_s},
        {"bytes_per_s", pump_.last_bus_statistics().bytes_per_s},
        {"load_percent", pump_.last_bus_statistics().load_percent},
        {"peak_load_percent", pump_.peak_bus_load_percent()},
        {"frames", pump_.last_bus_statistics().frames},
        {"frame_copies_dropped", bench_.frames_dropped()},
        {"types", types}}},
      {"telemetry_dropped", bench_.telemetry_dropped()},
      {"run_folder", last_folder_},
      {"lockstep",
       {{"enabled", config_.realtime.lockstep},
        {"fc_waits", bench_.lockstep_fc_waits()},
        {"fc_timeouts", bench_.lockstep_fc_timeouts()}}},
  };
}

}  // namespace hilbench::server
