// hexa-fc: the reference flight controller as its own process, a DroneCAN node on a CAN
// transport. Its configuration comes from the same files as the bench's (gains, rates, and the
// vehicle's nominal mass, arm length and rotor constants for the mixer, as firmware parameters
// would); at run time it learns the vehicle's state only from the frames it receives (RawIMU,
// MagneticFieldStrength2, RCInput; ahrs.Solution in true-state runs) and commands it only with
// RawCommand. The control loop runs on IMU samples, like firmware triggered by its IMU's
// data-ready line: one step per (IMU rate / controller rate) samples. A timer at the controller
// rate runs the node's time-based checks (IMU and RC silence: failsafe; a silence deadline
// between two ticks gets a wake-up of its own, so a timeout is acted on when it ends) and, while
// the failsafe descends with the IMU silent (no sample to trigger a step), the steps themselves;
// arming and failsafe changes are logged on stderr from that timer.
//
// Against a lockstep bench (--lockstep, or realtime.lockstep in its configuration) its clock is
// the bench's time (hilbench.debug.BenchClock, once per physics tick): its failsafe timeouts
// count bench time, and it stands still while the bench is held.
//
//   hexa-fc --bus socketcan:vcan0 [--config-dir DIR] [--overlay FILE ...] [--set key=value ...]
//           [--lockstep] [--duration S]
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "fc_state_log.hpp"
#include "hilbench/can/transport/clock.hpp"
#include "hilbench/can/transport/factory.hpp"
#include "hilbench/fc_node/flight_controller_node.hpp"
#include "hilbench/plant/realtime/realtime_scheduling.hpp"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/lockstep_run.hpp"
#include "hilbench/server/vehicle_bus_side.hpp"

int main(int argc, char** argv) {
  using namespace hilbench;
  CLI::App app{"hexa-fc: the reference robust-LQR flight controller as a DroneCAN node"};
  std::string config_dir = HILBENCH_DEFAULT_CONFIG_DIR;
  std::vector<std::string> assignments;
  std::vector<std::string> overlays;
  std::string bus = "mcast:0";
  double duration_s = 0.0;
  app.add_option("--bus", bus, "socketcan:IFACE | mcast:BUS")->capture_default_str();
  app.add_option("--config-dir", config_dir, "configuration directory")->capture_default_str();
  app.add_option("--overlay", overlays, "merge a YAML file over the config directory (repeatable)");
  app.add_option("--set", assignments, "override a configuration key (repeatable)");
  bool lockstep_flag = false;
  app.add_flag("--lockstep", lockstep_flag,
               "against a lockstep bench (hilbench serve --lockstep): the clock is the bench's "
               "hilbench.debug.BenchClock (realtime.lockstep=true)");
  app.add_option("--duration", duration_s, "stop after this many seconds (0: on SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 86400.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (lockstep_flag) assignments.push_back("realtime.lockstep=true");
    const server::BenchConfig config =
        server::build_bench_config(server::load_config(config_dir, overlays, assignments));
    const controller::FlightControlStack stack(server::flight_control_config(config));

    const fc_node::FlightControllerNodeConfig node_config =
        server::flight_controller_node_config(config);

    boost::asio::io_context io;
    if (bus.rfind("inproc", 0) == 0) {
      std::fprintf(
          stderr,
          "hexa-fc: error: --bus %s: the in-process bus exists only inside `hilbench sim`; "
          "between processes use socketcan:IFACE or mcast:BUS\n",
          bus.c_str());
      return 2;
    }
    std::unique_ptr<can::Transport> transport = can::open_transport(io, bus);
    if (config.can.fd && !transport->supports_fd()) {
      std::fprintf(stderr, "hexa-fc: error: can.fd is true but %s\n",
                   can::can_fd_unsupported_reason(*transport).c_str());
      return 2;
    }
    fc_node::FlightControllerNode fc(node_config, stack, *transport, config.can.fd);
    const std::vector<can::CanFilter> filters = fc.acceptance_filters();
    transport->set_filters(filters);  // in the kernel on SocketCAN
    const std::uint64_t divider = server::flight_controller_imu_divider(config);
    // The node's clock: the steady clock, or on a lockstep bench the bench's time
    // (hilbench.debug.BenchClock), which stands still while the bench is held between advances.
    const bool lockstep = config.realtime.lockstep;
    const auto clock_ns = [&] { return lockstep ? fc.bench_clock_ns() : can::monotonic_ns(); };
    std::uint64_t last_imu = 0;
    transport->start([&](const can::CanFrame& frame) {
      fc.accept(frame, clock_ns());
      const std::int64_t now = clock_ns();
      const std::uint64_t imu = fc.counters().imu_samples;
      if (imu != last_imu) {
        last_imu = imu;
        if (imu % divider == 0) fc.step(now);
      }
      fc.poll(now);
    });
    std::fprintf(stderr, "hexa-fc: node %d on %s, loop every %llu IMU sample(s)%s\n",
                 config.can.fc_node_id, transport->name().c_str(),
                 static_cast<unsigned long long>(divider),
                 lockstep ? ", lockstep: clock on the bench's BenchClock" : "");

    boost::asio::signal_set signals(io, SIGINT, SIGTERM);
    signals.async_wait([&io](const boost::system::error_code&, int) { io.stop(); });
    // At the controller rate, on an absolute schedule: the failsafe's silence checks, NodeStatus
    // and ArmingStatus while nothing arrives, the failsafe descent's steps while the IMU is
    // silent, and the log.
    using Clock = std::chrono::steady_clock;
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / config.attitude.rate_hz));
    fc_node::FcStateLog state_log(clock_ns());
    std::uint64_t timer_steps = 0;
    boost::asio::steady_timer control_timer(io);
    Clock::time_point next_tick = Clock::now();
    // A silence deadline (IMU or RC timeout) that falls before the next tick gets a wake-up of
    // its own: at a 50 Hz loop the periodic check alone latched a 50 ms IMU-silence failsafe up
    // to 20 ms late (measured 60-61 ms after the fault on a loaded host). Not in lockstep: there
    // every physics tick's BenchClock frame polls, and the deadline is in bench time.
    boost::asio::steady_timer silence_timer(io);
    std::function<void()> wake_at_silence_deadline = [&] {
      if (lockstep) return;
      const std::int64_t now = clock_ns();
      const std::int64_t due = fc.next_check_ns(now);
      if (due == fc_node::ArmingSupervisor::kNoCheckDue) return;
      const Clock::time_point due_at = Clock::now() + std::chrono::nanoseconds(due - now);
      if (due_at >= next_tick) return;  // the tick checks it
      silence_timer.expires_at(due_at);
      silence_timer.async_wait([&](const boost::system::error_code& ec) {
        if (ec) return;
        const std::int64_t at = clock_ns();
        fc.poll(at);
        state_log.update(fc, at);
        wake_at_silence_deadline();  // a sample came meanwhile: its deadline may be due too
      });
    };
    std::function<void()> tick = [&] {
      const std::int64_t now = clock_ns();
      fc.poll(now);
      if (fc.wants_timer_step(now)) {
        fc.step(now);
        ++timer_steps;
      }
      state_log.update(fc, now);
      next_tick += period;
      if (next_tick <= Clock::now()) next_tick = Clock::now() + period;  // fell behind: skip
      control_timer.expires_at(next_tick);
      control_timer.async_wait([&](const boost::system::error_code& ec) {
        if (!ec) tick();
      });
      wake_at_silence_deadline();
    };
    tick();
    boost::asio::steady_timer end(io);
    if (duration_s > 0.0) {
      end.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(duration_s)));
      end.async_wait([&io](const boost::system::error_code& ec) {
        if (!ec) io.stop();
      });
    }
    // Like firmware, the control loop outranks ordinary processes when the system permits it:
    // SCHED_FIFO 10 below the bench's vehicle loop (realtime.fifo_priority; 0 there: none here
    // either), so that a busy host does not starve it into its IMU-silence failsafe.
    if (config.realtime.fifo_priority > 0) {
      plant::RealtimeSchedulingConfig rt;
      rt.fifo_priority = std::max(1, config.realtime.fifo_priority - 10);
      rt.lock_memory = config.realtime.lock_memory;
      const plant::SchedulingOutcome o = plant::apply_realtime_scheduling(rt);
      std::fprintf(stderr, "hexa-fc: %s\n", o.summary().c_str());
      for (const std::string& w : o.warnings)
        std::fprintf(stderr, "hexa-fc: warning: %s\n", w.c_str());
    }
    io.run();
    transport->close();
    state_log.update(fc, clock_ns());
    const can::RxCounters& rx = fc.core().reassembly_counters();
    const can::TransportStats tx = transport->stats();
    std::fprintf(stderr,
                 "hexa-fc: received %llu frames: %llu CRC, %llu toggle, %llu transfer-ID, %llu "
                 "missed-start drops; kernel dropped %llu; sent %llu frames, %llu lost\n",
                 static_cast<unsigned long long>(rx.accepted_frames + rx.dropped_frames()),
                 static_cast<unsigned long long>(rx.crc_mismatch),
                 static_cast<unsigned long long>(rx.wrong_toggle),
                 static_cast<unsigned long long>(rx.unexpected_transfer_id),
                 static_cast<unsigned long long>(rx.missed_start),
                 static_cast<unsigned long long>(tx.rx_dropped_kernel),
                 static_cast<unsigned long long>(tx.tx_frames),
                 static_cast<unsigned long long>(tx.tx_dropped_queue_full + tx.tx_errors));
    std::fprintf(stderr,
                 "hexa-fc: %llu IMU samples, %llu RC frames, %llu steps, %llu RawCommand sent, "
                 "%llu refused\n",
                 static_cast<unsigned long long>(fc.counters().imu_samples),
                 static_cast<unsigned long long>(fc.counters().rc_frames),
                 static_cast<unsigned long long>(fc.counters().steps),
                 static_cast<unsigned long long>(fc.counters().commands_sent),
                 static_cast<unsigned long long>(fc.counters().commands_rejected));
    std::fprintf(stderr,
                 "hexa-fc: %llu restarts (RestartNode), %llu refused; %llu injected overruns; "
                 "longest step %.3f ms; %llu NodeStatus on change\n",
                 static_cast<unsigned long long>(fc.counters().restarts),
                 static_cast<unsigned long long>(fc.counters().restarts_refused),
                 static_cast<unsigned long long>(fc.counters().overruns_injected),
                 static_cast<double>(fc.counters().max_step_ns) * 1e-6,
                 static_cast<unsigned long long>(fc.counters().status_on_change));
    const fc_node::ArmingCounters& arming = fc.arming_counters();
    std::fprintf(
        stderr,
        "hexa-fc: failsafes: %llu imu_silent, %llu rc_lost, %llu rc_failsafe; %llu "
        "timer steps; %llu armings, %llu refused\n",
        static_cast<unsigned long long>(fc.failsafe_entries(fc_node::FailsafeReason::kImuSilent)),
        static_cast<unsigned long long>(fc.failsafe_entries(fc_node::FailsafeReason::kRcLost)),
        static_cast<unsigned long long>(fc.failsafe_entries(fc_node::FailsafeReason::kRcFailsafe)),
        static_cast<unsigned long long>(timer_steps),
        static_cast<unsigned long long>(arming.armings),
        static_cast<unsigned long long>(arming.arming_refused));
    return 0;
  } catch (const server::ConfigError& e) {
    std::fprintf(stderr, "hexa-fc: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexa-fc: error: %s\n", e.what());
    return 1;
  }
}
