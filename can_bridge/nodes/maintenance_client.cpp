#include "hilbench/can/nodes/maintenance_client.hpp"

#include "hilbench/can/nodes/acceptance_filters.hpp"
#include "hilbench/dsdl/hilbench/debug/BenchClock.hpp"
#include "hilbench/dsdl/hilbench/debug/InjectOverrun.hpp"
#include "hilbench/dsdl/uavcan/protocol/RestartNode.hpp"

namespace hilbench::can {
namespace {

using dsdl::hilbench::debug::BenchClock;
using dsdl::hilbench::debug::InjectOverrun;
using dsdl::uavcan::protocol::RestartNode;

constexpr Subscription kSubscriptions[] = {
    {TransferKind::kServiceResponse, RestartNode::kDefaultDataTypeId, RestartNode::kSignature},
};

NodeIdentity maintenance_identity(std::uint8_t node_id) {
  NodeIdentity id;
  id.node_id = node_id;
  id.name = "org.hilbench.bench.maintenance";
  return id;
}

}  // namespace

MaintenanceClient::MaintenanceClient(std::uint8_t node_id, Transport& transport, bool can_fd)
    : core_(maintenance_identity(node_id), transport, can_fd, kSubscriptions) {}

bool MaintenanceClient::request_restart(std::uint8_t destination, std::int64_t now_ns) {
  RestartNode::Request request;
  request.magic_number = RestartNode::Request::MAGIC_NUMBER;
  ++counters_.restart_requests;
  return core_.request<RestartNode>(destination, request, priority::kService, now_ns);
}

bool MaintenanceClient::send_overrun(std::uint16_t stall_ms, std::int64_t now_ns) {
  InjectOverrun msg;
  msg.stall_ms = stall_ms;
  ++counters_.overrun_messages;
  // The priority of the flight controller's own commands: the stall should not wait behind the
  // traffic it is meant to disturb.
  return core_.publish(msg, priority::kEscCommand, now_ns);
}

bool MaintenanceClient::send_bench_clock(std::uint64_t bench_time_usec, std::int64_t now_ns) {
  BenchClock msg;
  msg.bench_time_usec = bench_time_usec;
  ++counters_.clock_messages;
  // Ahead of the tick's sensor frames: the flight controller's clock must be at the tick's time
  // when its IMU sample arrives.
  return core_.publish(msg, priority::kBenchClock, now_ns);
}

bool MaintenanceClient::accept(const CanFrame& frame, std::int64_t now_ns,
                               RestartResponse* response) {
  const ReceivedTransfer* t = core_.accept(frame, now_ns);
  if (t == nullptr || t->header.kind != TransferKind::kServiceResponse ||
      t->header.data_type_id != RestartNode::kDefaultDataTypeId) {
    return false;
  }
  RestartNode::Response r;
  if (!decode_transfer(*t, r)) {
    core_.count_decode_error();
    return false;
  }
  ++counters_.restart_responses;
  if (response != nullptr) *response = {t->header.source_node_id, r.ok};
  return true;
}

CanFilter MaintenanceClient::acceptance_filter() const { return service_filter(core_.node_id()); }

}  // namespace hilbench::can
