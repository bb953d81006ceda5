// `hilbench run`: the bench's main job in one command. Brings the bench up on socketcan:vcan0
// when the kernel has vcan (creating vcan0 when root), else on mcast:0, and says which and why;
// starts the bench server (DDS telemetry, a run folder) and the flight controller process
// (hexa-fc, or --fc PROGRAM); flies the default mission (take-off, hover, a step on each axis,
// land, disarm) once the flight controller has taken over; prints a summary; ends by itself and
// leaves no process behind (the flight controller is stopped on every exit path, also Ctrl-C,
// and dies with hilbench even on kill -9: PR_SET_PDEATHSIG).
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include "bench_session.hpp"
#include "child_process.hpp"
#include "commands.hpp"
#include "hilbench/server/bus_choice.hpp"
#include "hilbench/server/reference_program.hpp"

namespace hilbench::server {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

/// Per mission phase: true attitude error against the pilot's reference, from 1 s after the
/// phase began (a step's transient is not tracking error), and the peak error over the phase.
struct PhaseErrors {
  std::string name;
  double start_s = -1.0;
  std::array<double, 3> peak_deg{};
  std::array<double, 3> settled_max_deg{};
  std::array<double, 3> settled_sum_sq{};
  std::uint64_t settled_samples = 0;
  double max_altitude_error_m = 0.0;
};

class MissionObserver final : public BenchObserver {
 public:
  explicit MissionObserver(const Mission& mission) {
    for (std::size_t k = 0; k < mission.count; ++k) {
      phases_.push_back({std::string(mission.points[k].phase.data()), -1.0, {}, {}, {}, 0, 0.0});
    }
  }
  void on_telemetry(const TelemetrySample& s) override {
    fc_seen_.store(s.flight_controller_seen);
    last_phase_.store(s.mission_phase);
    if (s.mission_phase < 0 || s.paused) return;
    PhaseErrors& p = phases_[static_cast<std::size_t>(s.mission_phase)];
    const double t = static_cast<double>(s.sim_ns) * 1e-9;
    if (p.start_s < 0.0) p.start_s = t;
    for (std::size_t i = 0; i < 3; ++i) {
      double e = s.euler_deg[i] - s.reference_deg[i];
      if (i == 2) e = std::remainder(e, 360.0);
      p.peak_deg[i] = std::max(p.peak_deg[i], std::abs(e));
      if (t >= p.start_s + 1.0) {
        p.settled_max_deg[i] = std::max(p.settled_max_deg[i], std::abs(e));
        p.settled_sum_sq[i] += e * e;
      }
    }
    if (t >= p.start_s + 1.0) ++p.settled_samples;
    p.max_altitude_error_m =
        std::max(p.max_altitude_error_m, std::abs(s.altitude_reference_m + s.position_ned_m[2]));
  }
  void on_event(const BenchEvent& e) override {
    const std::string code(text_of(e.code));
    const double t = static_cast<double>(e.sim_ns) * 1e-9;
    std::fprintf(stderr, "hilbench run: [%8.3f s] %s: %s\n", t, code.c_str(),
                 std::string(text_of(e.message)).c_str());
    // The flight controller's first failsafe and first disarm, for abandoned(). (Pump thread;
    // read after the bench's threads ended.)
    const int phase = last_phase_.load();
    Ending& first = code == "fc_failsafe" ? failsafe_ : disarm_;
    if ((code == "fc_failsafe" || code == "fc_disarmed") && phase >= 0 && first.time_s < 0.0) {
      first = {t, phases_[static_cast<std::size_t>(phase)].name};
    }
  }
  /// Why the flight controller gave the mission up ("" if it did not): a failsafe, or a disarm
  /// more than 0.1 s before the mission's own (the last phase; the telemetry that shows it can
  /// lag the RC frame that disarms by a few ms).
  std::string abandoned() const {
    const double end_s = phases_.back().start_s;
    const bool early_disarm =
        disarm_.time_s >= 0.0 && (end_s < 0.0 || disarm_.time_s < end_s - 0.1);
    if (failsafe_.time_s < 0.0 && !early_disarm) return "";
    char text[200];
    if (failsafe_.time_s >= 0.0 && disarm_.time_s >= 0.0) {
      std::snprintf(text, sizeof text,
                    "disarmed at %.3f s in phase %s, failsafe reported at %.3f s", disarm_.time_s,
                    disarm_.phase.c_str(), failsafe_.time_s);
    } else {
      const Ending& e = failsafe_.time_s >= 0.0 ? failsafe_ : disarm_;
      std::snprintf(text, sizeof text, "%s at %.3f s in phase %s",
                    failsafe_.time_s >= 0.0 ? "failsafe" : "disarmed", e.time_s, e.phase.c_str());
    }
    return text;
  }
  bool fc_seen() const { return fc_seen_.load(); }
  int phase() const { return last_phase_.load(); }
  const std::vector<PhaseErrors>& phases() const { return phases_; }

 private:
  struct Ending {
    double time_s = -1.0;
    std::string phase;
  };
  std::vector<PhaseErrors> phases_;
  Ending failsafe_, disarm_;
  std::atomic<bool> fc_seen_{false};
  std::atomic<int> last_phase_{-1};
};

CommandReply send(BenchServer& server, CommandKindCode kind, std::array<double, 6> values = {},
                  const std::string& text = "") {
  CommandRequest r;
  r.id = server.next_command_id();
  r.kind = static_cast<int>(kind);
  r.values = values;
  r.text = text;
  return server.command(r);
}

}  // namespace

int run_run_command(const CommonOptions& common_in, const RunOptions& options) {
  const BusChoice bus = options.bus.empty() ? choose_bus() : BusChoice{options.bus, "--bus"};
  std::fprintf(stderr, "hilbench run: bus %s (%s)\n", bus.bus.c_str(), bus.reason.c_str());
  CommonOptions common = common_in;
  common.overlays.insert(common.overlays.begin(), common.config_dir + "/overlays/run-mission.yaml");

  BenchSessionOptions o;
  o.bus = bus.bus;
  o.record = true;
  o.command_line = "hilbench run";
  BenchSession session(common, o);
  BenchServer& server = *session.server;
  const Mission mission = default_mission(options.altitude_m, options.step_deg);
  MissionObserver observer(mission);
  server.add_observer(&observer);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // On the ground, holding level, until the flight controller has taken over.
  send(server, CommandKindCode::kSetReference, {0, 0, 0, 0, 0, 0});
  const double limit_s = mission.duration_s() + options.wait_for_fc_s + 10.0;
  std::thread bench([&] {
    server.run(g_stop, limit_s,
               [](const plant::SchedulingOutcome& s) { print_scheduling("hilbench run", s); });
  });

  std::unique_ptr<ChildProcess> fc;
  int status = 0;
  std::string folder;
  try {
    for (int i = 0; i < 200 && server.pump().recording_path().empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    folder = server.pump().recording_path();
    // hexa-fc reads the bench's own configuration (its firmware parameters); any other flight
    // controller gets only the bus and brings its own parameters.
    std::vector<std::string> argv = {options.fc_program, "--bus", bus.bus};
    if (options.fc_program == HILBENCH_FC_EXECUTABLE) {
      const std::vector<std::string> config = hexa_fc_config_arguments(common);
      argv.insert(argv.end(), config.begin(), config.end());
    }
    const std::string fc_log = folder.empty() ? "" : folder + "/flight-controller.log";
    fc = std::make_unique<ChildProcess>(argv, fc_log);
    std::fprintf(stderr, "hilbench run: flight controller %s (pid %d), log %s\n",
                 options.fc_program.c_str(), static_cast<int>(fc->pid()), fc_log.c_str());

    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(options.wait_for_fc_s);
    while (!g_stop && !observer.fc_seen() && std::chrono::steady_clock::now() < deadline &&
           fc->running()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!observer.fc_seen()) {
      std::fprintf(stderr, "hilbench run: error: the flight controller %s within %g s\n",
                   fc->running() ? "did not command the ESCs" : "exited", options.wait_for_fc_s);
      status = 1;
    } else if (!g_stop) {
      const CommandReply r = send(server, CommandKindCode::kSetRcProfile, {}, "mission");
      std::fprintf(stderr, "hilbench run: flying the default mission (%.0f s)%s\n",
                   mission.duration_s(), r.pending ? "" : (": " + r.message).c_str());
      const int last = static_cast<int>(mission.count) - 1;
      int shown = -2;
      while (!g_stop && !server.bench().shutdown_requested()) {
        const int phase = observer.phase();
        if (phase != shown && phase >= 0) {
          std::fprintf(stderr, "hilbench run: phase %s\n", observer.phases()[phase].name.c_str());
          shown = phase;
        }
        if (phase == last) {
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          break;
        }
        if (!fc->running()) {
          std::fprintf(stderr, "hilbench run: error: the flight controller exited mid-mission\n");
          status = 1;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilbench run: error: %s\n", e.what());
    status = 1;
  }
  const bool interrupted = g_stop.load();
  const std::string fc_end = fc ? fc->stop() : "not started";
  send(server, CommandKindCode::kShutdown);
  g_stop.store(true);
  bench.join();
  if (interrupted && status == 0) {
    std::fprintf(stderr, "hilbench run: interrupted\n");
    status = 130;
  }

  const nlohmann::json s = server.summary();
  std::printf("\nhilbench run on %s: flight controller %s\n", bus.bus.c_str(), fc_end.c_str());
  std::printf("%-12s %28s %28s %9s\n", "phase", "peak |error| pitch/roll/yaw",
              "settled max |error|", "alt err");
  for (const PhaseErrors& p : observer.phases()) {
    if (p.start_s < 0.0) continue;
    std::printf("%-12s %8.2f %8.2f %8.2f deg  %8.3f %8.3f %8.3f deg %7.3f m\n", p.name.c_str(),
                p.peak_deg[0], p.peak_deg[1], p.peak_deg[2], p.settled_max_deg[0],
                p.settled_max_deg[1], p.settled_max_deg[2], p.max_altitude_error_m);
  }
  const nlohmann::json& t = s["timing"];
  std::printf(
      "timing: %llu ticks, wake-up latency p50 %.1f us, p99 %.1f us, max %.1f us; step p99 "
      "%.1f us; %llu overruns\n",
      t["ticks"].get<unsigned long long>(), t["wake_p50_us"].get<double>(),
      t["wake_p99_us"].get<double>(), t["wake_max_us"].get<double>(),
      t["step_p99_us"].get<double>(), t["overruns"].get<unsigned long long>());
  std::printf("          %s\n", t["scheduling"].get<std::string>().c_str());
  const nlohmann::json& b = s["bus"];
  std::printf("bus: %.0f frames/s, %.0f bytes/s, load %.1f %% of 1 Mbit/s (peak %.1f %%)\n",
              b["frames_per_s"].get<double>(), b["bytes_per_s"].get<double>(),
              b["load_percent"].get<double>(), b["peak_load_percent"].get<double>());
  std::printf("ESC command timeouts: %llu; lost control: %s\n",
              s["esc_timeouts"].get<unsigned long long>(),
              s["diverged"].get<bool>() ? "YES" : "no");
  const std::string abandoned = observer.abandoned();
  std::string verdict = "flown";
  if (!abandoned.empty()) {
    verdict = "ABANDONED by the flight controller: ";
    verdict += abandoned;
  }
  std::printf("mission: %s\n", verdict.c_str());
  std::printf("run folder: %s\n", server.run_folder().c_str());
  if (s["diverged"].get<bool>() || !abandoned.empty()) status = status == 0 ? 1 : status;
  return status;
}

}  // namespace hilbench::server
