#pragma once
// A RealtimeBench on the in-process bus, ticked by hand (no real-time thread, no clock), with
// an optional flight controller node (hexa-fc's FlightControllerNode) on the same bus. After each
// tick the frames the bench sent reach the flight controller, which polls and, on controller
// ticks, steps and sends its RawCommands; those reach the bench before its next tick, as they
// would over a real bus one tick late. The output queues are drained after every tick as the
// pump would (keeping the last telemetry sample and the command outcomes), so none fills up.
// Nothing here allocates after construction: the no-allocation test uses it too.
#include <algorithm>
#include <array>
#include <boost/asio/io_context.hpp>
#include <cmath>
#include <cstdint>
#include <memory>

#include "hilbench/can/transport/inproc_transport.hpp"
#include "hilbench/controller/flight_control_stack.hpp"
#include "hilbench/fc_node/flight_controller_node.hpp"
#include "hilbench/server/lockstep_run.hpp"
#include "hilbench/server/realtime_bench.hpp"
#include "hilbench/server/vehicle_bus_side.hpp"

namespace hilbench::server::testing {

class InprocBench {
 public:
  static constexpr std::size_t kMaxOutcomes = 256;

  InprocBench(const BenchConfig& config, const RealtimeBenchOptions& options, bool with_fc)
      : config_(config),
        bus_(4096),
        vehicle_link_(bus_.attach("inproc:vehicle")),
        period_ns_(std::llround(1e9 / config.physics_rate_hz)),
        controller_divider_(static_cast<std::uint64_t>(
            std::llround(config.physics_rate_hz / config.attitude.rate_hz))) {
    bench_ = std::make_unique<RealtimeBench>(config, io_, *vehicle_link_, options);
    if (with_fc) {
      fc_link_ = bus_.attach("inproc:fc");
      stack_ = std::make_unique<controller::FlightControlStack>(flight_control_config(config));
      fc_ = std::make_unique<fc_node::FlightControllerNode>(flight_controller_node_config(config),
                                                            *stack_, *fc_link_, config.can.fd);
      const std::vector<can::CanFilter> filters = fc_->acceptance_filters();
      fc_link_->set_filters(filters);
      fc_link_->start([this](const can::CanFrame& f) { fc_->accept(f, f.timestamp_ns); });
    }
    bench_->start();
  }

  RealtimeBench& bench() { return *bench_; }
  const fc_node::FlightControllerNode* fc() const { return fc_.get(); }
  /// false: the flight controller neither polls nor steps (it hangs: sends nothing, its
  /// received frames wait in its node); true again: it goes on.
  void set_fc_running(bool running) { fc_running_ = running; }
  can::InProcessBus& bus() { return bus_; }
  /// The harness's own clock (never reset, as a flight controller's wall clock).
  std::int64_t now_ns() const { return static_cast<std::int64_t>(n_) * period_ns_; }
  std::uint64_t ticks_per_second() const {
    return static_cast<std::uint64_t>(std::llround(config_.physics_rate_hz));
  }
  /// Ticks enough for the pilot to send a few RC frames.
  std::uint64_t rc_periods(int n) const {
    return static_cast<std::uint64_t>(n) *
           static_cast<std::uint64_t>(std::ceil(config_.physics_rate_hz / config_.can.rc_rate_hz));
  }

  void tick() {
    plant::TickTiming t;
    t.tick = n_;
    t.deadline_ns = now_ns();
    t.woke_ns = t.deadline_ns + 1000;
    t.late_ns = 1000;
    bench_->tick(t);
    ++n_;
    bus_.set_time_ns(now_ns());
    bus_.deliver_pending();
    if (fc_ && fc_running_) {
      fc_->poll(now_ns());
      if (n_ % controller_divider_ == 0) fc_->step(now_ns());
      bus_.deliver_pending();
    }
    drain();
  }
  void ticks(std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) tick();
  }

  /// The last telemetry sample (valid once have_telemetry()).
  const TelemetrySample& telemetry() const { return telemetry_; }
  bool have_telemetry() const { return telemetry_count_ > 0; }
  std::uint64_t telemetry_count() const { return telemetry_count_; }
  std::uint64_t events() const { return events_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t timings() const { return timings_; }
  /// Closed loops the bench matched (TimingMark kClosedLoop), and their latency range.
  std::uint64_t closed_loops() const { return closed_loops_; }
  std::int64_t closed_loop_min_ns() const { return closed_loop_min_ns_; }
  std::int64_t closed_loop_max_ns() const { return closed_loop_max_ns_; }
  const BenchEvent& last_event() const { return last_event_; }
  /// The first kMaxEvents events, in order.
  static constexpr std::size_t kMaxEvents = 256;
  std::size_t event_count() const { return event_log_count_; }
  const BenchEvent& event(std::size_t i) const { return event_log_[i]; }
  std::size_t outcome_count() const { return outcome_count_; }
  const CommandOutcome& outcome(std::size_t i) const { return outcomes_[i]; }
  /// The outcome of command id, nullptr when none came back.
  const CommandOutcome* outcome_of(std::uint32_t id) const {
    for (std::size_t i = 0; i < outcome_count_; ++i) {
      if (outcomes_[i].id == id) return &outcomes_[i];
    }
    return nullptr;
  }

 private:
  void drain() {
    TelemetrySample s;
    while (bench_->telemetry().try_pop(s)) {
      telemetry_ = s;
      ++telemetry_count_;
    }
    TickTimingSample t;
    while (bench_->timing().try_pop(t)) ++timings_;
    TimingMark m;
    while (bench_->marks().try_pop(m)) {
      if (m.kind != TimingMarkKind::kClosedLoop) continue;
      ++closed_loops_;
      closed_loop_min_ns_ =
          closed_loops_ == 1 ? m.value_ns : std::min(closed_loop_min_ns_, m.value_ns);
      closed_loop_max_ns_ = std::max(closed_loop_max_ns_, m.value_ns);
    }
    FrameRecord f;
    while (bench_->frames().try_pop(f)) ++frames_;
    BenchEvent e;
    while (bench_->events().try_pop(e)) {
      last_event_ = e;
      ++events_;
      if (event_log_count_ < kMaxEvents) event_log_[event_log_count_++] = e;
    }
    CommandOutcome o;
    while (bench_->outcomes().try_pop(o)) {
      if (outcome_count_ < kMaxOutcomes) outcomes_[outcome_count_++] = o;
    }
  }

  const BenchConfig& config_;
  boost::asio::io_context io_;
  can::InProcessBus bus_;
  std::unique_ptr<can::InProcessTransport> vehicle_link_;
  std::unique_ptr<can::InProcessTransport> fc_link_;
  std::unique_ptr<controller::FlightControlStack> stack_;
  std::unique_ptr<fc_node::FlightControllerNode> fc_;
  std::unique_ptr<RealtimeBench> bench_;
  std::int64_t period_ns_;
  std::uint64_t controller_divider_;
  std::uint64_t n_ = 0;
  bool fc_running_ = true;
  TelemetrySample telemetry_{};
  std::uint64_t telemetry_count_ = 0;
  std::uint64_t events_ = 0, frames_ = 0, timings_ = 0;
  std::uint64_t closed_loops_ = 0;
  std::int64_t closed_loop_min_ns_ = 0, closed_loop_max_ns_ = 0;
  BenchEvent last_event_{};
  std::array<BenchEvent, kMaxEvents> event_log_{};
  std::size_t event_log_count_ = 0;
  std::array<CommandOutcome, kMaxOutcomes> outcomes_{};
  std::size_t outcome_count_ = 0;
};

}  // namespace hilbench::server::testing
