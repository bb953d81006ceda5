// `hilbench analyze`: the sampled-data stability report for the configured controller.
#include <cstdio>

#include "commands.hpp"
#include "hilbench/server/analysis_report.hpp"
#include "hilbench/server/bench_config.hpp"

namespace hilbench::server {

int run_analyze_command(const CommonOptions& common, const AnalyzeOptions& options) {
  ConfigTree tree = load_config_dir(common.config_dir);
  for (const std::string& assignment : common.assignments) tree.apply_assignment(assignment);
  const BenchConfig config = build_bench_config(tree);
  controller::SampledDataOptions analysis;
  analysis.delta_steps = options.delta_steps;
  analysis.actuator_time_constant_s =
      options.no_actuator_lag ? 0.0 : config.vehicle.rotor.motor_time_constant_s;
  const controller::SampledDataReport report =
      controller::analyze_sampled_data(config.attitude, analysis);
  if (options.json) {
    std::printf("%s\n", analysis_json(report).dump(2).c_str());
  } else {
    std::printf("%s", analysis_text(report).c_str());
  }
  // The warning also goes to stderr so that it is seen when stdout is piped into a file.
  const std::string warning = analysis_warning(report);
  if (!warning.empty()) std::fprintf(stderr, "%s", warning.c_str());
  return 0;
}

}  // namespace hilbench::server
