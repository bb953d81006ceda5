#pragma once
// What bench_probe checks, by scenario (bench_probe.cpp picks one with --scenario):
//   serve     wait until the flight controller flies, then the telemetry over a measurement
//             window (check_telemetry), then the commands and their acknowledgements, ending
//             with SHUTDOWN (check_commands)
//   flying    only wait until the bench says the flight controller flies
//   fc_kill   SIGKILL the flight controller (--kill-pid) mid-hover: every ESC times out in
//             time, the bench keeps beating
//   fc_rearm  a restarted flight controller does not arm by itself; RESET, DISARM, ARM make it
//             fly again
// Each function prints its checks through the Report and returns normally; a failed
// precondition (the bench never seen, ...) is a failed check too.
#include <string>
#include <vector>

#include "probe_link.hpp"
#include "probe_report.hpp"

namespace hilbench::bench_probe {

struct ProbeOptions {
  std::string scenario = "serve";
  std::string bus;             ///< the transport the bench should report ("" = not checked)
  std::string other_bench_id;  ///< a bench that does not exist (for the unanswered command)
  double wait_flying_s = 30.0;
  double settle_s = 2.0;
  double window_s = 5.0;
  // Configured rates [Hz] (the driver reads them with `hilbench config`).
  double vehicle_rate_hz = 250.0;
  double imu_rate_hz = 250.0;
  double esc_rate_hz = 50.0;
  double rc_rate_hz = 50.0;
  double statistics_rate_hz = 1.0;
  double status_rate_hz = 1.0;
  double rate_tolerance = 0.2;
  // Hover sanity.
  double max_tilt_deg = 2.0;
  double max_altitude_error_m = 0.5;
  double mass_kg = 2.0;
  double gravity_m_s2 = 9.80665;
  double thrust_coefficient = 1.2e-5;  ///< k_t [N / (rad/s)^2]
  double thrust_tolerance = 0.15;
  double battery_min_v = 13.2;
  double battery_max_v = 16.8;
  // Faults.
  int kill_pid = 0;
  double esc_timeout_s = 0.2;
  double timeout_margin_s = 0.1;
  double ack_timeout_s = 5.0;
};

/// True once a bench_status says the flight controller commands the ESCs.
bool wait_flying(const BenchLink& link, const ProbeOptions& o, Report& report);

void check_telemetry(const BenchLink& link, const ProbeOptions& o, Report& report);
void check_commands(BenchLink& link, const ProbeOptions& o, Report& report);
void check_fc_kill(BenchLink& link, const ProbeOptions& o, Report& report);
void check_fc_rearm(BenchLink& link, const ProbeOptions& o, Report& report);
/// A lockstep bench (serve --lockstep): RESET, ARM, ADVANCE 10 s, SHUTDOWN (lockstep_checks.cpp).
void check_lockstep(BenchLink& link, const ProbeOptions& o, Report& report);

/// Sends a command and checks its acknowledgement: it arrives within o.ack_timeout_s, echoes
/// sender and command_id, names this bench, and has the expected result; when must_contain is
/// not empty, the message contains each of those words. Returns the ack's message ("" if none).
std::string expect_ack(BenchLink& link, const ProbeOptions& o, Report& report,
                       const std::string& name, const CommandSpec& command, int expected_result,
                       const std::vector<std::string>& must_contain = {});

/// Sleeps on the steady clock.
void sleep_s(double seconds);

}  // namespace hilbench::bench_probe
