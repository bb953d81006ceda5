#pragma once
// The subcommands of the hilbench executable.
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace hilbench::server {

struct CommonOptions {
  std::string config_dir = HILBENCH_DEFAULT_CONFIG_DIR;
  std::vector<std::string> assignments;  ///< --set key=value
  std::vector<std::string> overlays;     ///< --overlay FILE (vehicle and config commands)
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

struct VehicleOptions {
  std::string bus = "mcast:0";
  double duration_s = 0.0;  ///< 0: bench.duration_s
  double wait_for_fc_s = 30.0;
  std::string summary_file;  ///< JSON summary
};

struct CanDumpOptions {
  std::string bus;
  std::string log_file;
  bool json = false;
  double duration_s = 0.0;  ///< live bus: stop after this long (0: until interrupted)
  std::string stats_file;   ///< per-type statistics and drop counters as JSON
  std::string record_file;  ///< live bus: also write every frame in candump -L format
  bool quiet = false;       ///< no per-transfer lines (with --record / --stats)
};

/// `hilbench can busload LOG` (can_busload_command.cpp).
struct CanBusloadOptions {
  std::string log_file;
  double bitrate_bps = 1e6;
  double data_bitrate_bps = 0.0;  ///< 0: bitrate_bps
  std::string stuffing = "exact";
  std::string brs = "log";  ///< CAN FD: log (the line's FD flags), on, off
  double window_s = 1.0;
  std::string interface;  ///< "" = the log's only interface
  bool json = false;
};

/// `hilbench can bridge` (can_bridge_command.cpp).
struct CanBridgeOptions {
  std::string vehicle_bus;
  std::string fc_bus;
  double bitrate_bps = 1e6;
  double data_bitrate_bps = 0.0;  ///< 0: bitrate_bps (no bit-rate switch)
  std::string stuffing = "exact";
  int queue_capacity = 64;
  double duration_s = 0.0;
  std::string summary_file;
  int fifo_priority = 70;
};

struct ServeOptions {
  std::string bus = "mcast:0";
  std::string bench_id;     ///< "" = dds.bench_id
  double duration_s = 0.0;  ///< 0: until SHUTDOWN or a signal
  bool no_record = false;
  bool no_dds = false;  ///< no DDS participant (the latency baseline without telemetry)
  std::string summary_file;
  bool lockstep = false;   ///< realtime.lockstep=true: bench time moves only by ADVANCE
  std::string fc_program;  ///< "" = none; else the flight controller this bench owns
};

struct RunOptions {
  std::string bus;  ///< "" = choose (vcan0, else mcast:0)
  std::string fc_program = HILBENCH_FC_EXECUTABLE;
  double wait_for_fc_s = 20.0;
  double altitude_m = 2.0;
  double step_deg = 5.0;
};

struct MonitorOptions {
  std::string bench_id;
  bool csv = false;
  double duration_s = 0.0;    ///< 0: until interrupted
  std::string profiles_file;  ///< "" = dds.profiles_file of the configuration
};

/// `hilbench timing report RUN` (timing/timing_report.cpp, timing/timing_baseline.cpp).
struct TimingReportOptions {
  std::string run;      ///< a run folder, or .../latest: the newest run folder there
  std::string out_dir;  ///< "" = RUN/timing
  bool no_plots = false;
};

/// `hilbench timing baseline` (timing/timing_report.cpp, timing/timing_baseline.cpp).
struct TimingBaselineOptions {
  double duration_s = 60.0;
  std::string bus;      ///< "" = choose as `hilbench run` does (vcan0, else mcast:0)
  std::string out_dir;  ///< "" = the bench's run folder
  bool sequential = false;
  bool require_target = false;  ///< exit status 3 when the target is missed
};

/// `hilbench campaign validate|list|show|run` (campaign_command.cpp).
struct CampaignOptions {
  std::string file;  ///< the campaign file (list: a directory, default CONFIG/campaigns)
  std::vector<std::string> bench_ids;
  bool lockstep = false;
  std::string out_dir;  ///< "" = runs/campaign-<name>-<UTC time>
  double bench_wait_s = 20.0;
  bool no_plots = false;
  double max_lateness_ms = 10.0;  ///< real time: a run the bench fell behind in is run again
  int realtime_reruns = 3;
};

int run_sim_command(const CommonOptions& common, const SimOptions& options);
int run_analyze_command(const CommonOptions& common, const AnalyzeOptions& options);
int run_config_command(const CommonOptions& common, const ConfigOptions& options);
int run_vehicle_command(const CommonOptions& common, const VehicleOptions& options);
int run_can_dump_command(const CanDumpOptions& options);
/// Registers `can busload` under can_cmd (its options fill options).
CLI::App* add_can_busload_command(CLI::App& can_cmd, CanBusloadOptions& options);
int run_can_busload_command(const CanBusloadOptions& options);
CLI::App* add_can_bridge_command(CLI::App& can_cmd, CanBridgeOptions& options);
int run_can_bridge_command(const CanBridgeOptions& options);
int run_serve_command(const CommonOptions& common, const ServeOptions& options);
int run_run_command(const CommonOptions& common, const RunOptions& options);
int run_monitor_command(const CommonOptions& common, const MonitorOptions& options);
int run_campaign_validate_command(const CommonOptions& common, const CampaignOptions& options);
int run_campaign_list_command(const CommonOptions& common, const CampaignOptions& options);
int run_campaign_show_command(const CommonOptions& common, const CampaignOptions& options);
int run_campaign_run_command(const CommonOptions& common, const CampaignOptions& options);
int run_timing_report_command(const TimingReportOptions& options);
int run_timing_baseline_command(const CommonOptions& common, const TimingBaselineOptions& options);

}  // namespace hilbench::server
