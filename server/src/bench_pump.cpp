#include "hilbench/server/bench_pump.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "hilbench/can/transport/clock.hpp"

namespace hilbench::server {
namespace {

constexpr auto kPumpPeriod = std::chrono::milliseconds(5);

/// The wake-up and step-time figures of a LoopTimingRow or a RunTiming.
template <typename Figures>
void fill_percentiles(const plant::LatencyHistogram& wake, const plant::LatencyHistogram& step,
                      Figures& out) {
  out.wake_p50_us = wake.percentile_us(50.0);
  out.wake_p99_us = wake.percentile_us(99.0);
  out.wake_p999_us = wake.percentile_us(99.9);
  out.wake_max_us = wake.max_us();
  out.step_p50_us = step.percentile_us(50.0);
  out.step_p99_us = step.percentile_us(99.0);
  out.step_max_us = step.max_us();
}

can::bus_model::BusBitrates bus_bitrates(const BenchConfig& config) {
  can::bus_model::BusBitrates b;
  b.nominal_bps = config.can.bitrate_bps;
  b.data_bps = std::max(config.can.data_bitrate_bps, config.can.bitrate_bps);
  b.bit_rate_switch = b.data_bps > b.nominal_bps;
  return b;
}

TimingPeriods timing_periods(const BenchConfig& config) {
  TimingPeriods p;
  p.physics_s = 1.0 / config.physics_rate_hz;
  p.imu_s = 1.0 / config.imu.rate_hz;
  p.flight_controller_s = 1.0 / config.attitude.rate_hz;
  return p;
}

}  // namespace

BenchPump::BenchPump(RealtimeBench& bench, double statistics_period_s, double flush_interval_s)
    : bench_(bench),
      statistics_period_s_(statistics_period_s),
      flush_interval_s_(flush_interval_s),
      bitrate_bps_(bench.config().can.bitrate_bps),
      bus_(bus_bitrates(bench.config()), bench.config().can.load_stuffing),
      timing_(timing_periods(bench.config())) {}

void BenchPump::start_recording(RecordingRequest request) {
  std::lock_guard lock(requests_mutex_);
  start_request_ = std::make_unique<RecordingRequest>(std::move(request));
}

void BenchPump::stop_recording(const nlohmann::json& summary) {
  std::lock_guard lock(requests_mutex_);
  stop_request_ = std::make_unique<nlohmann::json>(summary);
}

std::string BenchPump::recording_path() const {
  std::lock_guard lock(requests_mutex_);
  return path_;
}

std::string BenchPump::recording_error() const {
  std::lock_guard lock(requests_mutex_);
  return error_;
}

void BenchPump::record_command(const nlohmann::json& record) {
  std::lock_guard lock(requests_mutex_);
  command_records_.push_back(record);
}

void BenchPump::carry_out_requests() {
  std::unique_ptr<RecordingRequest> start;
  std::unique_ptr<nlohmann::json> stop;
  std::vector<nlohmann::json> commands;
  {
    std::lock_guard lock(requests_mutex_);
    start.swap(start_request_);
    stop.swap(stop_request_);
    commands.swap(command_records_);
  }
  if (folder_) {
    for (const nlohmann::json& c : commands) folder_->command(c);
  }
  if (stop && folder_) {
    folder_->timing_histograms(timing_.to_json(true));
    if (!stop->contains("timing")) (*stop)["timing"] = timing_.to_json(false);
    folder_->finish(*stop);
    folder_.reset();
    std::lock_guard lock(requests_mutex_);
    path_.clear();
  }
  if (start) {
    if (folder_) folder_->finish({{"ended", "a new recording started"}});
    try {
      folder_ = std::make_unique<RunFolder>(start->base_dir, start->bench_id, start->bus,
                                            start->config_lines, start->meta);
      std::lock_guard lock(requests_mutex_);
      path_ = folder_->path();
      error_.clear();
    } catch (const std::exception& e) {
      folder_.reset();
      std::lock_guard lock(requests_mutex_);
      path_.clear();
      error_ = e.what();
    }
  }
}

void BenchPump::drain() {
  TelemetrySample sample;
  while (bench_.telemetry().try_pop(sample)) {
    for (BenchObserver* o : observers_) o->on_telemetry(sample);
    if (folder_) folder_->telemetry(sample);
  }
  FrameRecord frame;
  while (bench_.frames().try_pop(frame)) {
    bus_.add(frame.frame);
    if (folder_) folder_->frame(frame);
  }
  BenchEvent event;
  while (bench_.events().try_pop(event)) {
    for (BenchObserver* o : observers_) o->on_event(event);
    if (folder_) folder_->event(event);
  }
  CommandOutcome outcome;
  while (bench_.outcomes().try_pop(outcome)) {
    for (BenchObserver* o : observers_) o->on_outcome(outcome);
  }
  TickTimingSample t;
  while (bench_.timing().try_pop(t)) {
    window_wake_.record_ns(t.late_ns);
    window_step_.record_ns(t.step_ns);
    run_wake_.record_ns(t.late_ns);
    run_step_.record_ns(t.step_ns);
    ++ticks_;
    overruns_ += t.overrun ? 1 : 0;
    skipped_ += t.skipped_before;
    timing_.add_tick(t);
  }
  TimingMark mark;
  while (bench_.marks().try_pop(mark)) timing_.add_mark(mark);
}

void BenchPump::statistics(double wall_s) {
  LoopTimingRow row;
  row.wall_time_s = wall_s;
  row.ticks = ticks_;
  row.overruns = overruns_;
  row.skipped_ticks = skipped_;
  fill_percentiles(window_wake_, window_step_, row);
  window_wake_.reset();
  window_step_.reset();
  for (BenchObserver* o : observers_) o->on_timing(row);
  if (folder_) folder_->timing(row);
  const std::vector<LoopWindowRow> loops = timing_.take_window();
  for (BenchObserver* o : observers_) o->on_loop_timing(loops);
  if (folder_) {
    folder_->loop_timing(wall_s, loops);
    folder_->timing_histograms(timing_.to_json(true));
  }

  // Rates per second of bench time: the wall clock's in real time; in lockstep the bench time
  // the window covered (a held window keeps the last figures).
  double window_s = statistics_period_s_;
  if (bench_.lockstep()) {
    const double sim_s = bench_.time_s();
    window_s = sim_s - last_statistics_sim_s_;
    last_statistics_sim_s_ = sim_s;
  }
  if (window_s > 0.0) last_bus_ = bus_.take(window_s);
  peak_bus_load_ = std::max(peak_bus_load_, last_bus_.load_percent);
  if (last_bus_.load_percent > 100.0 && !overload_warned_) {
    // The frames timed as on a bus of can.bitrate_bps (can.load_stuffing's stuff bits): above
    // 100 % no real bus of this bit rate carries the traffic, whatever vcan or the multicast bus
    // let through.
    overload_warned_ = true;
    BenchEvent e;
    e.sim_ns = static_cast<std::int64_t>(bench_.time_s() * 1e9);
    e.severity = EventSeverity::kWarning;
    copy_text(e.code, "bus_overload");
    char text[160];
    std::snprintf(text, sizeof text,
                  "the traffic needs %.0f %% of a %.0f kbit/s bus (%s the most): it would not "
                  "fit a real bus; lower its rate or use CAN FD",
                  last_bus_.load_percent, bitrate_bps_ * 1e-3,
                  last_bus_.types.empty() ? "?" : last_bus_.types.front().type_name.c_str());
    copy_text(e.message, text);
    std::fprintf(stderr, "hilbench: warning: %s\n", text);
    for (BenchObserver* o : observers_) o->on_event(e);
    if (folder_) folder_->event(e);
  }
  for (BenchObserver* o : observers_) o->on_bus(last_bus_);
  if (folder_) folder_->bus(wall_s, last_bus_);
}

void BenchPump::run(const std::atomic<bool>& stop) {
  const std::int64_t start_ns = can::monotonic_ns();
  std::int64_t next_statistics_ns =
      start_ns + static_cast<std::int64_t>(statistics_period_s_ * 1e9);
  std::int64_t next_flush_ns = start_ns + static_cast<std::int64_t>(flush_interval_s_ * 1e9);
  for (;;) {
    const bool stopping = stop.load(std::memory_order_acquire);
    carry_out_requests();
    drain();
    const std::int64_t now_ns = can::monotonic_ns();
    if (now_ns >= next_statistics_ns) {
      statistics(static_cast<double>(now_ns - start_ns) * 1e-9);
      next_statistics_ns += static_cast<std::int64_t>(statistics_period_s_ * 1e9);
      if (next_statistics_ns < now_ns) next_statistics_ns = now_ns;
    }
    if (folder_ && (now_ns >= next_flush_ns || stopping)) {
      if (!folder_->flush()) {
        std::lock_guard lock(requests_mutex_);
        error_ = folder_->error();
      }
      next_flush_ns = now_ns + static_cast<std::int64_t>(flush_interval_s_ * 1e9);
    }
    if (stopping) break;
    std::this_thread::sleep_for(kPumpPeriod);
  }
  carry_out_requests();
}

RunTiming BenchPump::run_timing() const {
  RunTiming r;
  r.ticks = ticks_;
  r.overruns = overruns_;
  r.skipped_ticks = skipped_;
  r.lost_samples = bench_.timing_dropped();
  fill_percentiles(run_wake_, run_step_, r);
  return r;
}

}  // namespace hilbench::server
