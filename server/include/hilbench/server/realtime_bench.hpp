#pragma once
// The vehicle side of the real-time bench, one tick at a time: the plant, its sensors and
// disturbances (VehicleSimulation), the vehicle's DroneCAN nodes (VehicleBusSide) on a transport,
// and the bench's pilot (ReferenceProgram). tick() is the whole real-time path; it runs on the
// real-time thread only (plant::run_periodic calls it), and does not allocate, lock, log or touch
// the disk. Everything else talks to it through bounded lock-free single-producer/single-consumer
// queues (plant::SpscQueue):
//
//   in   commands()   BenchCommand, one producer (the command thread), at most 4 applied per tick
//        (INJECT_FAULT / CLEAR_FAULT: fault_state.hpp, applied from the tick that pops them)
//        install_simulation()  a new model (perturbations/disturbances), built off the real-time
//                     thread; adopted at the next tick boundary, the state kept (Drake style:
//                     the system objects are immutable, the state lives apart)
//   out  telemetry()  TelemetrySample every telemetry.vehicle_state_rate_hz
//        timing()     TickTimingSample every tick
//        marks()      TimingMark: the FC's command arrivals, matched closed loops
//                     (closed_loop_matcher.hpp), receive delays of stamped frames
//        frames()     FrameRecord for every frame sent or received (when tap_frames)
//        events()     BenchEvent: flight controller seen/lost, ESC timeouts, resets, ...
//        outcomes()   CommandOutcome for every command applied
// A full output queue drops the new item and counts it (queue.dropped()); the real-time thread
// never waits for a consumer.
//
// Test stand: until the first RawCommand that spins a motor, and again after a reset, the plant
// state is put back to its start after every step while the sensors keep publishing, so a flight
// controller started after the bench finds the vehicle where the run begins. Pause holds the
// plant the same way at the attitude it had.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>

#include "hilbench/can/transfer/can_id.hpp"
#include "hilbench/can/transport.hpp"
#include "hilbench/plant/lockstep_loop.hpp"
#include "hilbench/plant/realtime/periodic_schedule.hpp"
#include "hilbench/plant/realtime/spsc_queue.hpp"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/bench_messages.hpp"
#include "hilbench/server/closed_loop_matcher.hpp"
#include "hilbench/server/reference_program.hpp"

namespace boost::asio {
class io_context;
}
namespace hilbench::can {
class MaintenanceClient;
class FillerTraffic;
}  // namespace hilbench::can

namespace hilbench::server {

struct VehicleSimulation;
class VehicleBusSide;
class FrameTap;
class FaultState;
class FaultTransport;

struct RealtimeBenchOptions {
  bool tap_frames = true;  ///< copy every frame into frames() (CAN log, bus statistics)
  bool publish = true;     ///< push telemetry and tick timings (false: nobody consumes them)
  std::size_t telemetry_queue = 4096;
  std::size_t timing_queue = 16384;
  std::size_t mark_queue = 32768;
  std::size_t frame_queue = 65536;
  std::size_t event_queue = 256;
  std::size_t command_queue = 64;
};

/// Metrics kept on the real-time thread: true attitude error against the pilot's reference,
/// counted from bench.settle_time_s after the flight controller took over.
struct BenchFlightMetrics {
  double flight_controller_seen_at_s = -1.0;  ///< -1: never (since the last reset)
  std::array<double, 3> max_abs_error_deg{};
  double max_abs_altitude_error_m = 0.0;
  bool diverged = false;  ///< tipped beyond 80 deg, or (hover start) fell to the ground
  std::uint64_t flight_ticks = 0;
};

class RealtimeBench {
 public:
  RealtimeBench(const BenchConfig& config, boost::asio::io_context& io, can::Transport& transport,
                const RealtimeBenchOptions& options = {});
  ~RealtimeBench();
  RealtimeBench(const RealtimeBench&) = delete;
  RealtimeBench& operator=(const RealtimeBench&) = delete;

  /// Starts the transport (receive handler, acceptance filters). Call once, before tick().
  void start();
  /// One physics tick; on the real-time thread.
  void tick(const plant::TickTiming& timing);

  // -- lockstep (realtime.lockstep, serve --lockstep): the bench thread, between ticks. Bench
  // time moves only by ADVANCE; nothing here allocates, locks or logs either.
  bool lockstep() const { return lockstep_; }
  /// True while an ADVANCE has bench time left to run (tick() again); once its target is
  /// reached, answers it (DONE "advanced to t = <s> s", stamped with that time) and is false.
  bool advance_pending();
  /// The bench held between ADVANCEs: adopts a handed-over model, applies the waiting commands
  /// (at most 4, as a tick would) and polls the bus, all at the bench time it is held at; the
  /// plant does not move and no sensor publishes.
  void hold();
  /// After a tick that sent the IMU sample on which the flight controller's loop runs (every
  /// round(sensors.imu.rate_hz / controller.rate_hz)-th sample it received, counted as hexa-fc
  /// counts them; the phase re-learnt from its LatencyTags): polls the bus until the tag that
  /// answers that sample arrives, at most realtime.lockstep_fc_wait_s of wall clock. Not before
  /// the flight controller's first tag, nor after a timeout until it is heard again; a timeout
  /// is counted and emits "lockstep_fc_timeout" (once per burst).
  void wait_for_flight_controller();
  /// Samples the bench waited on (or found answered at once), and the waits that timed out.
  std::uint64_t lockstep_fc_waits() const { return fc_waits_; }
  std::uint64_t lockstep_fc_timeouts() const { return fc_timeouts_; }

  // -- any thread
  bool shutdown_requested() const { return shutdown_.load(std::memory_order_acquire); }
  /// Bench time of the last tick.
  double time_s() const {
    return static_cast<double>(sim_ns_.load(std::memory_order_relaxed)) * 1e-9;
  }

  // -- the command thread (single producer)
  plant::SpscQueue<BenchCommand>& commands() { return commands_; }
  /// Hands over a model built from a changed configuration (same rates and vehicle layout).
  /// False when the previous one has not been adopted yet. Frees models the real-time thread
  /// has retired.
  bool install_simulation(std::unique_ptr<VehicleSimulation> simulation);

  // -- consumers (one each)
  plant::SpscQueue<TelemetrySample>& telemetry() { return telemetry_; }
  plant::SpscQueue<TickTimingSample>& timing() { return timing_; }
  plant::SpscQueue<TimingMark>& marks() { return marks_; }
  plant::SpscQueue<FrameRecord>& frames() { return frames_; }
  plant::SpscQueue<BenchEvent>& events() { return events_; }
  plant::SpscQueue<CommandOutcome>& outcomes() { return outcomes_; }

  const BenchConfig& config() const { return config_; }

  // -- after the real-time thread stopped
  const BenchFlightMetrics& metrics() const { return metrics_; }
  const VehicleBusSide& bus_side() const { return *side_; }
  /// The loop's state (plant, actuators): after the real-time thread stopped, or between ticks.
  const plant::LockstepState& loop_state() const { return state_; }
  const FaultState& faults() const { return *faults_; }
  /// Node IDs of the fault layer's own senders (fault_state.hpp): 127, 126, 125 unless the
  /// configuration gives one of them to a device (then the next lower free one).
  std::uint8_t maintenance_node_id() const;
  std::uint8_t babbling_node_id() const;
  std::uint8_t bus_load_node_id() const;
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t rx_frames() const { return rx_frames_; }
  /// Items the full output queues refused (the consumer fell behind).
  std::uint64_t telemetry_dropped() const { return telemetry_.dropped(); }
  std::uint64_t frames_dropped() const { return frames_.dropped(); }
  std::uint64_t timing_dropped() const { return timing_.dropped(); }
  std::uint64_t events_dropped() const { return events_.dropped(); }
  std::uint64_t marks_dropped() const { return marks_.dropped(); }
  const ClosedLoopCounters& closed_loop_counters() const { return matcher_.counters(); }

 private:
  struct LoopPort;
  void apply(const BenchCommand& command);
  void apply_fault(const BenchCommand& command);
  void apply_advance(const BenchCommand& command);
  /// Lockstep: a LatencyTag of the flight controller answering the sample of imu_usec.
  void on_fc_tag(std::uint64_t imu_usec);
  /// Lockstep: an IMU sample went out (sample_ns its timestamp).
  /// reaches_fc false: a CAN fault withheld a frame of it (no answer to wait for).
  void on_imu_lockstep(std::int64_t sample_ns, bool reaches_fc);
  /// fc_restart / fc_overrun: the request goes out now; false when the transport refused it.
  bool send_fc_fault(const FaultCommand& fault);
  /// babbling_node and bus_load: this tick's frames.
  void run_fault_traffic();
  /// Hands the ESC faults of FaultState to the ESC nodes.
  void sync_esc_faults();
  void adopt_pending_simulation();
  void emit_event(EventSeverity severity, const char* code, const char* message);
  void reply(std::uint32_t id, bool done, const char* message);
  void record_telemetry();
  void watch_escs();
  /// Decodes the flight controller's NodeStatus and ArmingStatus (single-frame transfers) for
  /// the telemetry, and reports changes of its health, failsafe code and arming as events.
  /// h: the frame's decoded CAN ID (extended DroneCAN frames only).
  void watch_flight_controller(const can::CanFrame& frame, const can::TransferHeader& h);
  /// Bench time of the tick being run.
  std::int64_t now_ns() const;
  void push_closed_loop(const ClosedLoopMatch& match);

  const BenchConfig& config_;
  boost::asio::io_context& io_;
  RealtimeBenchOptions options_;
  std::unique_ptr<FrameTap> tap_;  ///< the bench's transport, tapped or not
  std::unique_ptr<FaultState> faults_;
  std::unique_ptr<FaultTransport> fault_link_;  ///< in front of tap_: the transport the nodes use
  // Other nodes than the vehicle's, on tap_ directly (no frame faults, no bus_off):
  std::unique_ptr<can::MaintenanceClient> maintenance_;  ///< fc_restart, fc_overrun
  std::unique_ptr<can::FillerTraffic> babbler_;          ///< babbling_node
  std::unique_ptr<can::FillerTraffic> loader_;           ///< bus_load
  // Models: the initial one is owned here for the bench's life; installed ones are owned
  // through these pointers (pending: handed over, not adopted yet; retired: replaced, to be
  // freed by the command thread). At most one of each at a time (install refuses otherwise).
  std::unique_ptr<VehicleSimulation> initial_simulation_;
  const VehicleSimulation* simulation_ = nullptr;  ///< in use on the real-time thread
  std::atomic<VehicleSimulation*> pending_{nullptr};
  std::atomic<VehicleSimulation*> retired_{nullptr};
  std::unique_ptr<VehicleBusSide> side_;
  std::unique_ptr<LoopPort> port_;
  plant::LockstepState state_{};
  plant::PlantState held_{};  ///< the plant state the test stand or a pause holds

  plant::SpscQueue<BenchCommand> commands_;
  plant::SpscQueue<TelemetrySample> telemetry_;
  plant::SpscQueue<TickTimingSample> timing_;
  plant::SpscQueue<TimingMark> marks_;
  plant::SpscQueue<FrameRecord> frames_;
  plant::SpscQueue<BenchEvent> events_;
  plant::SpscQueue<CommandOutcome> outcomes_;

  BenchFlightMetrics metrics_{};
  ClosedLoopMatcher matcher_;
  std::int64_t imu_sent_ns_ = 0;  ///< monotonic; 0: no IMU sample in this tick yet
  std::atomic<bool> shutdown_{false};
  std::atomic<std::int64_t> sim_ns_{0};
  std::uint64_t ticks_ = 0;
  std::uint64_t rx_frames_ = 0;
  std::uint64_t telemetry_divider_ = 1;
  std::uint64_t controller_divider_ = 1;
  std::array<std::uint64_t, 6> esc_timeouts_seen_{};
  bool paused_ = false;
  bool on_stand_ = true;
  bool fc_node_status_heard_ = false;
  std::uint8_t fc_health_ = 0;
  std::uint16_t fc_vendor_status_ = 0;
  bool fc_arming_heard_ = false;
  bool fc_armed_ = false;
  // The flight controller's last hilbench.debug.AttitudeEstimate (rad, paper order) and the
  // bench time it arrived; forgotten at RESET and when the controller restarts.
  bool fc_estimate_heard_ = false;
  std::array<double, 3> fc_estimate_rad_{};
  std::int64_t fc_estimate_ns_ = 0;
  // lockstep (the bench thread only)
  bool lockstep_ = false;
  bool advance_active_ = false;
  std::uint32_t advance_id_ = 0;
  std::uint64_t advance_target_tick_ = 0;
  std::uint64_t fc_divider_ = 1;   ///< IMU samples per flight controller step (hexa-fc's rule)
  std::uint64_t fc_phase_ = 0;     ///< it steps on the samples with index % divider == phase
  std::uint64_t imu_emitted_ = 0;  ///< IMU samples sent, counted from 1 as hexa-fc counts
  /// The last samples sent: (timestamp usec, index), to re-learn the phase from a tag.
  std::array<std::array<std::uint64_t, 2>, 64> imu_ring_{};
  bool fc_answering_ = false;  ///< a tag heard, and no timeout since
  bool fc_wait_ = false;       ///< waiting for the answer to the sample of fc_wait_usec_
  std::uint64_t fc_wait_usec_ = 0;
  std::uint64_t fc_wait_index_ = 0;
  bool fc_timeout_reported_ = false;
  std::uint64_t fc_waits_ = 0;
  std::uint64_t fc_timeouts_ = 0;
};

}  // namespace hilbench::server
