#pragma once
// The bench's maintenance node on the bus, as a DroneCAN GUI tool would be: it asks another node
// to restart (uavcan.protocol.RestartNode, service 5, with the DSDL's magic number) and tells a
// flight controller to stall one loop (hilbench.debug.InjectOverrun, the fault fc_overrun), on a
// lockstep bench broadcasts the bench time (hilbench.debug.BenchClock, once per physics tick), and
// takes the RestartNode responses addressed to it. It sends no NodeStatus (a tool that only
// injects faults needs no presence on the bus) and serves nothing.
//
// Reactive and clock-agnostic like NodeCore: the owner feeds received frames to accept(); nothing
// here allocates, locks or sleeps after construction.
#include <cstdint>

#include "hilbench/can/nodes/node_core.hpp"

namespace hilbench::can {

/// The node ID the DroneCAN GUI tool uses by default (and ArduPilot's docs with it).
inline constexpr std::uint8_t kMaintenanceNodeId = 127;

struct RestartResponse {
  std::uint8_t from_node_id = 0;
  bool ok = false;
};

struct MaintenanceCounters {
  std::uint64_t restart_requests = 0;
  std::uint64_t restart_responses = 0;
  std::uint64_t overrun_messages = 0;
  std::uint64_t clock_messages = 0;
};

class MaintenanceClient {
 public:
  MaintenanceClient(std::uint8_t node_id, Transport& transport, bool can_fd);

  /// RestartNode with the right magic number to destination; false if the frame was refused.
  bool request_restart(std::uint8_t destination, std::int64_t now_ns);
  /// hilbench.debug.InjectOverrun {stall_ms} (a broadcast); false if the frame was refused.
  bool send_overrun(std::uint16_t stall_ms, std::int64_t now_ns);
  /// hilbench.debug.BenchClock {bench_time_usec} (a broadcast); false if the frame was refused.
  bool send_bench_clock(std::uint64_t bench_time_usec, std::int64_t now_ns);
  /// Feeds one received frame; true with *response filled when it completes a RestartNode
  /// response to this node.
  bool accept(const CanFrame& frame, std::int64_t now_ns, RestartResponse* response);
  /// The kernel filter for what accept() needs: service frames addressed to this node.
  CanFilter acceptance_filter() const;
  std::uint8_t node_id() const { return core_.node_id(); }
  const MaintenanceCounters& counters() const { return counters_; }

 private:
  NodeCore core_;
  MaintenanceCounters counters_{};
};

}  // namespace hilbench::can
