// bench_probe: a DDS client of one running bench (hilbench serve) that checks what the bench
// publishes and how it answers commands, one PASS/FAIL line per check; exits 1 when any check
// failed, 2 on a usage error. The scenarios are in probe_scenarios.hpp; the system tests in this
// folder drive it (see CMakeLists.txt).
//
//   bench_probe --bench ID --profiles FILE [--domain N]
//               [--scenario serve|flying|fc_kill|fc_rearm|lockstep]
//               [rates, hover and fault options: --help]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "probe_scenarios.hpp"

namespace hilbench::bench_probe {

bool wait_flying(const BenchLink& link, const ProbeOptions& o, Report& r) {
  const double from = now_s();
  const bool flying = link.wait_for(
      [](const Streams& s) {
        return !s.status.empty() && s.status.back().sample.flight_controller_seen() &&
               s.status.back().sample.state() == hilbench::BENCH_RUNNING;
      },
      o.wait_flying_s);
  std::string what = "no bench_status heard";
  link.read([&](const Streams& s) {
    if (!s.status.empty()) {
      const hilbench::BenchStatus& st = s.status.back().sample;
      what = format("bench '%s' on %s at %.2f s of bench time: flight controller %s, recording %s",
                    st.bench_id().c_str(), st.bus().c_str(), st.sim_time_s(),
                    st.flight_controller_seen() ? "seen" : "not seen",
                    st.recording() ? st.run_folder().c_str() : "off");
    }
  });
  r.check(flying, "flight controller flying",
          format("after %.2f s: %s", now_s() - from, what.c_str()));
  return flying;
}

}  // namespace hilbench::bench_probe

int main(int argc, char** argv) {
  using namespace hilbench::bench_probe;
  CLI::App app{"bench_probe: checks a running bench over DDS"};
  // A later option overrides an earlier one (the drivers append PROBE_ARGS to their own).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  ProbeOptions o;
  LinkOptions link_options;
  app.add_option("--bench", link_options.bench_id, "the bench's ID")->required();
  app.add_option("--profiles", link_options.profiles_file, "Fast DDS XML profiles file")
      ->required();
  app.add_option("--participant-profile", link_options.participant_profile)->capture_default_str();
  app.add_option("--domain", link_options.domain_id, "DDS domain")->capture_default_str();
  app.add_option("--scenario", o.scenario)
      ->check(CLI::IsMember({"serve", "flying", "fc_kill", "fc_rearm", "lockstep"}))
      ->capture_default_str();
  app.add_option("--bus", o.bus, "the transport bus_statistics must name");
  app.add_option("--wait-flying", o.wait_flying_s)->capture_default_str();
  app.add_option("--settle", o.settle_s, "seconds between flying and the checks")
      ->capture_default_str();
  app.add_option("--window", o.window_s, "measurement window [s]")->capture_default_str();
  app.add_option("--vehicle-rate", o.vehicle_rate_hz)->capture_default_str();
  app.add_option("--imu-rate", o.imu_rate_hz)->capture_default_str();
  app.add_option("--esc-rate", o.esc_rate_hz)->capture_default_str();
  app.add_option("--rc-rate", o.rc_rate_hz)->capture_default_str();
  app.add_option("--statistics-rate", o.statistics_rate_hz)->capture_default_str();
  app.add_option("--status-rate", o.status_rate_hz)->capture_default_str();
  app.add_option("--rate-tolerance", o.rate_tolerance)->capture_default_str();
  app.add_option("--max-tilt-deg", o.max_tilt_deg)->capture_default_str();
  app.add_option("--max-altitude-error", o.max_altitude_error_m)->capture_default_str();
  app.add_option("--mass", o.mass_kg)->capture_default_str();
  app.add_option("--gravity", o.gravity_m_s2)->capture_default_str();
  app.add_option("--k-t", o.thrust_coefficient, "rotor thrust coefficient [N/(rad/s)^2]")
      ->capture_default_str();
  app.add_option("--thrust-tolerance", o.thrust_tolerance)->capture_default_str();
  app.add_option("--battery-min", o.battery_min_v)->capture_default_str();
  app.add_option("--battery-max", o.battery_max_v)->capture_default_str();
  app.add_option("--kill-pid", o.kill_pid, "fc_kill: the flight controller's pid");
  app.add_option("--esc-timeout", o.esc_timeout_s)->capture_default_str();
  app.add_option("--timeout-margin", o.timeout_margin_s)->capture_default_str();
  app.add_option("--ack-timeout", o.ack_timeout_s)->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  o.other_bench_id = link_options.bench_id + "_other";
  link_options.sender = "bench_probe-" + std::to_string(::getpid());

  Report report;
  try {
    BenchLink link(link_options);
    report.info("scenario " + o.scenario + ", bench " + link_options.bench_id + ", domain " +
                std::to_string(link_options.domain_id) + ", sender " + link_options.sender);
    if (o.scenario == "fc_rearm") {
      check_fc_rearm(link, o, report);
    } else if (o.scenario == "lockstep") {
      check_lockstep(link, o, report);
    } else if (wait_flying(link, o, report)) {
      if (o.scenario == "serve") {
        check_telemetry(link, o, report);
        check_commands(link, o, report);
      } else if (o.scenario == "fc_kill") {
        check_fc_kill(link, o, report);
      }
    }
  } catch (const std::exception& e) {
    report.check(false, "probe", std::string("error: ") + e.what());
  }
  std::printf("bench_probe: %d checks, %d failed\n", report.checks(), report.failures());
  return report.failures() == 0 && report.checks() > 0 ? 0 : 1;
}
