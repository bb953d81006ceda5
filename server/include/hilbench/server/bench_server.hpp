#pragma once
// The bench server without its front ends: the vehicle (RealtimeBench) on its real-time thread,
// the pump on a consumer thread (observers, statistics, the run folder), and the command handler.
// Front ends (DDS in hilbench serve, the mission of hilbench run, tests) attach as observers and
// send commands through commands().
//
// Lifecycle: construct (configured: models built, transport open, nothing running) -> run()
// (active: the threads run; recording starts when recording.enabled) -> run() returns after stop,
// a SHUTDOWN command or the duration (finished: threads joined, the run folder has its
// summary.json) -> summary().
#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "hilbench/plant/realtime/realtime_scheduling.hpp"
#include "hilbench/server/bench_pump.hpp"
#include "hilbench/server/command_handler.hpp"
#include "hilbench/server/realtime_bench.hpp"

namespace hilbench::server {

class BenchServer {
 public:
  BenchServer(const BenchConfig& config, ConfigTree tree, boost::asio::io_context& io,
              can::Transport& transport, RecordingSettings recording);
  ~BenchServer();

  void add_observer(BenchObserver* observer) { pump_.add_observer(observer); }
  /// Thread-safe (serialised): any front end may call it.
  CommandReply command(const CommandRequest& request);
  /// See CommandHandler::set_flight_controller_host; commands may already arrive (DDS).
  void set_flight_controller_host(FlightControllerHost* host) {
    std::lock_guard lock(command_mutex_);
    handler_.set_flight_controller_host(host);
  }
  /// A fresh command ID for front ends that have none of their own.
  std::uint32_t next_command_id() { return next_id_.fetch_add(1) + 1; }

  /// Blocks until stop, SHUTDOWN, or duration_s of bench time (0: no limit). A lockstep bench
  /// (realtime.lockstep) runs only by ADVANCE and is held in between (realtime_bench.hpp).
  /// on_scheduled hears the real-time scheduling outcome once, from the real-time thread.
  void run(const std::atomic<bool>& stop, double duration_s,
           const std::function<void(const plant::SchedulingOutcome&)>& on_scheduled = {});

  nlohmann::json summary() const;
  const RealtimeBench& bench() const { return bench_; }
  const BenchPump& pump() const { return pump_; }
  /// For front ends that add lines to the run folder's commands.jsonl (thread-safe).
  BenchPump& pump() { return pump_; }
  const plant::SchedulingOutcome& scheduling() const { return scheduling_; }
  std::string run_folder() const { return last_folder_; }
  /// Wall clock (CLOCK_MONOTONIC) since run() began; 0 before (any thread).
  double wall_time_s() const;

 private:
  const BenchConfig& config_;
  RecordingSettings recording_;
  RealtimeBench bench_;
  BenchPump pump_;
  CommandHandler handler_;
  std::mutex command_mutex_;
  std::atomic<std::uint32_t> next_id_{0};
  plant::SchedulingOutcome scheduling_{};
  std::string last_folder_;
  double wall_s_ = 0.0;
  std::atomic<std::int64_t> started_ns_{0};
};

}  // namespace hilbench::server
