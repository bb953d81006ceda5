// `hilbench monitor`: a DDS subscriber of the bench's telemetry. A live terminal view (per axis
// angle, reference and error; rotor commands and rpm; loop timing; bus load; flight-controller
// state; the last events), or --csv: one line per vehicle_state sample on stdout. --bench ID
// shows one bench of a shared domain (default: the first bench heard).
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "commands.hpp"
#include "hilbench/dds/participant.hpp"
#include "hilbench/dds/topics.hpp"
#include "hilbench/dds_types/BenchStatusPubSubTypes.h"
#include "hilbench/dds_types/BusStatisticsPubSubTypes.h"
#include "hilbench/dds_types/ControllerStatePubSubTypes.h"
#include "hilbench/dds_types/EscStatusPubSubTypes.h"
#include "hilbench/dds_types/EventPubSubTypes.h"
#include "hilbench/dds_types/RcReferencePubSubTypes.h"
#include "hilbench/dds_types/TimingStatisticsPubSubTypes.h"
#include "hilbench/dds_types/VehicleStatePubSubTypes.h"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/dds_security_config.hpp"

namespace hilbench::server {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

std::string str(std::string_view s) { return std::string(s); }

/// The latest of everything, guarded by one mutex (reader threads write, the view reads).
struct MonitorState {
  std::mutex mutex;
  std::string bench;  ///< the bench shown
  bool fixed_bench = false;
  hilbench::VehicleState vehicle;
  hilbench::RcReference rc;
  hilbench::EscStatus esc;
  hilbench::TimingStatistics timing;
  hilbench::BusStatistics bus;
  hilbench::BenchStatus status;
  hilbench::ControllerState controller;
  bool have_vehicle = false, have_rc = false, have_esc = false, have_timing = false,
       have_bus = false, have_status = false, have_controller = false;
  std::uint64_t vehicle_samples = 0;
  std::deque<std::string> events;

  /// True when the sample is from the bench shown (the first heard unless --bench).
  bool mine(const std::string& id) {
    if (bench.empty() && !fixed_bench) bench = id;
    return id == bench;
  }
};

void render(MonitorState& m) {
  std::lock_guard lock(m.mutex);
  std::printf("\x1b[H\x1b[2J");
  std::printf("hilbench monitor  bench %s", m.bench.empty() ? "(none heard yet)" : m.bench.c_str());
  if (m.have_status) {
    static const char* kStates[] = {"STARTING", "RUNNING", "PAUSED", "STOPPED", "FAULT"};
    const int st = static_cast<int>(m.status.state());
    std::printf("  %s  bus %s  t %.1f s  %s  %s  FC %s\n", st >= 0 && st < 5 ? kStates[st] : "?",
                m.status.bus().c_str(), m.status.sim_time_s(),
                m.status.armed() ? "ARM switch on" : "arm switch off",
                m.status.recording() ? ("recording " + std::string(m.status.run_folder())).c_str()
                                     : "not recording",
                m.status.flight_controller_seen() ? "flying" : "not seen");
  } else {
    std::printf("\n");
  }
  static const char* kAxes[] = {"pitch", "roll", "yaw"};
  std::printf("\n  axis      angle [deg]   reference [deg]   error [deg]\n");
  for (int i = 0; i < 3; ++i) {
    const double a = m.have_vehicle ? m.vehicle.euler_deg()[i] : NAN;
    const double r = m.have_rc ? m.rc.reference_deg()[i] : NAN;
    double e = a - r;
    if (i == 2) e = std::remainder(e, 360.0);
    std::printf("  %-6s %12.3f %15.3f %15.3f\n", kAxes[i], a, r, e);
  }
  if (m.have_vehicle) {
    std::printf("  altitude %.3f m (reference %.3f m)%s\n", m.vehicle.altitude_m(),
                m.have_rc ? m.rc.altitude_reference_m() : NAN,
                m.vehicle.on_ground() ? ", on ground" : "");
  }
  if (m.have_esc) {
    std::printf("\n  rotor       1       2       3       4       5       6\n  command");
    for (int k = 0; k < 6; ++k) std::printf(" %7d", static_cast<int>(m.esc.command_raw()[k]));
    std::printf("\n  rpm    ");
    for (int k = 0; k < 6; ++k) std::printf(" %7.0f", m.esc.rpm()[k]);
    std::printf("\n  timeout");
    for (int k = 0; k < 6; ++k) std::printf(" %7s", m.esc.timed_out()[k] ? "YES" : "-");
    std::printf("\n  battery %.2f V\n", m.esc.voltage_v());
  }
  if (m.have_timing) {
    std::printf(
        "\n  loop %s: wake-up p50 %.1f us  p99 %.1f us  max %.1f us; step p99 %.1f us; "
        "%llu overruns\n  %s\n",
        m.timing.loop_name().c_str(), m.timing.wake_p50_us(), m.timing.wake_p99_us(),
        m.timing.wake_max_us(), m.timing.step_p99_us(),
        static_cast<unsigned long long>(m.timing.overruns()), m.timing.realtime_applied().c_str());
  }
  if (m.have_bus) {
    std::printf("\n  bus %s: %.0f frames/s, %.0f B/s, load %.1f %%, %llu error frames\n",
                m.bus.transport().c_str(), m.bus.frames_per_s(), m.bus.bytes_per_s(),
                m.bus.bus_load_percent(), static_cast<unsigned long long>(m.bus.error_frames()));
    for (std::size_t i = 0; i < m.bus.message_types().size() && i < 6; ++i) {
      const hilbench::MessageTypeLoad& t = m.bus.message_types()[i];
      std::printf("    %-45s %8.1f frames/s\n", t.type_name().c_str(), t.frames_per_s());
    }
  }
  if (m.have_controller) {
    static const char* kFailsafe[] = {"none", "IMU silent", "RC failsafe"};
    const int f = static_cast<int>(m.controller.failsafe());
    std::printf("\n  flight controller node %d: %s, failsafe %s, loop p99 %.1f us\n",
                static_cast<int>(m.controller.node_id()),
                m.controller.armed() ? "armed" : "disarmed", f >= 0 && f < 3 ? kFailsafe[f] : "?",
                m.controller.loop_p99_us());
  }
  if (!m.events.empty()) {
    std::printf("\n  events:\n");
    for (const std::string& e : m.events) std::printf("    %s\n", e.c_str());
  }
  std::fflush(stdout);
}

}  // namespace

int run_monitor_command(const CommonOptions& common, const MonitorOptions& options) {
  const BenchConfig config =
      build_bench_config(load_config(common.config_dir, common.overlays, common.assignments));
  namespace fs = std::filesystem;
  fs::path profiles = options.profiles_file.empty() ? fs::path(config.dds.profiles_file)
                                                    : fs::path(options.profiles_file);
  if (profiles.is_relative() && options.profiles_file.empty())
    profiles = fs::path(common.config_dir) / profiles;
  dds::DdsParticipant participant(config.dds.domain_id, profiles.string(),
                                  config.dds.participant_profile,
                                  dds_participant_options(config.dds, common.config_dir));
  MonitorState m;
  m.bench = options.bench_id;
  m.fixed_bench = !options.bench_id.empty();
  const bool csv = options.csv;
  std::uint64_t csv_rows = 0;
  if (csv) {
    std::printf(
        "bench_id,stamp_s,tick,pitch_deg,roll_deg,yaw_deg,ref_pitch_deg,ref_roll_deg,ref_yaw_"
        "deg,altitude_m,ref_altitude_m,on_ground\n");
    std::fflush(stdout);
  }
  using namespace hilbench::dds;
  const std::string telemetry = str(qos_profile::kTelemetry);
  auto vehicle = participant.make_reader<hilbench::VehicleStatePubSubType>(
      str(topic::kVehicleState), telemetry, [&](const hilbench::VehicleState& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        m.vehicle = v;
        m.have_vehicle = true;
        ++m.vehicle_samples;
        if (csv) {
          const auto& r = m.rc;
          std::printf("%s,%.6f,%llu,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%d\n",
                      v.bench_id().c_str(), static_cast<double>(v.stamp_ns()) * 1e-9,
                      static_cast<unsigned long long>(v.tick()), v.euler_deg()[0], v.euler_deg()[1],
                      v.euler_deg()[2], m.have_rc ? r.reference_deg()[0] : NAN,
                      m.have_rc ? r.reference_deg()[1] : NAN,
                      m.have_rc ? r.reference_deg()[2] : NAN, v.altitude_m(),
                      m.have_rc ? r.altitude_reference_m() : NAN, v.on_ground() ? 1 : 0);
          ++csv_rows;
        }
      });
  auto rc = participant.make_reader<hilbench::RcReferencePubSubType>(
      str(topic::kRcReference), telemetry, [&](const hilbench::RcReference& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        m.rc = v;
        m.have_rc = true;
      });
  auto esc = participant.make_reader<hilbench::EscStatusPubSubType>(
      str(topic::kEscStatus), telemetry, [&](const hilbench::EscStatus& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        m.esc = v;
        m.have_esc = true;
      });
  auto controller = participant.make_reader<hilbench::ControllerStatePubSubType>(
      str(topic::kControllerState), telemetry, [&](const hilbench::ControllerState& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        m.controller = v;
        m.have_controller = true;
      });
  const std::string status_qos = str(qos_profile::kStatus);
  auto timing = participant.make_reader<hilbench::TimingStatisticsPubSubType>(
      str(topic::kTimingStatistics), status_qos, [&](const hilbench::TimingStatistics& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        m.timing = v;
        m.have_timing = true;
      });
  auto bus = participant.make_reader<hilbench::BusStatisticsPubSubType>(
      str(topic::kBusStatistics), status_qos, [&](const hilbench::BusStatistics& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        m.bus = v;
        m.have_bus = true;
      });
  auto status = participant.make_reader<hilbench::BenchStatusPubSubType>(
      str(topic::kBenchStatus), status_qos, [&](const hilbench::BenchStatus& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        m.status = v;
        m.have_status = true;
      });
  auto events = participant.make_reader<hilbench::EventPubSubType>(
      str(topic::kEvent), str(qos_profile::kEvents), [&](const hilbench::Event& v) {
        std::lock_guard lock(m.mutex);
        if (!m.mine(v.bench_id().to_string())) return;
        char line[400];
        std::snprintf(line, sizeof line, "[%8.3f s] %s: %s",
                      static_cast<double>(v.stamp_ns()) * 1e-9, v.code().c_str(),
                      v.message().c_str());
        m.events.push_back(line);
        if (csv) std::fprintf(stderr, "event %s\n", line);
        if (m.events.size() > 6) m.events.pop_front();
      });

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (options.duration_s > 0.0 && std::chrono::steady_clock::now() - start >
                                        std::chrono::duration<double>(options.duration_s)) {
      break;
    }
    if (!csv) render(m);
    std::this_thread::sleep_for(std::chrono::milliseconds(csv ? 50 : 500));
    if (csv) std::fflush(stdout);
  }
  std::lock_guard lock(m.mutex);
  std::fprintf(stderr, "hilbench monitor: %llu vehicle_state samples from bench %s\n",
               static_cast<unsigned long long>(m.vehicle_samples),
               m.bench.empty() ? "(none)" : m.bench.c_str());
  return m.vehicle_samples > 0 ? 0 : 3;
}

}  // namespace hilbench::server
