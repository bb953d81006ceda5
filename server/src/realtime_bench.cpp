#include "hilbench/server/realtime_bench.hpp"

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numeric>

#include "fault_transport.hpp"
#include "frame_tap.hpp"
#include "hilbench/can/nodes/attitude_estimate.hpp"
#include "hilbench/can/nodes/filler_traffic.hpp"
#include "hilbench/can/nodes/maintenance_client.hpp"
#include "hilbench/can/transfer/can_id.hpp"
#include "hilbench/can/transport/clock.hpp"
#include "hilbench/controller/axes.hpp"
#include "hilbench/controller/euler.hpp"
#include "hilbench/dsdl/hilbench/debug/AttitudeEstimate.hpp"
#include "hilbench/dsdl/hilbench/debug/LatencyTag.hpp"
#include "hilbench/server/fault_state.hpp"
#include "hilbench/server/vehicle_bus_side.hpp"
#include "run_recorder.hpp"
#include "vehicle_simulation.hpp"

namespace hilbench::server {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr int kCommandsPerTick = 4;
constexpr std::uint16_t kNodeStatusId = 341;
constexpr std::uint16_t kArmingStatusId = 1100;
constexpr std::uint16_t kRawCommandId = 1030;
constexpr std::uint16_t kLatencyTagId = 20300;  // hilbench.debug.LatencyTag

template <typename V>
std::array<double, 3> arr3(const V& v) {
  return {v[0], v[1], v[2]};
}

/// preferred, or the next lower node ID that no configured device (nor `also`) has.
std::uint8_t free_node_id(const BenchConfig& config, int preferred, int also_a = 0,
                          int also_b = 0) {
  const CanBenchConfig& c = config.can;
  for (int id = preferred; id > 0; --id) {
    const bool esc = id >= c.esc_first_node_id && id < c.esc_first_node_id + can::kVehicleEscCount;
    if (esc || id == c.fc_node_id || id == c.imu_node_id || id == c.mag_node_id ||
        id == c.ahrs_node_id || id == c.rc_node_id || id == c.battery_node_id || id == also_a ||
        id == also_b) {
      continue;
    }
    return static_cast<std::uint8_t>(id);
  }
  return static_cast<std::uint8_t>(preferred);  // 127 IDs cannot all be taken by 13 nodes
}

can::bus_model::BusBitrates load_bitrates(const BenchConfig& config) {
  // As the bench's bus statistics count the load (bench_pump.cpp).
  can::bus_model::BusBitrates b;
  b.nominal_bps = config.can.bitrate_bps;
  b.data_bps = std::max(config.can.data_bitrate_bps, config.can.bitrate_bps);
  b.bit_rate_switch = b.data_bps > b.nominal_bps;
  return b;
}

}  // namespace

/// The loop's view of the outside: the vehicle's nodes publish the sensors the loop samples,
/// and the ESC nodes' commands drive the rotors.
struct RealtimeBench::LoopPort final : plant::FlightControllerPort {
  LoopPort(RealtimeBench& b) : bench(b) {}
  void on_imu_sample(const plant::ImuSample& truth_sample) override {
    plant::ImuSample sample = truth_sample;
    if (!bench.faults_->apply_imu(sample)) return;  // imu_silent
    last_imu = sample;
    const std::uint64_t withheld_before = bench.fault_link_->counters().withheld();
    bench.side_->publish_imu(sample, to_ns(sample.time_s));
    bench.imu_sent_ns_ = can::monotonic_ns();
    if (bench.lockstep_) {
      // A frame of it dropped, corrupted, delayed or refused by a CAN fault: the flight
      // controller cannot answer this sample now (a delayed one is released at a later tick),
      // so the bench must not wait for it.
      const bool withheld = bench.fault_link_->counters().withheld() != withheld_before;
      bench.on_imu_lockstep(to_ns(sample.time_s), !withheld);
    }
    bench.matcher_.on_imu_sent(to_ns(sample.time_s), can::realtime_ns());
  }
  void on_mag_sample(double time_s, const Eigen::Vector3d& truth_field) override {
    Eigen::Vector3d field = truth_field;
    bench.faults_->apply_mag(field);
    bench.side_->publish_mag(field, to_ns(time_s));
  }
  void on_physics_tick(double time_s, const plant::PlantState& truth,
                       plant::ActuatorInput& actuators) override {
    const std::int64_t now_ns = to_ns(time_s);
    const bool controller_tick = bench.state_.tick % bench.controller_divider_ == 0;
    bench.side_->before_controller(time_s, now_ns, truth, actuators, controller_tick);
    actuators.esc_command = bench.side_->esc_commands(now_ns);
    for (int k = 0; k < kFaultMotorCount; ++k) {
      actuators.rotor_health[static_cast<std::size_t>(k)] = bench.faults_->rotor_health(k);
    }
  }
  RealtimeBench& bench;
  plant::ImuSample last_imu{};
};

RealtimeBench::RealtimeBench(const BenchConfig& config, boost::asio::io_context& io,
                             can::Transport& transport, const RealtimeBenchOptions& options)
    : config_(config),
      io_(io),
      options_(options),
      commands_(options.command_queue),
      telemetry_(options.telemetry_queue),
      timing_(options.timing_queue),
      marks_(options.mark_queue),
      frames_(options.tap_frames ? options.frame_queue : 2),
      events_(options.event_queue),
      outcomes_(options.command_queue) {
  tap_ = std::make_unique<FrameTap>(transport, options.tap_frames ? &frames_ : nullptr);
  initial_simulation_ = std::make_unique<VehicleSimulation>(config);
  simulation_ = initial_simulation_.get();
  faults_ = std::make_unique<FaultState>(config.seed);
  fault_link_ = std::make_unique<FaultTransport>(*tap_, *faults_);
  side_ = std::make_unique<VehicleBusSide>(config, simulation_->plant, *fault_link_);
  const std::uint8_t maintenance_id = free_node_id(config, can::kMaintenanceNodeId);
  const std::uint8_t babbler_id = free_node_id(config, 126, maintenance_id);
  maintenance_ = std::make_unique<can::MaintenanceClient>(maintenance_id, *tap_, config.can.fd);
  babbler_ = std::make_unique<can::FillerTraffic>(babbler_id, *tap_, config.can.fd);
  loader_ = std::make_unique<can::FillerTraffic>(
      free_node_id(config, 125, maintenance_id, babbler_id), *tap_, config.can.fd);
  port_ = std::make_unique<LoopPort>(*this);
  state_ = simulation_->initial_state(config);
  held_ = state_.plant;
  // Samples at every tick any telemetry topic needs one: the gcd of their dividers.
  telemetry_divider_ = 0;
  for (double rate_hz :
       {config.telemetry.vehicle_state_rate_hz, config.telemetry.imu_rate_hz,
        config.telemetry.esc_rate_hz, config.telemetry.status_rate_hz, config.can.rc_rate_hz}) {
    telemetry_divider_ =
        std::gcd(telemetry_divider_, tick_divider(config.physics_rate_hz, rate_hz));
  }
  controller_divider_ = simulation_->controller_divider;
  lockstep_ = config.realtime.lockstep;
  fc_divider_ = simulation_->fc_divider;
}

RealtimeBench::~RealtimeBench() {
  delete pending_.exchange(nullptr);
  delete retired_.exchange(nullptr);
  if (simulation_ != initial_simulation_.get()) delete simulation_;
}

void RealtimeBench::start() {
  fault_link_->start([this](const can::CanFrame& frame) {
    ++rx_frames_;
    // The CAN ID is decoded once for the flight controller's watch and the receive delay.
    can::TransferHeader h;
    const bool dronecan = frame.extended && !frame.error &&
                          can::decode_can_id(frame.id, h) == can::TransferError::kOk;
    if (dronecan) watch_flight_controller(frame, h);
    can::RestartResponse restart;
    if (dronecan && h.kind == can::TransferKind::kServiceResponse &&
        h.destination_node_id == maintenance_->node_id() &&
        maintenance_->accept(frame, now_ns(), &restart)) {
      char text[160];
      std::snprintf(text, sizeof text, "node %d answered RestartNode: ok = %s",
                    restart.from_node_id, restart.ok ? "true" : "false");
      emit_event(restart.ok ? EventSeverity::kInfo : EventSeverity::kWarning, "fc_restart_response",
                 text);
      // Its estimator starts afresh: the last estimate is of the controller before the restart.
      if (restart.ok && restart.from_node_id == config_.can.fc_node_id) fc_estimate_heard_ = false;
    }
    side_->accept(frame, now_ns());
    if (dronecan && can::is_wall_clock_stamp(frame.timestamp_ns)) {
      TimingMark m;
      m.kind = TimingMarkKind::kRxDelay;
      m.data_type_id = h.data_type_id;
      m.at_ns = frame.timestamp_ns;
      m.value_ns = can::realtime_ns() - frame.timestamp_ns;
      marks_.try_push(m);
    }
  });
  std::vector<can::CanFilter> filters = side_->nodes().acceptance_filters();
  // The flight controller's NodeStatus too (its health and failsafe code, for the telemetry).
  can::TransferHeader status;
  status.data_type_id = kNodeStatusId;
  status.source_node_id = static_cast<std::uint8_t>(config_.can.fc_node_id);
  std::uint32_t id = 0;
  const std::uint8_t probe[1] = {0};
  if (can::encode_can_id(status, probe, id) == can::TransferError::kOk) {
    filters.push_back({id, 0x00FFFFFFu, true});  // type ID, message, source; any priority
  }
  status.data_type_id = kLatencyTagId;  // its tags, for the closed-loop latency
  if (can::encode_can_id(status, probe, id) == can::TransferError::kOk) {
    filters.push_back({id, 0x00FFFFFFu, true});
  }
  status.data_type_id = can::attitude_estimate::kDataTypeId;  // its estimate, for the telemetry
  if (can::encode_can_id(status, probe, id) == can::TransferError::kOk) {
    filters.push_back({id, 0x00FFFFFFu, true});
  }
  // RestartNode responses to the bench's maintenance node (fc_restart).
  filters.push_back(maintenance_->acceptance_filter());
  fault_link_->set_filters(filters);  // in the kernel on SocketCAN
}

bool RealtimeBench::install_simulation(std::unique_ptr<VehicleSimulation> simulation) {
  delete retired_.exchange(nullptr, std::memory_order_acq_rel);
  VehicleSimulation* expected = nullptr;
  if (!pending_.compare_exchange_strong(expected, simulation.get(), std::memory_order_acq_rel)) {
    return false;
  }
  simulation.release();
  return true;
}

void RealtimeBench::adopt_pending_simulation() {
  VehicleSimulation* next = pending_.load(std::memory_order_acquire);
  if (next == nullptr) return;
  const VehicleSimulation* old = simulation_;
  simulation_ = next;
  pending_.store(nullptr, std::memory_order_release);
  // The flight controller the new configuration describes (a bench that owns it restarts it
  // with the same keys): when to send the true state, on which samples it steps.
  controller_divider_ = next->controller_divider;
  fc_divider_ = next->fc_divider;
  side_->set_flight_controller(next->true_state_feedback, next->controller_rate_hz);
  if (old != initial_simulation_.get()) {
    retired_.store(const_cast<VehicleSimulation*>(old), std::memory_order_release);
  }
}

void RealtimeBench::emit_event(EventSeverity severity, const char* code, const char* message) {
  BenchEvent e;
  e.sim_ns = static_cast<std::int64_t>(state_.tick) * to_ns(simulation_->loop.physics_period_s());
  e.severity = severity;
  copy_text(e.code, code);
  copy_text(e.message, message);
  events_.try_push(e);
}

void RealtimeBench::reply(std::uint32_t id, bool done, const char* message) {
  CommandOutcome o;
  o.id = id;
  o.sim_ns = now_ns();
  o.done = done;
  copy_text(o.message, message);
  outcomes_.try_push(o);
}

void RealtimeBench::apply(const BenchCommand& c) {
  const double now_s = static_cast<double>(state_.tick) * simulation_->loop.physics_period_s();
  ReferenceProgram& program = side_->program();
  char text[160];
  switch (c.kind) {
    case BenchCommandKind::kReset: {
      // The vehicle goes back to its start; bench time goes on (the nodes' schedules, command
      // timeouts and transfer sessions all run on it, and a flight controller keeps its clock).
      // The sensor and disturbance generators go on too: only the vehicle is put back.
      const plant::LockstepState start = simulation_->initial_state(config_);
      state_.plant = start.plant;
      state_.plant.time_s = now_s;
      state_.actuators = start.actuators;
      held_ = state_.plant;
      on_stand_ = true;
      paused_ = false;
      metrics_ = {};
      fc_estimate_heard_ = false;  // nothing the controller said before counts after a RESET
      side_->forget_esc_commands();
      if (faults_->clear_all()) {
        sync_esc_faults();
        emit_event(EventSeverity::kInfo, "fault_cleared", "all faults cleared by RESET");
      }
      if (program.mode() == ReferenceMode::kMission) {
        const bool armed = program.armed_switch();
        program = ReferenceProgram::mission(program.mission_points(), now_s);
        program.set_armed(armed);
      }
      emit_event(EventSeverity::kInfo, "reset", "the vehicle is back at its start, on the stand");
      reply(c.id, true, "reset: vehicle at its start, on the test stand until commanded");
      return;
    }
    case BenchCommandKind::kArm:
      program.set_armed(true);
      reply(c.id, true, "arm switch on");
      return;
    case BenchCommandKind::kDisarm:
      program.set_armed(false);
      reply(c.id, true, "arm switch off");
      return;
    case BenchCommandKind::kSetReference: {
      const bool armed = program.armed_switch();
      program = ReferenceProgram::hold({c.values[0], c.values[1], c.values[2]}, c.values[3]);
      program.set_armed(armed);
      std::snprintf(text, sizeof text,
                    "holding pitch %.2f, roll %.2f, yaw %.2f deg at %.2f m from t = %.3f s",
                    c.values[0], c.values[1], c.values[2], c.values[3], now_s);
      reply(c.id, true, text);
      return;
    }
    case BenchCommandKind::kSetReferenceProgram: {
      const bool armed = program.armed_switch();
      const double altitude_m = program.at(config_, now_s).altitude_m;
      program = ReferenceProgram::step_program(c.reference, now_s, altitude_m);
      program.set_armed(armed);
      std::snprintf(text, sizeof text, "step references from t = %.6f s", now_s);
      reply(c.id, true, text);
      return;
    }
    case BenchCommandKind::kSetRcProfile: {
      const bool armed = program.armed_switch();
      if (c.profile == 1) {
        program = ReferenceProgram::mission(default_mission(), now_s);
        std::snprintf(text, sizeof text, "default mission from t = %.3f s (%.1f s)", now_s,
                      program.mission_points().duration_s());
      } else {
        program = ReferenceProgram();
        std::snprintf(text, sizeof text, "configured reference signals from t = %.3f s", now_s);
      }
      program.set_armed(armed);
      reply(c.id, true, text);
      return;
    }
    case BenchCommandKind::kSetModel:
      reply(c.id, true, "new model in use from this tick");
      return;
    case BenchCommandKind::kPause:
      if (!paused_) held_ = state_.plant;
      paused_ = true;
      reply(c.id, true, "paused: the plant is held, the sensors keep publishing");
      return;
    case BenchCommandKind::kResume:
      paused_ = false;
      reply(c.id, true, "resumed");
      return;
    case BenchCommandKind::kShutdown:
      if (advance_active_) {
        advance_active_ = false;
        std::snprintf(text, sizeof text, "ADVANCE: the bench shut down at t = %.6f s", now_s);
        reply(advance_id_, false, text);
      }
      shutdown_.store(true, std::memory_order_release);
      reply(c.id, true, "shutting down");
      return;
    case BenchCommandKind::kInjectFault:
    case BenchCommandKind::kClearFault:
      apply_fault(c);
      return;
    case BenchCommandKind::kAdvance:
      apply_advance(c);
      return;
    case BenchCommandKind::kStartRecording:
    case BenchCommandKind::kStopRecording:
      break;
  }
  reply(c.id, false, "not a real-time command");
}

void RealtimeBench::sync_esc_faults() {
  for (int k = 0; k < can::kVehicleEscCount; ++k) {
    const EscFaultFlags f = faults_->esc_flags(k);
    side_->set_esc_faults(k, {f.silent, f.stuck, f.report_errors}, now_ns());
  }
}

void RealtimeBench::apply_fault(const BenchCommand& c) {
  char text[160];
  if (c.kind == BenchCommandKind::kInjectFault) {
    faults_->inject(c.fault, now_ns());
    sync_esc_faults();
    FaultState::describe(c.fault, text, sizeof text);
    if (!send_fc_fault(c.fault)) {
      reply(c.id, false, "the bus refused the request frame: nothing was sent");
      return;
    }
    emit_event(EventSeverity::kWarning, "fault_injected", text);
    reply(c.id, true, text);
    return;
  }
  const std::string_view name =
      c.fault.all ? std::string_view("all faults") : fault_info(c.fault.kind).name;
  const bool was = c.fault.all ? faults_->clear_all() : faults_->clear(c.fault.kind);
  sync_esc_faults();
  std::snprintf(text, sizeof text, "%.*s %s", static_cast<int>(name.size()), name.data(),
                was ? "cleared" : "was not active");
  if (was) emit_event(EventSeverity::kInfo, "fault_cleared", text);
  reply(c.id, true, text);
}

bool RealtimeBench::send_fc_fault(const FaultCommand& fault) {
  if (fault.kind == FaultKind::kFcRestart) {
    return maintenance_->request_restart(static_cast<std::uint8_t>(config_.can.fc_node_id),
                                         now_ns());
  }
  if (fault.kind == FaultKind::kFcOverrun) {
    return maintenance_->send_overrun(static_cast<std::uint16_t>(std::lround(fault.values[0])),
                                      now_ns());
  }
  return true;
}

void RealtimeBench::run_fault_traffic() {
  if (faults_->active(FaultKind::kBabblingNode)) {
    babbler_->set_rate(faults_->babbling_rate_hz(), faults_->babbling_priority());
  } else {
    babbler_->stop();
  }
  if (faults_->active(FaultKind::kBusLoad)) {
    loader_->set_load(faults_->bus_load_fraction(), load_bitrates(config_),
                      config_.can.load_stuffing);
  } else {
    loader_->stop();
  }
  const std::int64_t period_ns = to_ns(simulation_->loop.physics_period_s());
  babbler_->send_due(now_ns(), period_ns);
  loader_->send_due(now_ns(), period_ns);
}

std::uint8_t RealtimeBench::maintenance_node_id() const { return maintenance_->node_id(); }
std::uint8_t RealtimeBench::babbling_node_id() const { return babbler_->node_id(); }
std::uint8_t RealtimeBench::bus_load_node_id() const { return loader_->node_id(); }

std::int64_t RealtimeBench::now_ns() const {
  return static_cast<std::int64_t>(state_.tick) * to_ns(simulation_->loop.physics_period_s());
}

void RealtimeBench::watch_flight_controller(const can::CanFrame& frame,
                                            const can::TransferHeader& h) {
  if (frame.length < 1) return;
  if (h.kind != can::TransferKind::kMessage || h.source_node_id != config_.can.fc_node_id) return;
  const std::uint8_t tail = frame.data[frame.length - 1];
  const bool start_of_transfer = (tail & 0x80) != 0;
  const bool end_of_transfer = (tail & 0x40) != 0;
  const std::int64_t received_ns =
      can::is_wall_clock_stamp(frame.timestamp_ns) ? frame.timestamp_ns : can::realtime_ns();
  if (h.data_type_id == kRawCommandId) {
    if (start_of_transfer) {
      TimingMark m;
      m.kind = TimingMarkKind::kFcCommand;
      m.data_type_id = kRawCommandId;
      m.at_ns = received_ns;
      marks_.try_push(m);
    }
    if (end_of_transfer) {
      matcher_.on_command(static_cast<std::uint8_t>(tail & 0x1F), received_ns, now_ns());
    }
    return;
  }
  if (h.data_type_id == kLatencyTagId && start_of_transfer && end_of_transfer &&
      frame.length >= 8) {
    dsdl::hilbench::debug::LatencyTag tag;
    const std::span<const std::uint8_t> payload(frame.data.data(), frame.length - 1u);
    const can::codec::DecodeStatus status = dsdl::hilbench::debug::decode(payload, tag, !frame.fd);
    if (status != can::codec::DecodeStatus::kOk &&
        status != can::codec::DecodeStatus::kTrailingBytes) {
      return;
    }
    if (lockstep_) on_fc_tag(tag.imu_timestamp_usec);
    ClosedLoopMatch match;
    if (matcher_.on_tag(static_cast<std::int64_t>(tag.imu_timestamp_usec) * 1000,
                        tag.command_transfer_id, now_ns(), &match)) {
      push_closed_loop(match);
    }
    return;
  }
  if (h.data_type_id == can::attitude_estimate::kDataTypeId && start_of_transfer &&
      end_of_transfer && frame.length >= 7) {
    dsdl::hilbench::debug::AttitudeEstimate estimate;
    const std::span<const std::uint8_t> payload(frame.data.data(), frame.length - 1u);
    const can::codec::DecodeStatus status =
        dsdl::hilbench::debug::decode(payload, estimate, !frame.fd);
    if (status != can::codec::DecodeStatus::kOk &&
        status != can::codec::DecodeStatus::kTrailingBytes) {
      return;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      fc_estimate_rad_[i] = can::attitude_estimate::to_rad(estimate.euler_100urad[i]);
    }
    fc_estimate_ns_ = now_ns();
    fc_estimate_heard_ = true;
    return;
  }
  if ((tail & 0xC0) != 0xC0 || frame.length < 2) return;  // single-frame transfers only
  if (h.data_type_id == kNodeStatusId && frame.length >= 8) {
    // uavcan.protocol.NodeStatus: uint32 uptime_sec, uint2 health, uint3 mode, uint3 sub_mode,
    // uint16 vendor_specific_status_code (little-endian, as DSDL lays out multi-byte fields).
    const std::uint8_t health = static_cast<std::uint8_t>(frame.data[4] >> 6);
    const auto vendor =
        static_cast<std::uint16_t>(frame.data[5] | static_cast<std::uint16_t>(frame.data[6]) << 8);
    if (fc_node_status_heard_ && (health != fc_health_ || vendor != fc_vendor_status_)) {
      char text[160];
      static constexpr const char* kHealth[] = {"OK", "WARNING", "ERROR", "CRITICAL"};
      std::snprintf(text, sizeof text,
                    "flight controller (node %d) health %s, status code %u (was %s, %u)",
                    config_.can.fc_node_id, kHealth[health & 3], vendor, kHealth[fc_health_ & 3],
                    fc_vendor_status_);
      emit_event(health == 0 ? EventSeverity::kInfo : EventSeverity::kWarning,
                 vendor != 0 ? "fc_failsafe" : "fc_health", text);
    }
    fc_node_status_heard_ = true;
    fc_health_ = health;
    fc_vendor_status_ = vendor;
  } else if (h.data_type_id == kArmingStatusId) {
    const bool armed = frame.data[0] == 255;  // STATUS_FULLY_ARMED
    if (fc_arming_heard_ && armed != fc_armed_) {
      emit_event(EventSeverity::kInfo, armed ? "fc_armed" : "fc_disarmed",
                 armed ? "the flight controller armed" : "the flight controller disarmed");
    }
    fc_arming_heard_ = true;
    fc_armed_ = armed;
  }
}

void RealtimeBench::push_closed_loop(const ClosedLoopMatch& match) {
  TimingMark m;
  m.kind = TimingMarkKind::kClosedLoop;
  m.data_type_id = kRawCommandId;
  m.at_ns = match.sample_ns;
  m.value_ns = match.closed_loop_ns;
  m.extra_ns = match.response_ns;
  marks_.try_push(m);
}

void RealtimeBench::watch_escs() {
  for (int k = 0; k < can::kVehicleEscCount; ++k) {
    const std::uint64_t t = side_->nodes().esc(k).counters().timeouts;
    if (t != esc_timeouts_seen_[static_cast<std::size_t>(k)]) {
      esc_timeouts_seen_[static_cast<std::size_t>(k)] = t;
      char text[160];
      std::snprintf(text, sizeof text, "ESC %d (node %d): no RawCommand for %.3f s, motor stopped",
                    k, config_.can.esc_first_node_id + k, config_.can.esc_command_timeout_s);
      emit_event(EventSeverity::kError, "esc_timeout", text);
    }
  }
}

void RealtimeBench::record_telemetry() {
  const plant::PlantState& p = state_.plant;
  TelemetrySample s;
  s.tick = state_.tick;
  s.sim_ns = static_cast<std::int64_t>(state_.tick) * to_ns(simulation_->loop.physics_period_s());
  s.wall_ns = can::realtime_ns();
  s.position_ned_m = arr3(p.position_ned_m);
  s.velocity_ned_m_s = arr3(p.velocity_ned_m_s);
  const Eigen::Vector3d e = plant::euler_paper_rad(p.q_world_from_body) * kDegPerRad;
  s.euler_deg = arr3(e);
  s.body_rate_rad_s = arr3(p.omega_body_rad_s);
  s.quaternion_wxyz = {p.q_world_from_body.w(), p.q_world_from_body.x(), p.q_world_from_body.y(),
                       p.q_world_from_body.z()};
  s.on_ground = p.on_ground;
  s.accel_m_s2 = arr3(port_->last_imu.accel_m_s2);
  s.gyro_rad_s = arr3(port_->last_imu.gyro_rad_s);
  s.imu_interval_s = port_->last_imu.integration_interval_s;
  for (std::size_t k = 0; k < 6; ++k) {
    s.esc_command[k] = state_.actuators.esc_command[k];
    s.rotor_speed_rad_s[k] = p.rotor_speed_rad_s[k];
    const can::EscNode& esc = side_->nodes().esc(static_cast<int>(k));
    s.esc_timeouts[k] = static_cast<std::uint32_t>(esc.counters().timeouts);
    s.esc_timed_out[k] = side_->esc_timed_out(static_cast<int>(k));
  }
  s.battery_voltage_v = side_->battery_voltage_v();
  s.battery_current_a = side_->battery_current_a();
  const PilotSetpoint& sp = side_->setpoint();
  s.reference_deg = arr3(sp.attitude.angle_rad * kDegPerRad);
  s.altitude_reference_m = sp.altitude_m;
  s.arm_switch = sp.armed;
  s.throttle_fraction = side_->throttle_fraction();
  s.mission_phase = sp.phase;
  s.fc_node_status_heard = fc_node_status_heard_;
  s.fc_health = fc_health_;
  s.fc_vendor_status = fc_vendor_status_;
  s.fc_arming_heard = fc_arming_heard_;
  s.fc_armed = fc_armed_;
  // Fresh only: arrived within kFcEstimateMaxAge_ns of bench time (a controller that stopped
  // or left the bus has none), and since the last RESET and controller restart.
  s.have_fc_estimate = fc_estimate_heard_ && s.sim_ns - fc_estimate_ns_ <= kFcEstimateMaxAge_ns;
  if (s.have_fc_estimate) {
    for (std::size_t i = 0; i < 3; ++i) s.fc_estimate_deg[i] = fc_estimate_rad_[i] * kDegPerRad;
  }
  s.flight_controller_seen = metrics_.flight_controller_seen_at_s >= 0.0;
  s.paused = paused_;
  s.on_test_stand = on_stand_;
  telemetry_.try_push(s);
}

void RealtimeBench::tick(const plant::TickTiming& timing) {
  const std::int64_t began_ns = can::monotonic_ns();
  adopt_pending_simulation();
  if (faults_->advance(now_ns())) {
    emit_event(EventSeverity::kInfo, "fault_cleared", "bus_off: the nodes are back on the bus");
  }
  BenchCommand command;
  for (int i = 0; i < kCommandsPerTick && commands_.try_pop(command); ++i) apply(command);
  fault_link_->release_due(now_ns());
  run_fault_traffic();

  const plant::LockstepLoop& loop = simulation_->loop;
  const double period_s = loop.physics_period_s();
  sim_ns_.store(static_cast<std::int64_t>(state_.tick) * to_ns(period_s),
                std::memory_order_relaxed);
  imu_sent_ns_ = 0;
  // A lockstep flight controller runs its clock on this (its failsafe timeouts count bench
  // time): one frame per tick, ahead of the tick's sensor frames.
  if (lockstep_) {
    maintenance_->send_bench_clock(static_cast<std::uint64_t>(now_ns() / 1000), now_ns());
  }
  io_.poll();
  // Every command received so far drives the rotors from this tick on.
  std::array<ClosedLoopMatch, 32> matches;
  const std::size_t n_matches = matcher_.on_tick(now_ns(), matches);
  for (std::size_t i = 0; i < n_matches; ++i) push_closed_loop(matches[i]);
  loop.step_once(state_, *port_);
  io_.poll();
  ++ticks_;
  const double time_s = static_cast<double>(state_.tick) * period_s;

  if (on_stand_) {
    // Released by the first command that would spin a motor: a disarmed flight controller sends
    // zeros (ArduPilot does), and dropping the vehicle then would be a false start.
    const std::array<int, can::kVehicleEscCount>& cmd = state_.actuators.esc_command;
    if (std::any_of(cmd.begin(), cmd.end(), [](int c) { return c > 0; })) {
      on_stand_ = false;
      metrics_.flight_controller_seen_at_s = time_s;
      emit_event(EventSeverity::kInfo, "flight_controller_seen",
                 "the flight controller commands the ESCs: the vehicle is released");
    } else {
      const double t = state_.plant.time_s;
      state_.plant = held_;
      state_.plant.time_s = t;
    }
  } else if (paused_) {
    const double t = state_.plant.time_s;
    state_.plant = held_;
    state_.plant.time_s = t;
  } else {
    ++metrics_.flight_ticks;
    const plant::PlantState& truth = state_.plant;
    if (time_s >= metrics_.flight_controller_seen_at_s + config_.settle_time_s) {
      const PilotSetpoint& sp = side_->setpoint();
      const Eigen::Vector3d angle = plant::euler_paper_rad(truth.q_world_from_body);
      for (int i = 0; i < 3; ++i) {
        double e = angle[i] - sp.attitude.angle_rad[i];
        if (i == controller::kYaw) e = std::remainder(e, 2.0 * M_PI);
        metrics_.max_abs_error_deg[static_cast<std::size_t>(i)] = std::max(
            metrics_.max_abs_error_deg[static_cast<std::size_t>(i)], kDegPerRad * std::abs(e));
      }
      metrics_.max_abs_altitude_error_m = std::max(
          metrics_.max_abs_altitude_error_m, std::abs(sp.altitude_m + truth.position_ned_m.z()));
    }
    const Eigen::Vector3d angle = plant::euler_paper_rad(truth.q_world_from_body);
    const bool tipped =
        std::abs(kDegPerRad * angle[0]) > 80.0 || std::abs(kDegPerRad * angle[1]) > 80.0;
    const bool fell = config_.start == StartMode::kHover &&
                      side_->program().mode() == ReferenceMode::kConfigSignals && truth.on_ground;
    if ((tipped || fell) && !metrics_.diverged) {
      metrics_.diverged = true;
      emit_event(EventSeverity::kError, "lost_control",
                 tipped ? "the vehicle tipped beyond 80 deg" : "the vehicle fell to the ground");
    }
  }
  watch_escs();
  if (!options_.publish) return;
  if (state_.tick % telemetry_divider_ == 0) record_telemetry();

  TickTimingSample t;
  t.late_ns = timing.late_ns;
  t.step_ns = can::monotonic_ns() - began_ns;
  t.woke_ns = timing.woke_ns;
  t.imu_sent_ns = imu_sent_ns_;
  t.skipped_before = static_cast<std::uint32_t>(timing.skipped_before);
  t.overrun = timing.overrun;
  timing_.try_push(t);
}

// -- lockstep ---------------------------------------------------------------------------

void RealtimeBench::apply_advance(const BenchCommand& c) {
  char text[160];
  if (!lockstep_) {
    reply(c.id, false, "ADVANCE: this bench runs in real time (serve --lockstep for lockstep)");
    return;
  }
  const double period_s = simulation_->loop.physics_period_s();
  if (advance_active_) {
    std::snprintf(text, sizeof text, "ADVANCE: another ADVANCE is running (to t = %.6f s)",
                  static_cast<double>(advance_target_tick_) * period_s);
    reply(c.id, false, text);
    return;
  }
  const long long ticks = std::max(1LL, std::llround(c.values[0] / period_s));
  advance_active_ = true;
  advance_id_ = c.id;
  advance_target_tick_ = state_.tick + static_cast<std::uint64_t>(ticks);
}

bool RealtimeBench::advance_pending() {
  if (!advance_active_) return false;
  if (state_.tick < advance_target_tick_) return true;
  advance_active_ = false;
  sim_ns_.store(now_ns(), std::memory_order_relaxed);
  char text[160];
  std::snprintf(text, sizeof text, "advanced to t = %.6f s", static_cast<double>(now_ns()) * 1e-9);
  reply(advance_id_, true, text);
  return false;
}

void RealtimeBench::hold() {
  adopt_pending_simulation();
  sim_ns_.store(now_ns(), std::memory_order_relaxed);
  BenchCommand command;
  for (int i = 0; i < kCommandsPerTick && commands_.try_pop(command); ++i) apply(command);
  io_.poll();
}

void RealtimeBench::on_imu_lockstep(std::int64_t sample_ns, bool reaches_fc) {
  ++imu_emitted_;
  const auto usec = static_cast<std::uint64_t>(sample_ns > 0 ? sample_ns / 1000 : 0);
  imu_ring_[imu_emitted_ % imu_ring_.size()] = {usec, imu_emitted_};
  if (reaches_fc && fc_answering_ && imu_emitted_ % fc_divider_ == fc_phase_) {
    fc_wait_ = true;
    fc_wait_usec_ = usec;
    fc_wait_index_ = imu_emitted_;
    ++fc_waits_;
  }
}

void RealtimeBench::on_fc_tag(std::uint64_t imu_usec) {
  fc_answering_ = true;
  // The sample it answers tells on which samples it steps (it counts from its own start, and
  // misses the samples lost on the way): the phase follows it.
  for (const std::array<std::uint64_t, 2>& e : imu_ring_) {
    if (e[1] != 0 && e[0] == imu_usec) {
      fc_phase_ = e[1] % fc_divider_;
      break;
    }
  }
  if (!fc_wait_) return;
  if (imu_usec >= fc_wait_usec_) {
    fc_wait_ = false;
    fc_timeout_reported_ = false;  // answered: a burst of timeouts ends
  } else if (fc_wait_index_ % fc_divider_ != fc_phase_) {
    fc_wait_ = false;  // not a sample it steps on
  }
}

void RealtimeBench::wait_for_flight_controller() {
  if (!fc_wait_) return;
  const std::int64_t deadline_ns =
      can::monotonic_ns() + static_cast<std::int64_t>(config_.realtime.lockstep_fc_wait_s * 1e9);
  for (;;) {
    io_.poll();
    if (!fc_wait_) return;
    if (can::monotonic_ns() >= deadline_ns) break;
    const timespec pause{0, 20'000};  // the flight controller may need this CPU
    ::nanosleep(&pause, nullptr);
  }
  fc_wait_ = false;
  fc_answering_ = false;  // no more waits until it is heard again
  ++fc_timeouts_;
  if (!fc_timeout_reported_) {
    fc_timeout_reported_ = true;
    char text[160];
    std::snprintf(text, sizeof text,
                  "no answer of the flight controller (node %d) to the IMU sample of t = %.3f s "
                  "within %.3f s: stepping on without it (%llu timeouts so far)",
                  config_.can.fc_node_id, static_cast<double>(fc_wait_usec_) * 1e-6,
                  config_.realtime.lockstep_fc_wait_s,
                  static_cast<unsigned long long>(fc_timeouts_));
    emit_event(EventSeverity::kWarning, "lockstep_fc_timeout", text);
  }
}

}  // namespace hilbench::server
