#pragma once
// The campaign runner's connection to the benches of one DDS domain: the only way the runner
// reaches a bench. It hears every bench's hilbench/bench_status (the benches announce
// themselves there, once a second), sends hilbench/command and waits for the matching
// hilbench/command_ack, and captures one bench's telemetry for a run (vehicle_state,
// rc_reference, controller_state, esc_status, timing_statistics, event) for each bench a run is
// on (several at once: one capture per bench), each sample with its bench-time stamp. Threads: Fast
// DDS calls the readers on its own threads; every public member may be called from any thread.
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hilbench/dds/security.hpp"
#include "hilbench/server/campaign/run_telemetry.hpp"

namespace hilbench::server::campaign {

struct BenchClientOptions {
  int domain_id = 0;
  std::string profiles_file;
  std::string participant_profile = "hilbench_loopback";
  std::string sender = "hilbench-campaign";        ///< names the runner in commands and acks
  dds::DdsParticipantOptions participant_options;  ///< DDS Security (dds_security_config.hpp)
};

/// A bench as its latest bench_status says.
struct BenchAnnouncement {
  std::string bench_id;
  int state = 0;  ///< hilbench::BenchState
  std::string bus;
  bool armed = false;
  bool flight_controller_seen = false;
  bool lockstep = false;  ///< hilbench serve --lockstep: bench time moves by ADVANCE only
  double sim_time_s = 0.0;
  std::uint64_t heartbeat_seq = 0;
  double heard_ago_s = 0.0;  ///< wall seconds since it was last heard
};

struct CommandAnswer {
  bool answered = false;  ///< false: no ack within the timeout
  bool accepted = false;
  int result = -1;            ///< hilbench::CommandResult
  double bench_time_s = 0.0;  ///< the ack's stamp
  std::string message;
};

class BenchClient {
 public:
  /// Throws std::runtime_error when the participant cannot be made (names file and profile).
  explicit BenchClient(const BenchClientOptions& options);
  ~BenchClient();
  BenchClient(const BenchClient&) = delete;
  BenchClient& operator=(const BenchClient&) = delete;

  /// Benches heard within the last max_age_s, by id.
  std::vector<BenchAnnouncement> benches(double max_age_s = 3.0) const;
  std::optional<BenchAnnouncement> bench(const std::string& bench_id) const;
  /// Waits until a bench (any when bench_id is empty) has been heard, up to timeout_s.
  std::optional<BenchAnnouncement> wait_for_bench(const std::string& bench_id,
                                                  double timeout_s) const;

  /// Sends one command and waits for its ack. kind is hilbench::CommandKind.
  CommandAnswer command(const std::string& bench_id, int kind, const std::string& name = {},
                        const std::array<double, 6>& values = {}, const std::string& text = {},
                        double timeout_s = 5.0);

  /// Starts collecting bench_id's telemetry (anything collected of it before is dropped).
  void start_capture(const std::string& bench_id);
  /// Stops collecting bench_id's telemetry and frees it.
  void stop_capture(const std::string& bench_id);
  /// The telemetry of bench_id collected since start_capture, joined by bench time
  /// (run_telemetry.hpp; reference_breaks_s: the bench times the reference program changed, see
  /// reference_at); capture goes on.
  RunTelemetry capture(const std::string& bench_id,
                       const std::vector<double>& reference_breaks_s = {}) const;
  /// The physics loop's timing windows of bench_id's capture so far, in arrival order (a
  /// cheap part of capture(): the runner waits on it for the window that covers a run's end).
  std::vector<RealtimeWindow> realtime_windows(const std::string& bench_id) const;
  /// Bench time of the first event of bench_id with this code (and, when not empty, a message
  /// starting with message_prefix) at or after from_s; nullopt if none.
  std::optional<double> event_time(const std::string& bench_id, const std::string& code,
                                   const std::string& message_prefix, double from_s) const;
  /// vehicle_state samples of bench_id captured since start_capture.
  std::uint64_t vehicle_samples(const std::string& bench_id) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hilbench::server::campaign
