#pragma once
// Meaningless traffic from one node ID: single-frame hilbench.debug.BusFiller transfers
// (can_bridge/dsdl/hilbench/debug/20302.BusFiller.uavcan; 7 payload bytes and the tail byte, so
// one classic frame each, in CAN FD the same 8 bytes). Two ways to size it, per call of send_due()
// (once per bench tick):
//   rate   rate_hz frames a second at the priority given (a babbling node): frames owed are
//          accumulated with their fraction, so over any n ticks the count is within one frame of
//          rate_hz * elapsed time
//   load   frames of priority 31 (the lowest) until their bus time reaches load_fraction of the
//          elapsed time, each frame's bus time from the bit-timing model
//          (bus_model::frame_duration_ns, the stuffing and bit rates given: those of the bench's
//          bus statistics, so that they show the same load)
// A frame the transport refuses ends the tick's burst (counted); what is owed is then dropped,
// not sent later in a burst. Nothing here allocates, locks or sleeps after construction.
#include <cstdint>

#include "hilbench/can/bus_model/bit_timing.hpp"
#include "hilbench/can/transport.hpp"

namespace hilbench::can {

struct FillerCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_refused = 0;
  std::int64_t bus_time_ns = 0;  ///< bus time of the frames sent (load mode's sizing)
};

class FillerTraffic {
 public:
  FillerTraffic(std::uint8_t node_id, Transport& transport, bool can_fd);

  /// Rate mode from the next send_due(); rate_hz <= 0 stops.
  void set_rate(double rate_hz, std::uint8_t priority);
  /// Load mode from the next send_due(); load_fraction <= 0 stops.
  void set_load(double load_fraction, const bus_model::BusBitrates& bitrates,
                bus_model::Stuffing stuffing);
  void stop();
  bool active() const { return mode_ != Mode::kOff; }
  /// Sends what is owed for elapsed_ns since the previous call (one tick). Returns frames sent.
  std::uint32_t send_due(std::int64_t now_ns, std::int64_t elapsed_ns);

  std::uint8_t node_id() const { return node_id_; }
  const FillerCounters& counters() const { return counters_; }
  /// Never more than this many frames in one call (a 20 kHz babbler at a 100 Hz tick is 200).
  static constexpr std::uint32_t kMaxFramesPerCall = 4096;

 private:
  enum class Mode { kOff, kRate, kLoad };
  CanFrame next_frame(std::int64_t now_ns) const;

  std::uint8_t node_id_;
  Transport& transport_;
  bool can_fd_;
  Mode mode_ = Mode::kOff;
  double rate_hz_ = 0.0;
  std::uint8_t priority_ = 31;
  double load_fraction_ = 0.0;
  bus_model::BusBitrates bitrates_{};
  bus_model::Stuffing stuffing_ = bus_model::Stuffing::kExact;
  double owed_frames_ = 0.0;      ///< rate mode: fraction of a frame carried to the next tick
  double owed_bus_ns_ = 0.0;      ///< load mode: bus time not yet filled
  std::uint64_t sequence_ = 0;    ///< BusFiller.sequence of the next frame
  std::uint8_t transfer_id_ = 0;  ///< of the next frame (5 bits)
  FillerCounters counters_{};
};

}  // namespace hilbench::can
