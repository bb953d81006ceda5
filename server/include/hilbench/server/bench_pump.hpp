#pragma once
// The consumer side of the real-time bench: one thread that drains RealtimeBench's output queues
// every pump period (5 ms) and hands what it finds to the observers (DDS publishers, the run
// summary, tests) and to the run folder while recording; every statistics period it turns the
// tick timings into loop timing statistics (wake-up latency and execution time percentiles) and
// the frames into bus statistics. Nothing here runs on the real-time thread.
//
// Recording is started and stopped from any thread (start_recording/stop_recording post a
// request the pump thread carries out), so only the pump thread ever writes the folder.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hilbench/plant/realtime/latency_histogram.hpp"
#include "hilbench/server/bench_messages.hpp"
#include "hilbench/server/bus_statistics.hpp"
#include "hilbench/server/realtime_bench.hpp"
#include "hilbench/server/run_folder.hpp"
#include "hilbench/server/timing_analysis.hpp"

namespace hilbench::server {

class BenchObserver {
 public:
  virtual ~BenchObserver() = default;
  virtual void on_telemetry(const TelemetrySample&) {}
  virtual void on_event(const BenchEvent&) {}
  virtual void on_outcome(const CommandOutcome&) {}
  virtual void on_timing(const LoopTimingRow&) {}
  /// Every statistics period: each loop's figures over the window (timing_analysis.hpp).
  virtual void on_loop_timing(const std::vector<LoopWindowRow>&) {}
  virtual void on_bus(const BusStatisticsSnapshot&) {}
};

/// Whole-run timing figures (from the first tick).
struct RunTiming {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_ticks = 0;
  std::uint64_t lost_samples = 0;  ///< timing samples the full queue dropped
  double wake_p50_us = 0.0, wake_p99_us = 0.0, wake_p999_us = 0.0, wake_max_us = 0.0;
  double step_p50_us = 0.0, step_p99_us = 0.0, step_max_us = 0.0;
};

struct RecordingRequest {
  std::string base_dir;
  std::string bench_id;
  std::string bus;
  std::vector<std::string> config_lines;
  nlohmann::json meta;
};

class BenchPump {
 public:
  /// The bus statistics use the bench's can.bitrate_bps, can.data_bitrate_bps and
  /// can.load_stuffing.
  BenchPump(RealtimeBench& bench, double statistics_period_s, double flush_interval_s);
  void add_observer(BenchObserver* observer) { observers_.push_back(observer); }

  /// The pump loop; returns when stop is true, after a last drain.
  void run(const std::atomic<bool>& stop);

  /// From any thread; carried out by the pump thread within a pump period.
  void start_recording(RecordingRequest request);
  void stop_recording(const nlohmann::json& summary);
  /// The folder being recorded into ("" when none), and the last recording error.
  std::string recording_path() const;
  std::string recording_error() const;
  /// Appends a line to commands.jsonl while recording (from any thread).
  void record_command(const nlohmann::json& record);

  /// Call after run() returned.
  RunTiming run_timing() const;
  const BusStatisticsSnapshot& last_bus_statistics() const { return last_bus_; }
  double peak_bus_load_percent() const { return peak_bus_load_; }
  /// Whole-run timing of every loop (timing_histograms.json without the bins).
  nlohmann::json timing_summary() const { return timing_.to_json(false); }

 private:
  void drain();
  void statistics(double wall_s);
  void carry_out_requests();

  RealtimeBench& bench_;
  double statistics_period_s_;
  double flush_interval_s_;
  std::vector<BenchObserver*> observers_;
  double bitrate_bps_;
  bool overload_warned_ = false;
  BusStatistics bus_;
  BusStatisticsSnapshot last_bus_;
  double peak_bus_load_ = 0.0;
  double last_statistics_sim_s_ = 0.0;  ///< lockstep: bench time of the last statistics
  plant::LatencyHistogram window_wake_, window_step_, run_wake_, run_step_;
  std::uint64_t ticks_ = 0, overruns_ = 0, skipped_ = 0;
  TimingAnalysis timing_;
  std::unique_ptr<RunFolder> folder_;

  mutable std::mutex requests_mutex_;  ///< guards the requests and the path/error strings
  std::unique_ptr<RecordingRequest> start_request_;
  std::unique_ptr<nlohmann::json> stop_request_;
  std::vector<nlohmann::json> command_records_;
  std::string path_, error_;
};

}  // namespace hilbench::server
