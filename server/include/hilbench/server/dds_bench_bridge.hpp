#pragma once
// The bench server's DDS front end (hilbench serve): publishes the pump's telemetry on the
// topics of hilbench/dds/topics.hpp and answers hilbench/command with hilbench/command_ack.
//
//   vehicle_state  telemetry.vehicle_state_rate_hz   imu_sample  telemetry.imu_rate_hz
//   esc_status     telemetry.esc_rate_hz             rc_reference  can.rc.rate_hz
//   bus_statistics, timing_statistics  telemetry.statistics_rate_hz
//   bench_status   telemetry.status_rate_hz and on every change (armed, paused, recording,
//                  flight controller seen)
//   event          as they happen
// Publishing runs on the pump thread (BenchObserver callbacks), commands arrive on a Fast DDS
// receive thread; neither is the real-time thread. Commands for another bench_id are ignored
// (that bench answers); every other command gets exactly one CommandAck echoing its sender and
// command_id.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "hilbench/dds/security.hpp"
#include "hilbench/server/bench_server.hpp"

namespace hilbench::server {

class DdsBenchBridge final : public BenchObserver {
 public:
  /// Throws std::runtime_error when the participant cannot be made (names file and profile).
  /// participant_options: DDS Security (dds_security_config.hpp makes them from dds.security).
  DdsBenchBridge(BenchServer& server, const BenchConfig& config, const std::string& profiles_path,
                 const std::string& bus,
                 const dds::DdsParticipantOptions& participant_options = {});
  ~DdsBenchBridge() override;

  void on_telemetry(const TelemetrySample& s) override;
  void on_event(const BenchEvent& e) override;
  void on_outcome(const CommandOutcome& o) override;
  void on_timing(const LoopTimingRow& row) override;
  void on_loop_timing(const std::vector<LoopWindowRow>& rows) override;
  void on_bus(const BusStatisticsSnapshot& s) override;
  /// The final status (BENCH_STOPPED) before the server goes away.
  void publish_stopped();

  std::uint64_t commands_received() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hilbench::server
