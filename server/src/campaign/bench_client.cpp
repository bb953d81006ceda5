#include "hilbench/server/campaign/bench_client.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <thread>

#include "hilbench/dds/participant.hpp"
#include "hilbench/dds/topics.hpp"
#include "hilbench/dds_types/BenchStatusPubSubTypes.h"
#include "hilbench/dds_types/CommandAckPubSubTypes.h"
#include "hilbench/dds_types/CommandPubSubTypes.h"
#include "hilbench/dds_types/ControllerStatePubSubTypes.h"
#include "hilbench/dds_types/EscStatusPubSubTypes.h"
#include "hilbench/dds_types/EventPubSubTypes.h"
#include "hilbench/dds_types/RcReferencePubSubTypes.h"
#include "hilbench/dds_types/TimingStatisticsPubSubTypes.h"
#include "hilbench/dds_types/VehicleStatePubSubTypes.h"

namespace hilbench::server::campaign {
namespace {

using Clock = std::chrono::steady_clock;
std::string str(std::string_view s) { return std::string(s); }
double seconds(std::uint64_t stamp_ns) { return static_cast<double>(stamp_ns) * 1e-9; }

struct ControllerPoint {
  double t_s;
  int failsafe;
  bool armed;
  bool error_from_controller;
  std::array<double, 3> error_deg;
};
struct VehiclePoint {
  double t_s;
  std::array<double, 3> euler_deg;
  double altitude_m;
};

}  // namespace

struct BenchClient::Impl {
  explicit Impl(const BenchClientOptions& o)
      : options(o),
        participant(o.domain_id, o.profiles_file, o.participant_profile, o.participant_options) {}

  BenchClientOptions options;
  mutable std::mutex mutex;
  std::map<std::string, std::pair<BenchAnnouncement, Clock::time_point>> heard;
  std::map<std::uint32_t, hilbench::CommandAck> acks;  ///< this sender's, by command_id
  std::uint32_t next_id = 0;
  struct Capture {
    std::vector<VehiclePoint> vehicle;
    std::vector<ReferencePoint> rc;
    std::vector<ControllerPoint> controller;
    std::vector<EscSample> esc;
    std::vector<LatencySample> latency;
    std::vector<RealtimeWindow> realtime;
    std::vector<EventSample> events;
  };
  std::map<std::string, Capture> captures;  ///< by bench id

  // Declared last: destroyed first, so no callback runs on a destroyed member.
  dds::DdsParticipant participant;
  dds::DdsWriter<hilbench::Command> commands;
  std::vector<std::shared_ptr<void>> readers;

  /// The capture of that bench, nullptr when none runs (call with the mutex held).
  Capture* capture_of(const std::string& id) {
    const auto it = captures.find(id);
    return it == captures.end() ? nullptr : &it->second;
  }
};

BenchClient::BenchClient(const BenchClientOptions& options)
    : impl_(std::make_unique<Impl>(options)) {
  using namespace hilbench::dds;
  Impl& d = *impl_;
  const std::string telemetry = str(qos_profile::kTelemetry);
  const std::string status = str(qos_profile::kStatus);
  d.commands = d.participant.make_writer<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                                      str(qos_profile::kCommand));
  auto keep = [&d](auto reader) {
    d.readers.push_back(std::make_shared<decltype(reader)>(std::move(reader)));
  };
  keep(d.participant.make_reader<hilbench::CommandAckPubSubType>(
      str(topic::kCommandAck), str(qos_profile::kAck), [&d](const hilbench::CommandAck& a) {
        if (a.sender().to_string() != d.options.sender) return;
        std::lock_guard lock(d.mutex);
        d.acks[a.command_id()] = a;
      }));
  keep(d.participant.make_reader<hilbench::BenchStatusPubSubType>(
      str(topic::kBenchStatus), status, [&d](const hilbench::BenchStatus& s) {
        BenchAnnouncement b;
        b.bench_id = s.bench_id().to_string();
        b.state = static_cast<int>(s.state());
        b.bus = s.bus().to_string();
        b.armed = s.armed();
        b.flight_controller_seen = s.flight_controller_seen();
        b.lockstep = s.lockstep();
        b.sim_time_s = s.sim_time_s();
        b.heartbeat_seq = s.heartbeat_seq();
        std::lock_guard lock(d.mutex);
        d.heard[b.bench_id] = {b, Clock::now()};
      }));
  keep(d.participant.make_reader<hilbench::VehicleStatePubSubType>(
      str(topic::kVehicleState), telemetry, [&d](const hilbench::VehicleState& v) {
        std::lock_guard lock(d.mutex);
        Impl::Capture* c = d.capture_of(v.bench_id().to_string());
        if (c != nullptr)
          c->vehicle.push_back({seconds(v.stamp_ns()), v.euler_deg(), v.altitude_m()});
      }));
  keep(d.participant.make_reader<hilbench::RcReferencePubSubType>(
      str(topic::kRcReference), telemetry, [&d](const hilbench::RcReference& r) {
        std::lock_guard lock(d.mutex);
        Impl::Capture* c = d.capture_of(r.bench_id().to_string());
        if (c != nullptr)
          c->rc.push_back({seconds(r.stamp_ns()), r.reference_deg(), r.altitude_reference_m()});
      }));
  keep(d.participant.make_reader<hilbench::ControllerStatePubSubType>(
      str(topic::kControllerState), telemetry, [&d](const hilbench::ControllerState& s) {
        std::lock_guard lock(d.mutex);
        Impl::Capture* c = d.capture_of(s.bench_id().to_string());
        if (c != nullptr) {
          c->controller.push_back({seconds(s.stamp_ns()), static_cast<int>(s.failsafe()), s.armed(),
                                   s.error_from_controller(), s.error_deg()});
        }
      }));
  keep(d.participant.make_reader<hilbench::EscStatusPubSubType>(
      str(topic::kEscStatus), telemetry, [&d](const hilbench::EscStatus& e) {
        EscSample s;
        s.t_s = seconds(e.stamp_ns());
        for (std::size_t k = 0; k < 6; ++k) {
          s.command_raw[k] = e.command_raw()[k];
          s.timed_out[k] = e.timed_out()[k];
          s.rpm[k] = e.rpm()[k];
        }
        std::lock_guard lock(d.mutex);
        Impl::Capture* c = d.capture_of(e.bench_id().to_string());
        if (c != nullptr) c->esc.push_back(s);
      }));
  keep(d.participant.make_reader<hilbench::TimingStatisticsPubSubType>(
      str(topic::kTimingStatistics), status, [&d](const hilbench::TimingStatistics& t) {
        std::lock_guard lock(d.mutex);
        Impl::Capture* c = d.capture_of(t.bench_id().to_string());
        if (c == nullptr) return;
        c->realtime.push_back({seconds(t.stamp_ns()), t.wake_max_us() * 1e-3, t.skipped_ticks()});
        for (const hilbench::LoopTiming& l : t.loops()) {
          if (l.loop().to_string() == "closed_loop" &&
              l.quantity().to_string() == "closed_loop_latency" && l.count() > 0) {
            c->latency.push_back({seconds(t.stamp_ns()), l.p99_us() * 1e-3, l.max_us() * 1e-3});
          }
        }
      }));
  keep(d.participant.make_reader<hilbench::EventPubSubType>(
      str(topic::kEvent), str(qos_profile::kEvents), [&d](const hilbench::Event& e) {
        std::lock_guard lock(d.mutex);
        Impl::Capture* c = d.capture_of(e.bench_id().to_string());
        if (c != nullptr)
          c->events.push_back(
              {seconds(e.stamp_ns()), e.code().to_string(), e.message().to_string()});
      }));
}

BenchClient::~BenchClient() = default;

std::vector<BenchAnnouncement> BenchClient::benches(double max_age_s) const {
  std::lock_guard lock(impl_->mutex);
  std::vector<BenchAnnouncement> out;
  const auto now = Clock::now();
  for (const auto& [id, entry] : impl_->heard) {
    BenchAnnouncement b = entry.first;
    b.heard_ago_s = std::chrono::duration<double>(now - entry.second).count();
    if (b.heard_ago_s <= max_age_s) out.push_back(b);
  }
  return out;
}

std::optional<BenchAnnouncement> BenchClient::bench(const std::string& bench_id) const {
  for (const BenchAnnouncement& b : benches(1e9)) {
    if (b.bench_id == bench_id) return b;
  }
  return std::nullopt;
}

std::optional<BenchAnnouncement> BenchClient::wait_for_bench(const std::string& bench_id,
                                                             double timeout_s) const {
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    for (const BenchAnnouncement& b : benches()) {
      if (bench_id.empty() || b.bench_id == bench_id) return b;
    }
    if (Clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

CommandAnswer BenchClient::command(const std::string& bench_id, int kind, const std::string& name,
                                   const std::array<double, 6>& values, const std::string& text,
                                   double timeout_s) {
  Impl& d = *impl_;
  hilbench::Command c;
  std::uint32_t id = 0;
  {
    std::lock_guard lock(d.mutex);
    id = ++d.next_id;
  }
  c.bench_id(bench_id);
  c.sender(d.options.sender);
  c.command_id(id);
  c.kind(static_cast<hilbench::CommandKind>(kind));
  c.name(name);
  c.values(values);
  c.text(text);
  CommandAnswer answer;
  // A reliable writer delivers to the readers it has matched; wait for the bench's reader first.
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (d.commands.matched() == 0 && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!d.commands.write(c)) {
    answer.message = "the command could not be written";
    return answer;
  }
  while (Clock::now() < until) {
    {
      std::lock_guard lock(d.mutex);
      const auto it = d.acks.find(id);
      if (it != d.acks.end()) {
        const hilbench::CommandAck& a = it->second;
        answer.answered = true;
        answer.accepted = a.accepted();
        answer.result = static_cast<int>(a.result());
        answer.bench_time_s = seconds(a.stamp_ns());
        answer.message = a.message().to_string();
        d.acks.erase(it);
        return answer;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  answer.message =
      "no answer from bench '" + bench_id + "' within " + std::to_string(timeout_s) + " s";
  return answer;
}

void BenchClient::start_capture(const std::string& bench_id) {
  std::lock_guard lock(impl_->mutex);
  impl_->captures[bench_id] = Impl::Capture{};
}

void BenchClient::stop_capture(const std::string& bench_id) {
  std::lock_guard lock(impl_->mutex);
  impl_->captures.erase(bench_id);
}

std::vector<RealtimeWindow> BenchClient::realtime_windows(const std::string& bench_id) const {
  std::lock_guard lock(impl_->mutex);
  const Impl::Capture* c = impl_->capture_of(bench_id);
  return c != nullptr ? c->realtime : std::vector<RealtimeWindow>{};
}

RunTelemetry BenchClient::capture(const std::string& bench_id,
                                  const std::vector<double>& reference_breaks_s) const {
  Impl::Capture copy;
  {
    std::lock_guard lock(impl_->mutex);
    const Impl::Capture* c = impl_->capture_of(bench_id);
    if (c != nullptr) copy = *c;
  }
  RunTelemetry t;
  t.esc = std::move(copy.esc);
  t.latency = std::move(copy.latency);
  t.realtime = std::move(copy.realtime);
  t.events = std::move(copy.events);
  std::vector<VehiclePoint>& vehicle = copy.vehicle;
  std::vector<ReferencePoint>& rc = copy.rc;
  std::vector<ControllerPoint>& controller = copy.controller;
  // Best-effort samples may arrive out of order: sort each series by stamp, then join every
  // vehicle_state with the pilot's reference at its stamp (reference_at: between the 50 Hz
  // rc_reference samples) and the newest controller_state at or before it (the bench writes
  // them in the same tick, so they share stamps).
  auto by_time = [](const auto& a, const auto& b) { return a.t_s < b.t_s; };
  std::stable_sort(vehicle.begin(), vehicle.end(), by_time);
  std::stable_sort(rc.begin(), rc.end(), by_time);
  std::stable_sort(controller.begin(), controller.end(), by_time);
  std::stable_sort(t.esc.begin(), t.esc.end(), by_time);
  std::stable_sort(t.latency.begin(), t.latency.end(), by_time);
  std::stable_sort(t.events.begin(), t.events.end(), by_time);
  std::size_t r = 0, c = 0;
  for (const VehiclePoint& v : vehicle) {
    while (c < controller.size() && controller[c].t_s <= v.t_s) ++c;
    AttitudeSample s;
    s.t_s = v.t_s;
    s.angle_deg = v.euler_deg;
    s.altitude_m = v.altitude_m;
    if (const std::optional<ReferencePoint> ref = reference_at(rc, v.t_s, r, reference_breaks_s)) {
      s.reference_deg = ref->reference_deg;
      s.altitude_reference_m = ref->altitude_m;
    } else {
      s.reference_deg = v.euler_deg;  // no reference heard yet: nothing to compare with
      s.altitude_reference_m = v.altitude_m;
    }
    if (c > 0) {
      const ControllerPoint& k = controller[c - 1];
      s.failsafe = k.failsafe;
      s.fc_armed = k.armed;
      // The controller's own error only from the sample of this very tick (same stamp).
      if (k.error_from_controller && k.t_s == v.t_s) {
        s.controller_error_deg = k.error_deg;
        s.has_controller_error = true;
      }
    }
    t.attitude.push_back(s);
  }
  return t;
}

std::optional<double> BenchClient::event_time(const std::string& bench_id, const std::string& code,
                                              const std::string& message_prefix,
                                              double from_s) const {
  std::lock_guard lock(impl_->mutex);
  const Impl::Capture* c = impl_->capture_of(bench_id);
  if (c == nullptr) return std::nullopt;
  std::optional<double> found;
  for (const EventSample& e : c->events) {
    if (e.code == code && e.t_s >= from_s && e.message.rfind(message_prefix, 0) == 0) {
      if (!found || e.t_s < *found) found = e.t_s;
    }
  }
  return found;
}

std::uint64_t BenchClient::vehicle_samples(const std::string& bench_id) const {
  std::lock_guard lock(impl_->mutex);
  const Impl::Capture* c = impl_->capture_of(bench_id);
  return c == nullptr ? 0 : c->vehicle.size();
}

}  // namespace hilbench::server::campaign
