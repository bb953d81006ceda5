#pragma once
// What every emulated DroneCAN node (and the flight controller's node) has in common: its node
// ID and identity, transfer-ID counters, a reassembler for the transfers it subscribes to,
// NodeStatus once per second, and the GetNodeInfo service answered with its own unique ID.
//
// Reactive and clock-agnostic: the owner feeds received frames to accept() and calls poll()
// with the current time (simulated time in lockstep, CLOCK_MONOTONIC in real time); nothing
// here sleeps, locks or allocates after construction. Frames go out through a Transport, whose
// send() never blocks.
//
// Memory: the reassembler's sessions (kSessions x kMaxTransferBytes) plus the subscription table;
// accept() and publish() cost O(frame bytes + sessions) and O(payload bytes).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "hilbench/can/can_frame.hpp"
#include "hilbench/can/codec/types.hpp"
#include "hilbench/can/transfer/reassembler.hpp"
#include "hilbench/can/transfer/transfer_id_counters.hpp"
#include "hilbench/can/transfer/transmit.hpp"
#include "hilbench/can/transport.hpp"

namespace hilbench::can {

/// DroneCAN transfer priorities (0 = highest), as ArduPilot and AP_Periph use them.
namespace priority {
inline constexpr std::uint8_t kHigh = 8;        ///< RawIMU (AP_Periph)
inline constexpr std::uint8_t kEscCommand = 7;  ///< RawCommand (ArduPilot: HIGH - 1)
inline constexpr std::uint8_t kBenchClock = 6;  ///< hilbench.debug.BenchClock, ahead of a tick
inline constexpr std::uint8_t kLatencyTag = 9;  ///< hilbench.debug.LatencyTag, after RawCommand
inline constexpr std::uint8_t kMedium = 16;     ///< sensors without a stated priority
inline constexpr std::uint8_t kLow = 24;        ///< ESC telemetry, peripheral NodeStatus
inline constexpr std::uint8_t kLowest = 31;     ///< flight controller NodeStatus
inline constexpr std::uint8_t kService = 30;    ///< GetNodeInfo (as in the vectors)
/// hilbench.debug.AttitudeEstimate, after RawCommand and LatencyTag
inline constexpr std::uint8_t kAttitudeEstimate = 10;
}  // namespace priority

enum class NodeHealth : std::uint8_t { kOk = 0, kWarning = 1, kError = 2, kCritical = 3 };
enum class NodeMode : std::uint8_t { kOperational = 0, kInitialization = 1, kMaintenance = 2 };

struct NodeIdentity {
  std::uint8_t node_id = 0;  ///< 1 .. 127
  std::string name;          ///< GetNodeInfo name, lowercase, e.g. "org.hilbench.esc"
  std::array<std::uint8_t, 16> unique_id{};
  std::uint8_t software_major = 0;
  std::uint8_t software_minor = 1;
  std::uint8_t hardware_major = 1;
  std::uint8_t hardware_minor = 0;
  std::uint8_t node_status_priority = priority::kLow;
};

/// A unique ID that differs for every (bench instance, node name, node ID): a 128-bit hash, so
/// that a flight controller that checks unique IDs (ArduPilot does) sees distinct nodes.
std::array<std::uint8_t, 16> derive_unique_id(std::string_view instance, std::string_view name,
                                              std::uint8_t node_id);

/// One data type a node consumes.
struct Subscription {
  TransferKind kind = TransferKind::kMessage;
  std::uint16_t data_type_id = 0;
  std::uint64_t signature = 0;
};

struct NodeCounters {
  std::uint64_t tx_transfers = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_rejected = 0;  ///< transfers aborted: the transport refused a frame
  std::uint64_t tx_encode_errors = 0;
  std::uint64_t rx_transfers = 0;
  std::uint64_t rx_decode_errors = 0;  ///< complete transfers whose payload did not decode
  std::uint64_t node_info_requests = 0;
};

/// Decodes a received transfer as T. CAN FD transfers end in the DLC's zero padding and have no
/// tail array optimization, so there trailing bytes are expected; on classic CAN they are not.
template <typename T>
bool decode_transfer(const ReceivedTransfer& transfer, T& out) {
  const codec::DecodeStatus status = decode(transfer.payload, out, !transfer.can_fd);
  return status == codec::DecodeStatus::kOk ||
         (transfer.can_fd && status == codec::DecodeStatus::kTrailingBytes);
}

class NodeCore {
 public:
  static constexpr std::size_t kSessions = 32;

  /// Throws std::invalid_argument for a node ID outside 1..127 or too many subscriptions.
  NodeCore(NodeIdentity identity, Transport& transport, bool can_fd,
           std::span<const Subscription> subscriptions);
  NodeCore(const NodeCore&) = delete;
  NodeCore& operator=(const NodeCore&) = delete;

  /// Feeds one received frame. Returns the completed transfer when it is one this node
  /// subscribes to, or a GetNodeInfo response to a request of this node (valid until the next
  /// call); GetNodeInfo requests addressed to this node are answered here and not returned.
  const ReceivedTransfer* accept(const CanFrame& frame, std::int64_t now_ns);

  /// NodeStatus when a second has passed since the last one (the first at the first call).
  /// A regular one due less than kMinStatusPeriodNs after publish_status_now() waits until
  /// that much time has passed (the schedule itself is kept).
  void poll(std::int64_t now_ns);
  /// NodeStatus now, outside the 1 Hz schedule: for a node that announces a change of its
  /// health, mode or vendor status at once. The DSDL (uavcan.protocol.NodeStatus,
  /// MIN_BROADCASTING_PERIOD_MS = 2) allows at most one every 2 ms: false, and nothing sent,
  /// when the last one went out less than that ago (the caller tries again later). Nodes that
  /// never call it keep the plain 1 Hz schedule.
  bool publish_status_now(std::int64_t now_ns);
  /// Sends a service response of a generated DSDL type T to the request it answers (same
  /// transfer ID and priority, back to its source). False if the frame was refused.
  template <typename T>
  bool respond(const ReceivedTransfer& request, const T& response, std::int64_t now_ns) {
    std::array<std::uint8_t, T::kMaxBytes + 1> payload{};
    const std::size_t n = encode(response, std::span<std::uint8_t>(payload), !can_fd_);
    return send_transfer(TransferKind::kServiceResponse, request.header.data_type_id, T::kSignature,
                         request.header.priority, request.header.source_node_id,
                         std::span<const std::uint8_t>(payload.data(), n), now_ns,
                         request.header.transfer_id);
  }
  /// Sends a service request of a generated DSDL type T (T = the service's Request, S = the
  /// service for its ID and signature) to destination. False if the frame was refused.
  template <typename S, typename T>
  bool request(std::uint8_t destination, const T& request_value, std::uint8_t priority_level,
               std::int64_t now_ns) {
    std::array<std::uint8_t, T::kMaxBytes + 1> payload{};
    const std::size_t n = encode(request_value, std::span<std::uint8_t>(payload), !can_fd_);
    return send_transfer(TransferKind::kServiceRequest, S::kDefaultDataTypeId, S::kSignature,
                         priority_level, destination,
                         std::span<const std::uint8_t>(payload.data(), n), now_ns, -1);
  }
  /// DSDL uavcan.protocol.NodeStatus MIN_BROADCASTING_PERIOD_MS.
  static constexpr std::int64_t kMinStatusPeriodNs = 2'000'000;

  /// Encodes and sends a message of a generated DSDL type T with its default data type ID.
  template <typename T>
  bool publish(const T& message, std::uint8_t priority_level, std::int64_t now_ns) {
    std::array<std::uint8_t, T::kMaxBytes + 1> payload{};
    const std::size_t n = encode(message, std::span<std::uint8_t>(payload), !can_fd_);
    return send_transfer(TransferKind::kMessage, T::kDefaultDataTypeId, T::kSignature,
                         priority_level, 0, std::span<const std::uint8_t>(payload.data(), n),
                         now_ns, -1);
  }

  /// Sends an (empty) GetNodeInfo request to destination; the response comes back from
  /// accept() as a kServiceResponse transfer of data type 1. False if the frame was refused.
  bool request_node_info(std::uint8_t destination, std::int64_t now_ns);

  void set_status(NodeHealth health, NodeMode mode, std::uint16_t vendor_status = 0);
  std::uint8_t node_id() const { return identity_.node_id; }
  const NodeIdentity& identity() const { return identity_; }
  const NodeCounters& counters() const { return counters_; }
  /// Transfer ID of the last transfer publish() or a request sent (0 before the first).
  std::uint8_t last_transfer_id() const { return last_transfer_id_; }
  const RxCounters& reassembly_counters() const { return reassembler_.counters(); }
  void count_decode_error() { ++counters_.rx_decode_errors; }
  /// Uptime counts from now_ns again, as after a reboot (DSDL NodeStatus: "other nodes may
  /// detect that a remote node has restarted when this value goes backwards").
  void restart_uptime(std::int64_t now_ns) {
    started_ = true;
    start_ns_ = now_ns;
  }
  /// Uptime as NodeStatus reports it (whole seconds since the first poll).
  std::uint32_t uptime_s(std::int64_t now_ns) const;

 private:
  static constexpr std::size_t kMaxSubscriptions = 16;

  bool send_transfer(TransferKind kind, std::uint16_t data_type_id, std::uint64_t signature,
                     std::uint8_t priority_level, std::uint8_t destination,
                     std::span<const std::uint8_t> payload, std::int64_t now_ns,
                     int response_transfer_id);
  void answer_node_info(const ReceivedTransfer& request, std::int64_t now_ns);
  bool publish_status(std::int64_t now_ns);
  std::optional<std::uint64_t> signature_of(TransferKind kind, std::uint16_t data_type_id) const;

  NodeIdentity identity_;
  Transport& transport_;
  bool can_fd_;
  std::array<Subscription, kMaxSubscriptions> subscriptions_{};
  std::size_t subscription_count_ = 0;
  TransferReassembler reassembler_;
  TransferIdCounters transfer_ids_;
  NodeCounters counters_{};
  NodeHealth health_ = NodeHealth::kOk;
  NodeMode mode_ = NodeMode::kOperational;
  std::uint16_t vendor_status_ = 0;
  std::uint8_t last_transfer_id_ = 0;
  bool started_ = false;
  std::int64_t start_ns_ = 0;
  std::int64_t next_status_ns_ = 0;
  bool status_sent_ = false;
  std::int64_t last_status_ns_ = 0;  ///< when the last NodeStatus went out (status_sent_)
  ReceivedTransfer last_{};
  /// Frames of the transfer being sent: a member, so that a send does not clear 6.5 kB of stack.
  std::array<CanFrame, kMaxTransferFrames> tx_frames_{};
};

/// Frames and transfers a node lost or could not take: reassembly drops that mean data was lost
/// or damaged (CRC, toggle, transfer ID, missed start, truncated, too long, no session free,
/// duplicates), transfers that did not decode, and transmissions refused or not encodable.
std::uint64_t lost_or_damaged(const NodeCore& core);

}  // namespace hilbench::can
