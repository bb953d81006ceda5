// `hilbench analyze`: the sampled-data stability report for the configured controller.
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "hilbench/server/analysis_report.hpp"
#include "hilbench/server/bench_config.hpp"

namespace hilbench::server {
namespace {

// The analysis searches rates on a 5 Hz grid, but a lockstep run needs a controller rate that
// divides the physics rate: the stability of each such rate, both delay cases, all axes.
nlohmann::json usable_rates(const BenchConfig& config,
                            const controller::SampledDataOptions& options) {
  nlohmann::json rates = nlohmann::json::array();
  for (int divider = 1; divider <= 2000; ++divider) {
    const double rate_hz = config.physics_rate_hz / divider;
    if (rate_hz > 2000.0) continue;
    if (rate_hz < 50.0) break;
    if (std::abs(rate_hz - std::round(rate_hz)) > 1e-9) continue;
    controller::AttitudeControllerConfig attitude = config.attitude;
    attitude.rate_hz = rate_hz;
    const controller::SampledDataReport report =
        controller::analyze_at_configured_rate(attitude, options);
    bool no_delay = true;
    bool one_sample_delay = true;
    for (const auto& axis : report.axes) {
      no_delay = no_delay && axis.no_delay.stable_over_range;
      one_sample_delay = one_sample_delay && axis.one_sample_delay.stable_over_range;
    }
    rates.push_back({{"rate_hz", rate_hz},
                     {"stable_without_delay", no_delay},
                     {"stable_with_one_sample_delay", one_sample_delay}});
  }
  return rates;
}

}  // namespace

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
  const nlohmann::json rates = usable_rates(config, analysis);
  if (options.json) {
    nlohmann::json out = analysis_json(report);
    out["physics_rate_hz"] = config.physics_rate_hz;
    out["rates_dividing_physics_rate"] = rates;
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%s", analysis_text(report).c_str());
    std::printf(
        "\nController rates that divide bench.physics_rate_hz = %.0f Hz "
        "(stable over the whole range, all axes):\n",
        config.physics_rate_hz);
    for (const auto& r : rates) {
      std::printf("  %7.1f Hz  without delay: %-8s  with one-sample delay: %s\n",
                  r["rate_hz"].get<double>(),
                  r["stable_without_delay"].get<bool>() ? "stable" : "UNSTABLE",
                  r["stable_with_one_sample_delay"].get<bool>() ? "stable" : "UNSTABLE");
    }
  }
  // The warning also goes to stderr so that it is seen when stdout is piped into a file.
  const std::string warning = analysis_warning(report);
  if (!warning.empty()) std::fprintf(stderr, "%s", warning.c_str());
  return 0;
}

}  // namespace hilbench::server
