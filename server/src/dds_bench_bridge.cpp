#include "hilbench/server/dds_bench_bridge.hpp"

#include <algorithm>
#include <cmath>

#include "hilbench/can/transport/clock.hpp"
#include "hilbench/dds/participant.hpp"
#include "hilbench/dds/topics.hpp"
#include "hilbench/dds_types/BenchStatusPubSubTypes.h"
#include "hilbench/dds_types/BusStatisticsPubSubTypes.h"
#include "hilbench/dds_types/CommandAckPubSubTypes.h"
#include "hilbench/dds_types/CommandPubSubTypes.h"
#include "hilbench/dds_types/ControllerStatePubSubTypes.h"
#include "hilbench/dds_types/EscStatusPubSubTypes.h"
#include "hilbench/dds_types/EventPubSubTypes.h"
#include "hilbench/dds_types/ImuSamplePubSubTypes.h"
#include "hilbench/dds_types/RcReferencePubSubTypes.h"
#include "hilbench/dds_types/TimingStatisticsPubSubTypes.h"
#include "hilbench/dds_types/VehicleStatePubSubTypes.h"
#include "run_recorder.hpp"

namespace hilbench::server {
namespace {

constexpr double kRadPerSToRpm = 60.0 / (2.0 * M_PI);

std::string str(std::string_view s) { return std::string(s); }

}  // namespace

struct DdsBenchBridge::Impl {
  Impl(BenchServer& s, const BenchConfig& c, const std::string& profiles, const std::string& b,
       const dds::DdsParticipantOptions& options)
      : server(s),
        config(c),
        bus(b),
        bench_id(c.dds.bench_id),
        participant(c.dds.domain_id, profiles, c.dds.participant_profile, options) {
    using namespace hilbench::dds;
    const auto telemetry = str(qos_profile::kTelemetry);
    vehicle = participant.make_writer<hilbench::VehicleStatePubSubType>(str(topic::kVehicleState),
                                                                        telemetry);
    imu = participant.make_writer<hilbench::ImuSamplePubSubType>(str(topic::kImuSample), telemetry);
    esc = participant.make_writer<hilbench::EscStatusPubSubType>(str(topic::kEscStatus), telemetry);
    rc = participant.make_writer<hilbench::RcReferencePubSubType>(str(topic::kRcReference),
                                                                  telemetry);
    controller = participant.make_writer<hilbench::ControllerStatePubSubType>(
        str(topic::kControllerState), telemetry);
    bus_stats = participant.make_writer<hilbench::BusStatisticsPubSubType>(
        str(topic::kBusStatistics), str(qos_profile::kStatus));
    timing = participant.make_writer<hilbench::TimingStatisticsPubSubType>(
        str(topic::kTimingStatistics), str(qos_profile::kStatus));
    status = participant.make_writer<hilbench::BenchStatusPubSubType>(str(topic::kBenchStatus),
                                                                      str(qos_profile::kStatus));
    events = participant.make_writer<hilbench::EventPubSubType>(str(topic::kEvent),
                                                                str(qos_profile::kEvents));
    acks = participant.make_writer<hilbench::CommandAckPubSubType>(str(topic::kCommandAck),
                                                                   str(qos_profile::kAck));
    vehicle_div = tick_divider(c.physics_rate_hz, c.telemetry.vehicle_state_rate_hz);
    imu_div = tick_divider(c.physics_rate_hz, c.telemetry.imu_rate_hz);
    esc_div = tick_divider(c.physics_rate_hz, c.telemetry.esc_rate_hz);
    rc_div = tick_divider(c.physics_rate_hz, c.can.rc_rate_hz);
    status_div = tick_divider(c.physics_rate_hz, c.telemetry.status_rate_hz);
    commands = participant.make_reader<hilbench::CommandPubSubType>(
        str(topic::kCommand), str(qos_profile::kCommand),
        [this](const hilbench::Command& c) { on_command(c); });
  }

  void on_command(const hilbench::Command& c) {
    if (std::string(c.bench_id()) != bench_id) return;  // another bench answers
    CommandRequest request;
    request.id = server.next_command_id();
    request.kind = static_cast<int>(c.kind());
    request.name = c.name();
    for (std::size_t i = 0; i < 6; ++i) request.values[i] = c.values()[i];
    request.text = c.text();
    request.sender = c.sender().to_string();
    {
      std::lock_guard lock(mutex);
      pending[request.id] = {std::string(c.sender()), c.command_id()};
      ++received;
    }
    server.pump().record_command(
        {{"received_wall_s", static_cast<double>(can::realtime_ns()) * 1e-9},
         {"sender", c.sender().to_string()},
         {"command_id", c.command_id()},
         {"kind", command_kind_name(request.kind)},
         {"name", request.name},
         {"values", request.values},
         {"text", request.text}});
    const CommandReply reply = server.command(request);
    if (!reply.pending) {
      ack(request.id, reply.result == CommandResultCode::kDone, static_cast<int>(reply.result),
          reply.message, static_cast<std::int64_t>(server.bench().time_s() * 1e9));
    }
  }

  /// stamp_ns: the bench time at which the command was applied (or answered, if refused here).
  void ack(std::uint32_t id, bool accepted, int result, const std::string& message,
           std::int64_t stamp_ns) {
    std::pair<std::string, std::uint32_t> who;
    {
      std::lock_guard lock(mutex);
      const auto it = pending.find(id);
      if (it == pending.end()) return;
      who = it->second;
      pending.erase(it);
    }
    hilbench::CommandAck a;
    a.bench_id(bench_id);
    a.stamp_ns(static_cast<std::uint64_t>(std::max<std::int64_t>(0, stamp_ns)));
    a.sender(who.first);
    a.command_id(who.second);
    a.accepted(accepted);
    a.result(static_cast<hilbench::CommandResult>(result));
    a.message(message.substr(0, 255));
    acks.write(a);
    static constexpr const char* kResults[] = {"DONE", "REFUSED", "INVALID"};
    server.pump().record_command({{"ack_sim_s", static_cast<double>(stamp_ns) * 1e-9},
                                  {"sender", who.first},
                                  {"command_id", who.second},
                                  {"result", kResults[result >= 0 && result < 3 ? result : 2]},
                                  {"message", message}});
  }

  void publish_status(const TelemetrySample& s, int state) {
    hilbench::BenchStatus st;
    st.bench_id(bench_id);
    st.stamp_ns(static_cast<std::uint64_t>(s.sim_ns));
    st.state(static_cast<hilbench::BenchState>(state));
    st.bus(bus.substr(0, 63));
    st.sim_time_s(static_cast<double>(s.sim_ns) * 1e-9);
    st.wall_time_s(server.wall_time_s());
    st.armed(s.arm_switch);
    const std::string folder = server.pump().recording_path();
    st.recording(!folder.empty());
    st.run_folder(folder.substr(0, 255));
    st.flight_controller_seen(s.flight_controller_seen);
    st.software_version("0.1.0");
    st.heartbeat_seq(heartbeat++);
    st.lockstep(config.realtime.lockstep);
    status.write(st);
    last_status_ns = can::monotonic_ns();
    last_armed = s.arm_switch;
    last_paused = s.paused;
    last_recording = !folder.empty();
    last_fc_seen = s.flight_controller_seen;
  }

  BenchServer& server;
  const BenchConfig& config;
  std::string bus;
  std::string bench_id;
  dds::DdsParticipant participant;
  dds::DdsWriter<hilbench::VehicleState> vehicle;
  dds::DdsWriter<hilbench::ImuSample> imu;
  dds::DdsWriter<hilbench::EscStatus> esc;
  dds::DdsWriter<hilbench::RcReference> rc;
  dds::DdsWriter<hilbench::ControllerState> controller;
  dds::DdsWriter<hilbench::BusStatistics> bus_stats;
  dds::DdsWriter<hilbench::TimingStatistics> timing;
  hilbench::TimingStatistics pending_timing;
  dds::DdsWriter<hilbench::BenchStatus> status;
  dds::DdsWriter<hilbench::Event> events;
  dds::DdsWriter<hilbench::CommandAck> acks;
  dds::DdsReader<hilbench::Command> commands;
  std::uint64_t vehicle_div = 1, imu_div = 1, esc_div = 1, rc_div = 1, status_div = 1;
  std::uint64_t imu_index = 0;
  std::uint64_t heartbeat = 0;
  bool last_armed = false, last_paused = false, last_recording = false, last_fc_seen = false;
  bool first_status = true;
  std::int64_t last_status_ns = 0;  ///< CLOCK_MONOTONIC of the last status written
  TelemetrySample last{};
  mutable std::mutex mutex;
  std::map<std::uint32_t, std::pair<std::string, std::uint32_t>> pending;
  std::uint64_t received = 0;
};

DdsBenchBridge::DdsBenchBridge(BenchServer& server, const BenchConfig& config,
                               const std::string& profiles_path, const std::string& bus,
                               const dds::DdsParticipantOptions& participant_options)
    : impl_(std::make_unique<Impl>(server, config, profiles_path, bus, participant_options)) {}

DdsBenchBridge::~DdsBenchBridge() = default;

std::uint64_t DdsBenchBridge::commands_received() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->received;
}

void DdsBenchBridge::on_telemetry(const TelemetrySample& s) {
  Impl& d = *impl_;
  d.last = s;
  const auto stamp = static_cast<std::uint64_t>(s.sim_ns);
  if (s.tick % d.vehicle_div == 0) {
    hilbench::VehicleState v;
    v.bench_id(d.bench_id);
    v.stamp_ns(stamp);
    v.tick(s.tick);
    v.position_ned_m(s.position_ned_m);
    v.velocity_ned_m_s(s.velocity_ned_m_s);
    v.euler_deg(s.euler_deg);
    v.body_rate_rad_s(s.body_rate_rad_s);
    v.quaternion_wxyz(s.quaternion_wxyz);
    v.altitude_m(-s.position_ned_m[2]);
    v.on_ground(s.on_ground);
    d.vehicle.write(v);
    // The flight controller as the bench sees it on the bus: arming (ArmingStatus), failsafe
    // (hexa-fc's NodeStatus code), the tracking error against the controller's own estimate
    // (hilbench.debug.AttitudeEstimate) while a fresh one exists, else against the truth. A
    // flight controller that publishes its internals itself uses the same topic with its own
    // values.
    hilbench::ControllerState c;
    c.bench_id(d.bench_id);
    c.stamp_ns(stamp);
    c.node_id(static_cast<std::uint8_t>(d.config.can.fc_node_id));
    c.armed(s.fc_armed);
    c.failsafe(s.fc_vendor_status <= 3 ? static_cast<hilbench::Failsafe>(s.fc_vendor_status)
                                       : hilbench::FAILSAFE_NONE);
    c.error_from_controller(s.have_fc_estimate);
    const std::array<double, 3>& attitude_deg =
        s.have_fc_estimate ? s.fc_estimate_deg : s.euler_deg;
    for (std::size_t i = 0; i < 3; ++i) {
      double e = s.reference_deg[i] - attitude_deg[i];
      if (i == 2) e = std::remainder(e, 360.0);
      c.error_deg()[i] = e;
    }
    d.controller.write(c);
  }
  if (s.tick % d.imu_div == 0) {
    hilbench::ImuSample m;
    m.bench_id(d.bench_id);
    m.stamp_ns(stamp);
    m.sample_index(d.imu_index++);
    m.accel_m_s2(s.accel_m_s2);
    m.gyro_rad_s(s.gyro_rad_s);
    m.integration_interval_s(static_cast<float>(s.imu_interval_s));
    d.imu.write(m);
  }
  if (s.tick % d.esc_div == 0) {
    hilbench::EscStatus e;
    e.bench_id(d.bench_id);
    e.stamp_ns(stamp);
    for (std::size_t k = 0; k < 6; ++k) {
      e.command_raw()[k] = s.esc_command[k];
      e.rpm()[k] = static_cast<float>(s.rotor_speed_rad_s[k] * kRadPerSToRpm);
      e.timed_out()[k] = s.esc_timed_out[k];
      e.error_count()[k] = s.esc_timeouts[k];
    }
    e.voltage_v(static_cast<float>(s.battery_voltage_v));
    d.esc.write(e);
  }
  if (s.tick % d.rc_div == 0) {
    hilbench::RcReference r;
    r.bench_id(d.bench_id);
    r.stamp_ns(stamp);
    r.reference_deg(s.reference_deg);
    r.armed_switch(s.arm_switch);
    r.throttle_fraction(static_cast<float>(s.throttle_fraction));
    r.altitude_reference_m(s.altitude_reference_m);
    d.rc.write(r);
  }
  const bool recording = !d.server.pump().recording_path().empty();
  const bool changed = d.first_status || s.arm_switch != d.last_armed ||
                       s.paused != d.last_paused || recording != d.last_recording ||
                       s.flight_controller_seen != d.last_fc_seen;
  if (changed || s.tick % d.status_div == 0) {
    d.first_status = false;
    d.publish_status(s, s.paused ? hilbench::BENCH_PAUSED : hilbench::BENCH_RUNNING);
  }
}

void DdsBenchBridge::publish_stopped() {
  impl_->publish_status(impl_->last, hilbench::BENCH_STOPPED);
}

void DdsBenchBridge::on_event(const BenchEvent& e) {
  hilbench::Event ev;
  ev.bench_id(impl_->bench_id);
  ev.stamp_ns(static_cast<std::uint64_t>(e.sim_ns));
  switch (e.severity) {
    case EventSeverity::kInfo:
      ev.severity(hilbench::SEVERITY_INFO);
      break;
    case EventSeverity::kWarning:
      ev.severity(hilbench::SEVERITY_WARNING);
      break;
    case EventSeverity::kError:
      ev.severity(hilbench::SEVERITY_ERROR);
      break;
  }
  ev.code(std::string(text_of(e.code)));
  ev.message(std::string(text_of(e.message)));
  impl_->events.write(ev);
}

void DdsBenchBridge::on_outcome(const CommandOutcome& o) {
  impl_->ack(o.id, o.done, o.done ? 0 : 1, std::string(text_of(o.message)), o.sim_ns);
}

void DdsBenchBridge::on_timing(const LoopTimingRow& row) {
  Impl& d = *impl_;
  if (d.config.realtime.lockstep && can::monotonic_ns() - d.last_status_ns > 900'000'000) {
    // A held lockstep bench sends no telemetry, but its heartbeat goes on (about once a second,
    // at the statistics period), at the bench time it is held at.
    TelemetrySample held = d.last;
    held.sim_ns = static_cast<std::int64_t>(std::llround(d.server.bench().time_s() * 1e9));
    d.publish_status(held, held.paused ? hilbench::BENCH_PAUSED : hilbench::BENCH_RUNNING);
  }
  hilbench::TimingStatistics t;
  t.bench_id(impl_->bench_id);
  t.stamp_ns(static_cast<std::uint64_t>(impl_->last.sim_ns));
  t.loop_name("physics");
  t.ticks_run(row.ticks);
  t.overruns(row.overruns);
  t.skipped_ticks(row.skipped_ticks);
  t.wake_p50_us(static_cast<float>(row.wake_p50_us));
  t.wake_p99_us(static_cast<float>(row.wake_p99_us));
  t.wake_p999_us(static_cast<float>(row.wake_p999_us));
  t.wake_max_us(static_cast<float>(row.wake_max_us));
  t.step_p50_us(static_cast<float>(row.step_p50_us));
  t.step_p99_us(static_cast<float>(row.step_p99_us));
  t.step_max_us(static_cast<float>(row.step_max_us));
  t.realtime_applied(impl_->server.scheduling().summary().substr(0, 255));
  // Published with the loops of the same window (on_loop_timing follows at once).
  impl_->pending_timing = t;
}

void DdsBenchBridge::on_loop_timing(const std::vector<LoopWindowRow>& rows) {
  hilbench::TimingStatistics& t = impl_->pending_timing;
  std::vector<hilbench::LoopTiming> loops;
  for (const LoopWindowRow& r : rows) {
    if (loops.size() == 48) break;
    hilbench::LoopTiming l;
    l.loop(r.loop.substr(0, 32));
    l.quantity(r.quantity.substr(0, 64));
    l.count(r.figures.count);
    l.p50_us(static_cast<float>(r.figures.p50_us));
    l.p90_us(static_cast<float>(r.figures.p90_us));
    l.p99_us(static_cast<float>(r.figures.p99_us));
    l.p999_us(static_cast<float>(r.figures.p999_us));
    l.max_us(static_cast<float>(r.figures.max_us));
    l.deadline_misses(r.deadline_misses);
    loops.push_back(std::move(l));
  }
  t.loops(std::move(loops));
  impl_->timing.write(t);
}

void DdsBenchBridge::on_bus(const BusStatisticsSnapshot& s) {
  hilbench::BusStatistics b;
  b.bench_id(impl_->bench_id);
  b.stamp_ns(static_cast<std::uint64_t>(impl_->last.sim_ns));
  b.transport(impl_->bus.substr(0, 63));
  b.frames_per_s(static_cast<float>(s.frames_per_s));
  b.bytes_per_s(static_cast<float>(s.bytes_per_s));
  b.bus_load_percent(static_cast<float>(s.load_percent));
  b.error_frames(s.error_frames);
  for (std::size_t i = 0; i < s.types.size() && i < 32; ++i) {
    hilbench::MessageTypeLoad m;
    m.type_name(s.types[i].type_name.substr(0, 63));
    m.data_type_id(s.types[i].data_type_id);
    m.frames_per_s(static_cast<float>(s.types[i].frames_per_s));
    m.bytes_per_s(static_cast<float>(s.types[i].bytes_per_s));
    m.load_percent(static_cast<float>(s.types[i].load_percent));
    b.message_types().push_back(m);
  }
  impl_->bus_stats.write(b);
}

}  // namespace hilbench::server
