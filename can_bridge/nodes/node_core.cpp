#include "hilbench/can/nodes/node_core.hpp"

#include <stdexcept>

#include "hilbench/can/nodes/periodic.hpp"
#include "hilbench/dsdl/uavcan/protocol/GetNodeInfo.hpp"
#include "hilbench/dsdl/uavcan/protocol/NodeStatus.hpp"

namespace hilbench::can {
namespace {

using dsdl::uavcan::protocol::GetNodeInfo;
using dsdl::uavcan::protocol::NodeStatus;

constexpr double kNodeStatusRateHz = 1.0;  // spec: at least once per second

// FNV-1a, 64 bit, two differently seeded passes: a stable 128-bit ID from text.
std::uint64_t fnv1a(std::string_view text, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ULL ^ seed;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

std::uint64_t lost_or_damaged(const NodeCore& core) {
  const RxCounters& rx = core.reassembly_counters();
  const NodeCounters& n = core.counters();
  return rx.crc_mismatch + rx.wrong_toggle + rx.unexpected_transfer_id + rx.missed_start +
         rx.truncated_frame + rx.payload_too_long + rx.sessions_exhausted + rx.duplicate_transfer +
         n.rx_decode_errors + n.tx_rejected + n.tx_encode_errors;
}

std::array<std::uint8_t, 16> derive_unique_id(std::string_view instance, std::string_view name,
                                              std::uint8_t node_id) {
  std::string text(instance);
  text += '/';
  text += name;
  text += '/';
  text += std::to_string(node_id);
  const std::uint64_t a = fnv1a(text, 0);
  const std::uint64_t b = fnv1a(text, 0x9E3779B97F4A7C15ULL);
  std::array<std::uint8_t, 16> id{};
  for (int i = 0; i < 8; ++i) {
    id[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(a >> (8 * i));
    id[static_cast<std::size_t>(8 + i)] = static_cast<std::uint8_t>(b >> (8 * i));
  }
  return id;
}

NodeCore::NodeCore(NodeIdentity identity, Transport& transport, bool can_fd,
                   std::span<const Subscription> subscriptions)
    : identity_(std::move(identity)),
      transport_(transport),
      can_fd_(can_fd),
      reassembler_(SignatureLookup(
                       [](const void* self, TransferKind kind, std::uint16_t dtid) {
                         return static_cast<const NodeCore*>(self)->signature_of(kind, dtid);
                       },
                       this),
                   ReassemblerConfig{kSessions, kMaxTransferPayload + kMaxCanFdPadding,
                                     identity_.node_id, false, kTransferIdTimeoutNs}),
      transfer_ids_(32) {
  if (identity_.node_id < 1 || identity_.node_id > kMaxNodeId) {
    throw std::invalid_argument("node '" + identity_.name + "': node ID " +
                                std::to_string(identity_.node_id) + " outside 1..127");
  }
  if (subscriptions.size() > kMaxSubscriptions) {
    throw std::invalid_argument("node '" + identity_.name + "': too many subscriptions");
  }
  for (const Subscription& s : subscriptions) subscriptions_[subscription_count_++] = s;
}

std::optional<std::uint64_t> NodeCore::signature_of(TransferKind kind,
                                                    std::uint16_t data_type_id) const {
  if (kind != TransferKind::kMessage && data_type_id == GetNodeInfo::kDefaultDataTypeId) {
    return GetNodeInfo::kSignature;  // served by every node, and its responses to our requests
  }
  for (std::size_t i = 0; i < subscription_count_; ++i) {
    const Subscription& s = subscriptions_[i];
    if (s.kind == kind && s.data_type_id == data_type_id) return s.signature;
  }
  return std::nullopt;
}

const ReceivedTransfer* NodeCore::accept(const CanFrame& frame, std::int64_t now_ns) {
  // Sessions time out on the node's own clock, whatever clock the transport stamps frames with.
  CanFrame stamped = frame;
  stamped.timestamp_ns = now_ns;
  std::optional<ReceivedTransfer> t = reassembler_.accept(stamped);
  if (!t) return nullptr;
  if (t->header.kind == TransferKind::kServiceRequest &&
      t->header.data_type_id == GetNodeInfo::kDefaultDataTypeId) {
    answer_node_info(*t, now_ns);
    return nullptr;
  }
  ++counters_.rx_transfers;
  last_ = *t;
  return &last_;
}

void NodeCore::answer_node_info(const ReceivedTransfer& request, std::int64_t now_ns) {
  ++counters_.node_info_requests;
  GetNodeInfo::Response r;
  r.status.uptime_sec = uptime_s(now_ns);
  r.status.health = static_cast<std::uint8_t>(health_);
  r.status.mode = static_cast<std::uint8_t>(mode_);
  r.status.sub_mode = 0;
  r.status.vendor_specific_status_code = vendor_status_;
  r.software_version.major = identity_.software_major;
  r.software_version.minor = identity_.software_minor;
  r.software_version.optional_field_flags = 0;
  r.hardware_version.major = identity_.hardware_major;
  r.hardware_version.minor = identity_.hardware_minor;
  r.hardware_version.unique_id = identity_.unique_id;
  for (char c : identity_.name) {
    if (r.name.size() == r.name.capacity()) break;
    r.name.push_back(static_cast<std::uint8_t>(c));
  }
  std::array<std::uint8_t, GetNodeInfo::Response::kMaxBytes + 1> payload{};
  const std::size_t n = encode(r, std::span<std::uint8_t>(payload), !can_fd_);
  send_transfer(TransferKind::kServiceResponse, GetNodeInfo::kDefaultDataTypeId,
                GetNodeInfo::kSignature, request.header.priority, request.header.source_node_id,
                std::span<const std::uint8_t>(payload.data(), n), now_ns,
                request.header.transfer_id);
}

bool NodeCore::send_transfer(TransferKind kind, std::uint16_t data_type_id, std::uint64_t signature,
                             std::uint8_t priority_level, std::uint8_t destination,
                             std::span<const std::uint8_t> payload, std::int64_t now_ns,
                             int response_transfer_id) {
  TransferHeader header;
  header.kind = kind;
  header.data_type_id = data_type_id;
  header.priority = priority_level;
  header.source_node_id = identity_.node_id;
  header.destination_node_id = destination;
  if (response_transfer_id >= 0) {
    header.transfer_id = static_cast<std::uint8_t>(response_transfer_id);
  } else if (transfer_ids_.assign(header, now_ns) != TransferError::kOk) {
    ++counters_.tx_encode_errors;
    return false;
  }
  last_transfer_id_ = header.transfer_id;
  std::array<CanFrame, kMaxTransferFrames>& frames = tx_frames_;
  TransferError error = TransferError::kOk;
  const std::size_t n =
      make_transfer_frames(header, signature, payload, can_fd_, std::span<CanFrame>(frames), error);
  if (error != TransferError::kOk) {
    ++counters_.tx_encode_errors;
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    frames[i].timestamp_ns = now_ns;
    if (!transport_.send(frames[i])) {
      // The rest of a multi-frame transfer would only be dropped by every receiver: abort it.
      ++counters_.tx_rejected;
      return false;
    }
    ++counters_.tx_frames;
  }
  ++counters_.tx_transfers;
  return true;
}

void NodeCore::poll(std::int64_t now_ns) {
  if (!started_) {
    started_ = true;
    start_ns_ = now_ns;
  }
  // A regular NodeStatus right behind one published on change waits for the DSDL's minimum
  // period (it is already late then: next_status_ns_ <= now_ns keeps it due).
  if (status_sent_ && now_ns >= last_status_ns_ && now_ns - last_status_ns_ < kMinStatusPeriodNs &&
      now_ns >= next_status_ns_) {
    return;
  }
  if (!due(now_ns, next_status_ns_, kNodeStatusRateHz)) return;
  publish_status(now_ns);
}

bool NodeCore::publish_status_now(std::int64_t now_ns) {
  if (status_sent_ && now_ns >= last_status_ns_ && now_ns - last_status_ns_ < kMinStatusPeriodNs) {
    return false;
  }
  return publish_status(now_ns);
}

bool NodeCore::publish_status(std::int64_t now_ns) {
  NodeStatus status;
  status.uptime_sec = uptime_s(now_ns);
  status.health = static_cast<std::uint8_t>(health_);
  status.mode = static_cast<std::uint8_t>(mode_);
  status.sub_mode = 0;
  status.vendor_specific_status_code = vendor_status_;
  // Counted as sent even when the transport refused it: the next try is a period away either way.
  status_sent_ = true;
  last_status_ns_ = now_ns;
  return publish(status, identity_.node_status_priority, now_ns);
}

bool NodeCore::request_node_info(std::uint8_t destination, std::int64_t now_ns) {
  return send_transfer(TransferKind::kServiceRequest, GetNodeInfo::kDefaultDataTypeId,
                       GetNodeInfo::kSignature, priority::kService, destination, {}, now_ns, -1);
}

void NodeCore::set_status(NodeHealth health, NodeMode mode, std::uint16_t vendor_status) {
  health_ = health;
  mode_ = mode;
  vendor_status_ = vendor_status;
}

std::uint32_t NodeCore::uptime_s(std::int64_t now_ns) const {
  if (!started_ || now_ns < start_ns_) return 0;
  return static_cast<std::uint32_t>((now_ns - start_ns_) / 1'000'000'000);
}

}  // namespace hilbench::can
