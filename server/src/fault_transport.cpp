#include "fault_transport.hpp"

namespace hilbench::server {

FaultTransport::FaultTransport(can::Transport& inner, FaultState& faults)
    : inner_(inner), faults_(faults), ring_(kDelayRingFrames) {}

void FaultTransport::start(ReceiveHandler on_frame) {
  handler_ = std::move(on_frame);
  inner_.start([this](const can::CanFrame& frame) {
    pass(frame, false, [this](const can::CanFrame& f) {
      handler_(f);
      return true;
    });
  });
}

bool FaultTransport::send(const can::CanFrame& frame) {
  return pass(frame, true, [this](const can::CanFrame& f) { return inner_.send(f); });
}

template <typename Out>
bool FaultTransport::pass(const can::CanFrame& frame, bool transmit, Out out) {
  if (faults_.bus_off()) {
    // A bus-off controller takes no part in the bus: the node's send fails (it counts a
    // rejected transfer, as with a real controller) and nothing reaches it.
    ++counters_.bus_off_refused;
    return false;
  }
  const FrameFaultDecision d = faults_.decide(frame);
  if (d.drop) {
    ++counters_.dropped;
    return true;  // lost on the wire: the sender's controller saw it go
  }
  can::CanFrame f = frame;
  if (d.flip_bit >= 0) {
    FaultState::flip_payload_bit(f, d.flip_bit);
    ++counters_.corrupted;
  }
  const int copies = d.duplicate ? 2 : 1;
  if (d.duplicate) ++counters_.duplicated;
  if (d.delay) {
    for (int i = 0; i < copies; ++i) {
      if (!ring_.push({f, faults_.now_ns() + d.delay_ns, transmit})) {
        ++counters_.delay_overflow;
        return true;
      }
    }
    ++counters_.delayed;
    return true;
  }
  bool ok = out(f);
  if (d.duplicate) ok = out(f) && ok;
  return ok;
}

void FaultTransport::release_due(std::int64_t now_ns) {
  while (!ring_.empty() && ring_.front().due_ns <= now_ns) {
    const Delayed d = ring_.front();
    ring_.pop();
    if (faults_.bus_off()) {
      ++counters_.bus_off_refused;
    } else if (d.transmit) {
      inner_.send(d.frame);
    } else if (handler_) {
      handler_(d.frame);
    }
  }
}

}  // namespace hilbench::server
