#pragma once
// What `hilbench serve` and `hilbench run` share: the configuration loaded and checked, the CAN
// transport opened, the bench server built with its DDS front end, and the run's summary lines.
#include <boost/asio/io_context.hpp>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hilbench/can/transport.hpp"
#include "hilbench/server/bench_server.hpp"
#include "hilbench/server/dds_bench_bridge.hpp"

namespace hilbench::server {

struct BenchSessionOptions {
  std::string bus;
  std::string bench_id;  ///< "" = dds.bench_id
  bool record = true;    ///< AND recording.enabled
  bool dds = true;
  std::string command_line;
};

struct BenchSession {
  /// Throws ConfigError (bad configuration) or std::runtime_error (transport, DDS, run folder).
  BenchSession(const CommonOptions& common, const BenchSessionOptions& options);
  ~BenchSession();

  ConfigTree tree;
  BenchConfig config;
  boost::asio::io_context io;
  std::unique_ptr<can::Transport> transport;
  std::unique_ptr<BenchServer> server;
  std::unique_ptr<DdsBenchBridge> dds;
  std::string profiles_path;
};

/// What hexa-fc is given to read the bench's own configuration (its firmware parameters): the
/// command line's --config-dir, each --overlay and each --set.
std::vector<std::string> hexa_fc_config_arguments(const CommonOptions& common);

/// Prints the scheduling outcome: one line, and each warning on its own line.
void print_scheduling(const char* who, const plant::SchedulingOutcome& outcome);

}  // namespace hilbench::server
