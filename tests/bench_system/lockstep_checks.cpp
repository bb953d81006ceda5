// bench_probe --scenario lockstep: a lockstep bench (hilbench serve --lockstep) with hexa-fc on
// its bus. The bench announces itself as lockstep while held; RESET and ARM are answered at
// once; ADVANCE 10 s is answered at start + 10 s of bench time (the ack's stamp); the vehicle
// hovered meanwhile (small attitude, not on the ground), the bench never stepped on without the
// flight controller in steady state (no lockstep_fc_timeout), and the wall time it took gives
// the speed-up over real time (printed). SHUTDOWN last.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "probe_scenarios.hpp"

namespace hilbench::bench_probe {
namespace {

CommandSpec command(int kind, double value = 0.0) {
  CommandSpec c;
  c.kind = kind;
  c.values[0] = value;
  return c;
}

}  // namespace

void check_lockstep(BenchLink& link, const ProbeOptions& o, Report& report) {
  constexpr double kAdvanceS = 10.0;
  const bool announced = link.wait_for(
      [](const Streams& s) {
        return std::any_of(s.status.begin(), s.status.end(),
                           [](const auto& r) { return r.sample.lockstep(); });
      },
      20.0);
  report.check(announced, "lockstep.status", "bench_status says lockstep while the bench is held");
  if (!announced || !link.wait_matched(10.0)) {
    report.check(false, "lockstep.matched", "no command link to the bench");
    return;
  }
  expect_ack(link, o, report, "lockstep.reset", command(hilbench::COMMAND_RESET),
             hilbench::RESULT_DONE);
  const std::uint32_t arm_id = link.send(command(hilbench::COMMAND_ARM));
  const auto arm_ack = link.wait_ack(arm_id, o.ack_timeout_s);
  report.check(arm_ack && arm_ack->result() == hilbench::RESULT_DONE, "lockstep.arm",
               arm_ack ? arm_ack->message().to_string() : std::string("no ack"));
  if (!arm_ack) return;
  const double t0 = static_cast<double>(arm_ack->stamp_ns()) * 1e-9;

  const double wall0 = now_s();
  const std::uint32_t advance_id = link.send(command(hilbench::COMMAND_ADVANCE, kAdvanceS));
  const auto ack = link.wait_ack(advance_id, 120.0);
  const double wall_s = now_s() - wall0;
  if (!ack) {
    report.check(false, "lockstep.advance", "no ack within 120 s");
    return;
  }
  const double t1 = static_cast<double>(ack->stamp_ns()) * 1e-9;
  char text[256];
  std::snprintf(text, sizeof text, " (from t = %.6f s; stamp %.6f s)", t0, t1);
  report.check(ack->result() == hilbench::RESULT_DONE &&
                   ack->message().to_string().find("advanced to t = ") != std::string::npos &&
                   std::abs(t1 - (t0 + kAdvanceS)) < 1.5e-3,
               "lockstep.advance", ack->message().to_string() + text);
  std::snprintf(text, sizeof text,
                "%.1f s of bench time in %.3f s of wall time: %.2fx real time (this host)",
                kAdvanceS, wall_s, kAdvanceS / wall_s);
  report.info(text);
  std::printf("bench_probe: lockstep speed-up %.2f\n", kAdvanceS / wall_s);

  // The telemetry of the advance's second half arrives shortly after its ack.
  sleep_s(0.5);
  link.read([&](const Streams& s) {
    double max_tilt = 0.0;
    int samples = 0, on_ground = 0;
    for (const auto& r : s.vehicle) {
      const double t = static_cast<double>(r.sample.stamp_ns()) * 1e-9;
      if (t < t0 + kAdvanceS / 2 || t > t1) continue;
      ++samples;
      on_ground += r.sample.on_ground() ? 1 : 0;
      max_tilt = std::max(
          {max_tilt, std::abs(r.sample.euler_deg()[0]), std::abs(r.sample.euler_deg()[1])});
    }
    char line[200];
    std::snprintf(line, sizeof line,
                  "%d vehicle_state samples in [%.1f, %.1f] s, max |pitch|, "
                  "|roll| %.3f deg (bound %.1f), %d on the ground",
                  samples, t0 + kAdvanceS / 2, t1, max_tilt, o.max_tilt_deg, on_ground);
    report.check(samples > 100 && max_tilt < o.max_tilt_deg && on_ground == 0, "lockstep.hover",
                 line);
    int timeouts = 0, steady = 0;
    for (const auto& r : s.events) {
      if (r.sample.code().to_string() != "lockstep_fc_timeout") continue;
      ++timeouts;
      if (static_cast<double>(r.sample.stamp_ns()) * 1e-9 > t0 + 1.0) ++steady;
    }
    std::snprintf(line, sizeof line, "%d lockstep_fc_timeout events, %d after the first second",
                  timeouts, steady);
    report.check(steady == 0, "lockstep.fc_in_step", line);
    if (!s.status.empty()) {
      const hilbench::BenchStatus& st = s.status.back().sample;
      std::snprintf(line, sizeof line, "last bench_status: sim %.3f s, wall %.3f s, lockstep %d",
                    st.sim_time_s(), st.wall_time_s(), st.lockstep() ? 1 : 0);
      report.info(line);
    }
    return 0;
  });
  expect_ack(link, o, report, "lockstep.shutdown", command(hilbench::COMMAND_SHUTDOWN),
             hilbench::RESULT_DONE);
}

}  // namespace hilbench::bench_probe
