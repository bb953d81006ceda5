// Lockstep throughput: simulated seconds per wall second of the full loop (plant RK4 at 1 kHz,
// IMU + magnetometer models, Mahony estimator on the IMU, attitude controller with the robust
// compensator at 1 kHz, altitude hold, mixer), with the paper's disturbances and no time-series
// logging. Prints one line per repetition and the median.
//
//   usage: lockstep_benchmark [simulated_seconds_per_repetition=60] [repetitions=5]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/lockstep_run.hpp"

int main(int argc, char** argv) {
  using namespace hilbench::server;
  const double duration_s = argc > 1 ? std::atof(argv[1]) : 60.0;
  const int repetitions = argc > 2 ? std::atoi(argv[2]) : 5;
  ConfigTree tree = load_config_dir(HILBENCH_SOURCE_DIR "/config");
  for (const char* assignment :
       {"controller.feedback=estimator", "bench.physics_rate_hz=1000", "controller.rate_hz=1000",
        "sensors.imu.rate_hz=1000", "controller.mode=lqr_rc", "bench.settle_time_s=1"}) {
    tree.apply_assignment(assignment, "benchmark");
  }
  tree.apply_assignment("bench.duration_s=" + std::to_string(duration_s), "benchmark");
  const BenchConfig config = build_bench_config(tree);

  std::vector<double> factors;
  for (int r = 0; r < repetitions; ++r) {
    const RunResult result = run_lockstep(config, false);
    const double factor = result.metrics.simulated_time_s / result.wall_time_s;
    factors.push_back(factor);
    std::printf("repetition %d: %.1f simulated s in %.3f wall s = %.0fx real time (%.0f ns per 1 kHz tick)%s\n",
                r + 1, result.metrics.simulated_time_s, result.wall_time_s, factor,
                1e9 * result.wall_time_s / static_cast<double>(result.metrics.physics_steps),
                result.metrics.diverged ? " DIVERGED" : "");
  }
  std::sort(factors.begin(), factors.end());
  std::printf("lockstep 1 kHz physics + 1 kHz controller + estimator: median %.0fx real time (min %.0fx, max %.0fx)\n",
              factors[factors.size() / 2], factors.front(), factors.back());
  return 0;
}
