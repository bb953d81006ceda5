#pragma once
// The CAN frame faults (fault_state.hpp: can_drop, can_delay, can_duplicate, can_corrupt,
// bus_off) as a Transport between the vehicle's nodes and the bench's transport (the FrameTap):
// frames the nodes send and frames they receive pass FaultState::decide() here. Delayed frames
// wait in a ring of kDelayRingFrames slots allocated at construction and go on in
// release_due(), which the real-time bench calls at the start of every tick. Everything runs on
// the real-time thread (send() from the nodes, the receive handler from io_context::poll()); no
// allocation after construction.
#include <cstddef>
#include <cstdint>

#include "hilbench/can/transport.hpp"
#include "hilbench/can/transport/fixed_ring.hpp"
#include "hilbench/server/fault_state.hpp"

namespace hilbench::server {

/// Enough for 1 s of RawIMU at 1 kHz in classic CAN frames (the longest delay the catalogue
/// allows on the busiest type), with room for the rest.
inline constexpr std::size_t kDelayRingFrames = 16384;

struct FaultTransportCounters {
  std::uint64_t dropped = 0;
  std::uint64_t delayed = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t bus_off_refused = 0;  ///< sends refused and receptions lost while bus-off
  std::uint64_t delay_overflow = 0;   ///< frames lost because the delay ring was full

  /// Frames that did not reach the bus when sent (dropped, corrupted, delayed or refused).
  std::uint64_t withheld() const {
    return dropped + corrupted + delayed + bus_off_refused + delay_overflow;
  }
};

class FaultTransport final : public can::Transport {
 public:
  FaultTransport(can::Transport& inner, FaultState& faults);

  const std::string& name() const override { return inner_.name(); }
  bool supports_fd() const override { return inner_.supports_fd(); }
  void start(ReceiveHandler on_frame) override;
  bool send(const can::CanFrame& frame) override;
  void set_filters(std::span<const can::CanFilter> filters) override {
    inner_.set_filters(filters);
  }
  can::TransportStats stats() const override { return inner_.stats(); }
  void close() override { inner_.close(); }

  /// Sends / delivers every delayed frame due at bench time now_ns (FaultState::now_ns()).
  void release_due(std::int64_t now_ns);
  const FaultTransportCounters& counters() const { return counters_; }
  std::size_t delayed_now() const { return ring_.size(); }

 private:
  struct Delayed {
    can::CanFrame frame{};
    std::int64_t due_ns = 0;
    bool transmit = false;
  };
  /// The faults' path for one frame; out() sends or delivers it.
  template <typename Out>
  bool pass(const can::CanFrame& frame, bool transmit, Out out);

  can::Transport& inner_;
  FaultState& faults_;
  ReceiveHandler handler_;
  can::FixedRing<Delayed> ring_;
  FaultTransportCounters counters_{};
};

}  // namespace hilbench::server
