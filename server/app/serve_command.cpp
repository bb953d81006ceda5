// `hilbench serve`: the bench server. The vehicle (plant, sensors, DroneCAN nodes) runs in real
// time on the CAN transport; telemetry goes out over DDS and commands come in over DDS
// (hilbench/command, answered on hilbench/command_ack); every run records into a run folder.
// Ends on SHUTDOWN, SIGINT/SIGTERM or after --duration. --lockstep (realtime.lockstep): bench time
// moves only by ADVANCE commands, as fast as the CPU and the flight controller allow
// (docs/realtime-bench.md, "Lockstep benches").
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "bench_session.hpp"
#include "commands.hpp"
#include "owned_flight_controller.hpp"

namespace hilbench::server {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

}  // namespace

int run_serve_command(const CommonOptions& common_options, const ServeOptions& options) {
  CommonOptions common = common_options;
  if (options.lockstep) common.assignments.push_back("realtime.lockstep=true");
  BenchSessionOptions o;
  o.bus = options.bus;
  o.bench_id = options.bench_id;
  o.record = !options.no_record;
  o.dds = !options.no_dds;
  o.command_line = "hilbench serve --bus " + options.bus + (options.lockstep ? " --lockstep" : "") +
                   (options.fc_program.empty() ? "" : " --fc " + options.fc_program);
  // Declared before the session so that it outlives the bench server holding a pointer to it.
  std::unique_ptr<OwnedFlightController> fc;
  BenchSession session(common, o);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(
      stderr, "hilbench serve: bench %s%s on %s, DDS %s%s\n", session.config.dds.bench_id.c_str(),
      session.config.realtime.lockstep ? " (lockstep: bench time moves by ADVANCE)" : "",
      session.transport->name().c_str(),
      options.no_dds
          ? "off"
          : ("domain " + std::to_string(session.config.dds.domain_id) + " (" +
             session.profiles_path + ", profile " + session.config.dds.participant_profile + ")")
                .c_str(),
      options.duration_s > 0 ? (", for " + std::to_string(options.duration_s) + " s").c_str() : "");
  // The flight controller this bench owns, if any (--fc): hexa-fc gets the bench's own
  // configuration, as `hilbench run` gives it; any other program only the bus.
  if (!options.fc_program.empty()) {
    // "hexa-fc" alone is the one built with this hilbench.
    const std::string program =
        options.fc_program == "hexa-fc" ? std::string(HILBENCH_FC_EXECUTABLE) : options.fc_program;
    std::vector<std::string> argv = {program, "--bus", options.bus};
    const bool hexa_fc = std::filesystem::path(program).filename() == "hexa-fc";
    if (hexa_fc) {
      const std::vector<std::string> config = hexa_fc_config_arguments(common);
      argv.insert(argv.end(), config.begin(), config.end());
    }
    fc = std::make_unique<OwnedFlightController>(argv, hexa_fc);
    const std::string failure = fc->restart({});
    if (!failure.empty()) {
      std::fprintf(stderr, "hilbench serve: error: --fc %s: %s\n", options.fc_program.c_str(),
                   failure.c_str());
      return 1;
    }
    std::fprintf(stderr, "hilbench serve: owns flight controller %s\n", fc->describe().c_str());
    session.server->set_flight_controller_host(fc.get());
  }
  session.server->run(g_stop, options.duration_s, [](const plant::SchedulingOutcome& s) {
    print_scheduling("hilbench serve", s);
  });
  const nlohmann::json summary = session.server->summary();
  std::printf("%s\n", summary.dump(2).c_str());
  if (!options.summary_file.empty()) {
    std::ofstream(options.summary_file) << summary.dump(2) << '\n';
  }
  return 0;
}

}  // namespace hilbench::server
