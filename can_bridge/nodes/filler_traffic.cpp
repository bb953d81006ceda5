#include "hilbench/can/nodes/filler_traffic.hpp"

#include <cmath>

#include "hilbench/can/transfer/can_id.hpp"
#include "hilbench/dsdl/hilbench/debug/BusFiller.hpp"

namespace hilbench::can {
namespace {

using dsdl::hilbench::debug::BusFiller;

constexpr std::uint8_t kStartEndOfTransfer = 0xC0;  // single frame; toggle 0
constexpr std::uint64_t kSequenceMask = (std::uint64_t{1} << 56) - 1;

}  // namespace

FillerTraffic::FillerTraffic(std::uint8_t node_id, Transport& transport, bool can_fd)
    : node_id_(node_id), transport_(transport), can_fd_(can_fd) {}

void FillerTraffic::set_rate(double rate_hz, std::uint8_t priority) {
  if (!(rate_hz > 0.0)) {
    stop();
    return;
  }
  if (mode_ != Mode::kRate) owed_frames_ = 0.0;
  mode_ = Mode::kRate;
  rate_hz_ = rate_hz;
  priority_ = priority > kMaxPriority ? kMaxPriority : priority;
}

void FillerTraffic::set_load(double load_fraction, const bus_model::BusBitrates& bitrates,
                             bus_model::Stuffing stuffing) {
  if (!(load_fraction > 0.0)) {
    stop();
    return;
  }
  if (mode_ != Mode::kLoad) owed_bus_ns_ = 0.0;
  mode_ = Mode::kLoad;
  load_fraction_ = load_fraction > 1.0 ? 1.0 : load_fraction;
  priority_ = kMaxPriority;
  bitrates_ = bitrates;
  stuffing_ = stuffing;
}

void FillerTraffic::stop() {
  mode_ = Mode::kOff;
  owed_frames_ = 0.0;
  owed_bus_ns_ = 0.0;
}

CanFrame FillerTraffic::next_frame(std::int64_t now_ns) const {
  TransferHeader h;
  h.kind = TransferKind::kMessage;
  h.data_type_id = BusFiller::kDefaultDataTypeId;
  h.priority = priority_;
  h.source_node_id = node_id_;
  CanFrame f;
  encode_can_id(h, {}, f.id);  // a valid header: cannot fail
  BusFiller msg;
  msg.sequence = sequence_ & kSequenceMask;
  const std::size_t n =
      dsdl::hilbench::debug::encode(msg, std::span<std::uint8_t>(f.data.data(), 7), !can_fd_);
  f.data[n] = static_cast<std::uint8_t>(kStartEndOfTransfer | (transfer_id_ & kMaxTransferId));
  f.length = static_cast<std::uint8_t>(n + 1);
  f.fd = can_fd_;  // 8 bytes: a valid FD length as it is
  f.timestamp_ns = now_ns;
  return f;
}

std::uint32_t FillerTraffic::send_due(std::int64_t now_ns, std::int64_t elapsed_ns) {
  if (mode_ == Mode::kOff || elapsed_ns <= 0) return 0;
  std::uint32_t sent = 0;
  auto send_one = [&](const CanFrame& f) {
    if (!transport_.send(f)) {
      ++counters_.frames_refused;
      return false;
    }
    ++sequence_;
    transfer_id_ = static_cast<std::uint8_t>((transfer_id_ + 1) & kMaxTransferId);
    ++counters_.frames_sent;
    ++sent;
    return true;
  };
  if (mode_ == Mode::kRate) {
    owed_frames_ += rate_hz_ * static_cast<double>(elapsed_ns) * 1e-9;
    while (owed_frames_ >= 1.0 && sent < kMaxFramesPerCall) {
      owed_frames_ -= 1.0;
      if (!send_one(next_frame(now_ns))) {
        owed_frames_ = std::fmod(owed_frames_, 1.0);
        break;
      }
    }
    return sent;
  }
  owed_bus_ns_ += load_fraction_ * static_cast<double>(elapsed_ns);
  while (sent < kMaxFramesPerCall) {
    const CanFrame f = next_frame(now_ns);
    const std::int64_t busy_ns = bus_model::frame_duration_ns(f, stuffing_, bitrates_);
    if (busy_ns <= 0 || owed_bus_ns_ < static_cast<double>(busy_ns)) break;
    if (!send_one(f)) {
      owed_bus_ns_ = 0.0;
      break;
    }
    owed_bus_ns_ -= static_cast<double>(busy_ns);
    counters_.bus_time_ns += busy_ns;
  }
  return sent;
}

}  // namespace hilbench::can
