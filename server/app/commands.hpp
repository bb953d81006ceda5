#pragma once
// The subcommands of the hilbench executable.
#include <string>
#include <vector>

namespace hilbench::server {

struct CommonOptions {
  std::string config_dir = HILBENCH_DEFAULT_CONFIG_DIR;
  std::vector<std::string> assignments;  ///< --set key=value
};

struct SimOptions {
  std::string campaign_file;
  std::string out_dir = "runs/latest";
  std::vector<std::string> only_runs;
  bool no_plots = false;
};

struct AnalyzeOptions {
  bool json = false;
  int delta_steps = 33;
  bool no_actuator_lag = false;
};

struct ConfigOptions {
  bool list_keys = false;
};

int run_sim_command(const CommonOptions& common, const SimOptions& options);
int run_analyze_command(const CommonOptions& common, const AnalyzeOptions& options);
int run_config_command(const CommonOptions& common, const ConfigOptions& options);

}  // namespace hilbench::server
