#include "bench_session.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "hilbench/can/transport/factory.hpp"
#include "hilbench/server/dds_security_config.hpp"

namespace hilbench::server {

BenchSession::BenchSession(const CommonOptions& common, const BenchSessionOptions& options)
    : tree(load_config(common.config_dir, common.overlays, common.assignments)),
      config(build_bench_config(tree)) {
  if (!options.bench_id.empty()) {
    tree.apply_assignment("dds.bench_id=" + options.bench_id, "--bench-id");
    config = build_bench_config(tree);
  }
  if (options.bus.rfind("inproc", 0) == 0) {
    throw ConfigError("--bus " + options.bus +
                      ": the in-process bus exists only inside `hilbench sim`; between processes "
                      "use socketcan:IFACE or mcast:BUS");
  }
  transport = can::open_transport(io, options.bus);
  if (config.can.fd && !transport->supports_fd()) {
    throw ConfigError("can.fd is true but " + can::can_fd_unsupported_reason(*transport));
  }
  RecordingSettings recording;
  recording.enabled = options.record && config.recording.enabled;
  recording.base_dir = config.recording.dir;
  recording.bench_id = config.dds.bench_id;
  recording.bus = options.bus;
  for (const std::string& key : config_keys()) {
    recording.config_lines.push_back(key + ": " + config_value_text(config, key));
  }
  recording.meta = {{"command_line", options.command_line}, {"software_version", "0.1.0"}};
  server = std::make_unique<BenchServer>(config, tree, io, *transport, recording);
  if (options.dds) {
    namespace fs = std::filesystem;
    fs::path p = config.dds.profiles_file;
    if (p.is_relative()) p = fs::path(common.config_dir) / p;
    profiles_path = p.string();
    dds = std::make_unique<DdsBenchBridge>(*server, config, profiles_path, options.bus,
                                           dds_participant_options(config.dds, common.config_dir));
    server->add_observer(dds.get());
  }
}

BenchSession::~BenchSession() {
  if (dds) {
    dds->publish_stopped();
    // The last status is reliable but its writer goes away next: give the readers' ACKNACK a
    // moment (loopback round trips take well under a millisecond; 200 ms covers a loaded host).
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  dds.reset();
  server.reset();
  if (transport) transport->close();
}

std::vector<std::string> hexa_fc_config_arguments(const CommonOptions& common) {
  std::vector<std::string> args = {"--config-dir", common.config_dir};
  for (const std::string& f : common.overlays) args.insert(args.end(), {"--overlay", f});
  for (const std::string& s : common.assignments) args.insert(args.end(), {"--set", s});
  return args;
}

void print_scheduling(const char* who, const plant::SchedulingOutcome& outcome) {
  std::fprintf(stderr, "%s: real-time thread: %s\n", who, outcome.summary().c_str());
  for (const std::string& w : outcome.warnings)
    std::fprintf(stderr, "%s: warning: %s\n", who, w.c_str());
}

}  // namespace hilbench::server
