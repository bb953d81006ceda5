// hilbench: the bench's command-line entry point. Subcommands compose the libraries; every user
// error ends in one line naming the file, line or key and a non-zero exit status.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "hilbench/server/config_tree.hpp"

int main(int argc, char** argv) {
  using namespace hilbench::server;
  CLI::App app{"hilbench: hardware-in-the-loop bench for multirotor flight controllers"};
  app.require_subcommand(1);
  CommonOptions common;
  SimOptions sim;
  AnalyzeOptions analyze;
  ConfigOptions config;
  VehicleOptions vehicle;
  CanDumpOptions dump;
  ServeOptions serve;
  RunOptions run;
  MonitorOptions monitor;
  CanBusloadOptions busload;
  CanBridgeOptions bridge;
  TimingReportOptions timing_report;
  TimingBaselineOptions timing_baseline;
  CampaignOptions campaign;

  auto add_common = [&common](CLI::App* cmd) {
    cmd->add_option("--config-dir", common.config_dir,
                    "directory holding vehicle.yaml, controller.yaml, bench.yaml")
        ->capture_default_str();
    cmd->add_option("--set", common.assignments,
                    "override a configuration key, e.g. --set controller.rate_hz=500 (repeatable)");
  };

  auto add_overlay = [&common](CLI::App* cmd) {
    cmd->add_option("--overlay", common.overlays,
                    "merge a YAML file over the config directory, before --set (repeatable), "
                    "e.g. config/overlays/hover-experiment.yaml");
  };

  CLI::App* sim_cmd = app.add_subcommand(
      "sim", "run a campaign (or the configuration alone) in lockstep, as fast as the CPU allows");
  add_common(sim_cmd);
  add_overlay(sim_cmd);
  sim_cmd->add_option("--campaign", sim.campaign_file,
                      "campaign file, e.g. config/campaigns/paper.yaml");
  sim_cmd->add_option("--out", sim.out_dir, "output directory")->capture_default_str();
  sim_cmd->add_option("--run", sim.only_runs, "run only the named campaign runs (repeatable)");
  sim_cmd->add_flag("--no-plots", sim.no_plots, "do not call the plotting script");

  CLI::App* analyze_cmd = app.add_subcommand(
      "analyze", "sampled-data stability of the attitude loop over the perturbation range");
  add_common(analyze_cmd);
  analyze_cmd->add_flag("--json", analyze.json, "print JSON instead of text");
  analyze_cmd
      ->add_option("--delta-steps", analyze.delta_steps, "grid points over delta in [-0.8, 0.8]")
      ->capture_default_str()
      ->check(CLI::Range(2, 401));
  analyze_cmd->add_flag("--no-actuator-lag", analyze.no_actuator_lag,
                        "leave the motor lag out of the plant model (the paper's ideal plant)");

  CLI::App* config_cmd = app.add_subcommand("config", "validate and show the configuration");
  add_common(config_cmd);
  add_overlay(config_cmd);
  config_cmd->add_flag("--keys", config.list_keys,
                       "list every key with its type, range and meaning");

  CLI::App* vehicle_cmd = app.add_subcommand(
      "vehicle",
      "the vehicle and its DroneCAN nodes in real time, for an external flight controller");
  add_common(vehicle_cmd);
  add_overlay(vehicle_cmd);
  vehicle_cmd->add_option("--bus", vehicle.bus, "socketcan:IFACE | mcast:BUS")
      ->capture_default_str();
  vehicle_cmd
      ->add_option("--duration", vehicle.duration_s,
                   "seconds of flight (default: bench.duration_s)")
      ->check(CLI::Range(0.0, 86400.0));
  vehicle_cmd
      ->add_option("--wait-for-fc", vehicle.wait_for_fc_s,
                   "seconds to wait for the first RawCommand")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  vehicle_cmd->add_option("--summary", vehicle.summary_file, "write the JSON summary to FILE");

  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "the main job: bench + flight controller on vcan0 (or mcast:0), fly the default mission "
      "(take-off, hover, a step per axis, land), print a summary");
  add_common(run_cmd);
  add_overlay(run_cmd);
  run_cmd->add_option("--bus", run.bus,
                      "socketcan:IFACE | mcast:BUS (default: vcan0 if it "
                      "exists or can be created, else mcast:0)");
  run_cmd
      ->add_option("--fc", run.fc_program,
                   "flight-controller program (a DroneCAN node taking --bus)")
      ->capture_default_str();
  run_cmd->add_option("--altitude", run.altitude_m, "hover altitude of the mission [m]")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 50.0));
  run_cmd->add_option("--step", run.step_deg, "attitude step of the mission [deg]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 30.0));
  run_cmd
      ->add_option("--wait-for-fc", run.wait_for_fc_s, "seconds to wait for the flight controller")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 600.0));

  CLI::App* serve_cmd = app.add_subcommand(
      "serve", "the bench server: vehicle in real time on a CAN bus, DDS telemetry and commands");
  add_common(serve_cmd);
  add_overlay(serve_cmd);
  serve_cmd->add_option("--bus", serve.bus, "socketcan:IFACE | mcast:BUS")->capture_default_str();
  serve_cmd->add_option("--bench-id", serve.bench_id,
                        "this bench's ID on the DDS domain (default dds.bench_id)");
  serve_cmd
      ->add_option("--duration", serve.duration_s,
                   "stop after this many seconds of bench time (0: on SHUTDOWN or a signal)")
      ->check(CLI::Range(0.0, 864000.0));
  serve_cmd->add_flag("--no-record", serve.no_record, "do not write a run folder");
  serve_cmd->add_flag("--no-dds", serve.no_dds,
                      "no DDS participant: no telemetry, no commands (a timing baseline)");
  serve_cmd->add_option("--summary", serve.summary_file, "write the JSON summary to FILE");
  serve_cmd->add_option(
      "--fc", serve.fc_program,
      "own a flight-controller process on the bench's bus (a DroneCAN node taking --bus): "
      "started with the bench; for hexa-fc, a campaign run's controller.* / failsafe.* keys "
      "restart it with them (" HILBENCH_FC_EXECUTABLE ")");
  serve_cmd->add_flag("--lockstep", serve.lockstep,
                      "lockstep bench: bench time moves only by ADVANCE commands, as fast as the "
                      "CPU and the flight controller allow (realtime.lockstep=true)");

  CLI::App* monitor_cmd = app.add_subcommand("monitor", "watch a bench's DDS telemetry");
  add_common(monitor_cmd);
  monitor_cmd->add_option("--bench", monitor.bench_id,
                          "the bench to show (default: the first heard)");
  monitor_cmd->add_flag("--csv", monitor.csv, "stream vehicle_state samples as CSV on stdout");
  monitor_cmd
      ->add_option("--duration", monitor.duration_s, "stop after this many seconds (0: on Ctrl-C)")
      ->check(CLI::Range(0.0, 864000.0));
  monitor_cmd->add_option(
      "--profiles", monitor.profiles_file,
      "Fast DDS XML profiles file (default: dds.profiles_file of the configuration)");

  CLI::App* campaign_cmd =
      app.add_subcommand("campaign", "scripted HIL campaigns on real-time benches over DDS");
  campaign_cmd->require_subcommand(1);
  CLI::App* campaign_validate_cmd =
      campaign_cmd->add_subcommand("validate", "check a campaign file completely, run nothing");
  CLI::App* campaign_list_cmd = campaign_cmd->add_subcommand(
      "list", "the campaigns of a directory (default CONFIG/campaigns)");
  CLI::App* campaign_show_cmd =
      campaign_cmd->add_subcommand("show", "a campaign's runs, steps, faults and checks");
  CLI::App* campaign_run_cmd = campaign_cmd->add_subcommand(
      "run", "run a campaign on benches over DDS; exit 1 when a check fails, 3 on a run error");
  for (CLI::App* cmd : {campaign_validate_cmd, campaign_show_cmd, campaign_run_cmd}) {
    add_common(cmd);
    add_overlay(cmd);
    cmd->add_option("FILE", campaign.file, "campaign file, e.g. config/campaigns/hover.yaml")
        ->required();
  }
  add_common(campaign_list_cmd);
  campaign_list_cmd->add_option("DIR", campaign.file, "directory of campaign files");
  campaign_run_cmd->add_option("--bench", campaign.bench_ids,
                               "run on this bench ID (repeatable; default: every bench heard)");
  campaign_run_cmd->add_flag("--lockstep", campaign.lockstep,
                             "drive lockstep benches (hilbench serve --lockstep) by ADVANCE");
  campaign_run_cmd->add_option("--out", campaign.out_dir,
                               "output directory (default runs/campaign-NAME-UTC)");
  campaign_run_cmd
      ->add_option("--bench-wait", campaign.bench_wait_s,
                   "seconds to wait for the benches to announce themselves")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  campaign_run_cmd->add_flag("--no-plots", campaign.no_plots, "do not plot each run");
  campaign_run_cmd
      ->add_option("--max-lateness-ms", campaign.max_lateness_ms,
                   "real time: judge a run only when no physics tick of its bench woke later "
                   "than this after its deadline and none was skipped (0: do not check)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  campaign_run_cmd
      ->add_option("--realtime-reruns", campaign.realtime_reruns,
                   "real time: run a run the bench fell behind in again at most this often, "
                   "then call it an error")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));

  CLI::App* can_cmd = app.add_subcommand("can", "CAN bus tools");
  can_cmd->require_subcommand(1);
  CLI::App* dump_cmd = can_cmd->add_subcommand(
      "dump", "decode DroneCAN transfers from a live bus or a candump -L log, one line each");
  auto* bus_opt = dump_cmd->add_option("--bus", dump.bus, "socketcan:IFACE | mcast:BUS");
  auto* log_opt = dump_cmd->add_option("--log", dump.log_file, "candump -L file ('-': stdin)");
  bus_opt->excludes(log_opt);
  dump_cmd->add_flag("--json", dump.json, "one JSON object per line");
  dump_cmd
      ->add_option("--record", dump.record_file,
                   "live bus: also write every frame to FILE in candump -L format")
      ->excludes(log_opt);
  dump_cmd->add_flag("--quiet", dump.quiet, "print no transfer lines (use with --record, --stats)");
  dump_cmd->add_option("--stats", dump.stats_file,
                       "write per-type counts, rates and drop counters to FILE (JSON)");
  dump_cmd->add_option("--duration", dump.duration_s, "live bus: stop after this many seconds")
      ->check(CLI::Range(0.0, 86400.0));
  CLI::App* busload_cmd = add_can_busload_command(*can_cmd, busload);
  CLI::App* bridge_cmd = add_can_bridge_command(*can_cmd, bridge);

  CLI::App* timing_cmd = app.add_subcommand("timing", "timing and jitter analysis of the bench");
  timing_cmd->require_subcommand(1);
  CLI::App* timing_report_cmd = timing_cmd->add_subcommand(
      "report",
      "per-loop wake-up latency, period jitter and step time, closed-loop latency and CAN "
      "transit of a run folder: a table, histograms and time plots");
  timing_report_cmd
      ->add_option("run", timing_report.run,
                   "run folder (runs/latest: the newest run folder in runs/)")
      ->required();
  timing_report_cmd->add_option("--out", timing_report.out_dir,
                                "directory for the plots (default: RUN/timing)");
  timing_report_cmd->add_flag("--no-plots", timing_report.no_plots,
                              "do not call scripts/plot_timing.py");
  CLI::App* timing_baseline_cmd = timing_cmd->add_subcommand(
      "baseline",
      "this machine's timer-latency floor (cyclictest at the plant loop's interval and "
      "priority) beside the bench's plant-loop wake-up latency, hovering under hexa-fc");
  timing_baseline_cmd
      ->add_option("--config,--config-dir", common.config_dir,
                   "directory holding vehicle.yaml, controller.yaml, bench.yaml")
      ->capture_default_str();
  timing_baseline_cmd->add_option("--set", common.assignments,
                                  "override a configuration key (repeatable)");
  add_overlay(timing_baseline_cmd);
  timing_baseline_cmd
      ->add_option("--duration", timing_baseline.duration_s,
                   "seconds of cyclictest and of the bench (whole seconds)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 86400.0));
  timing_baseline_cmd->add_option("--bus", timing_baseline.bus,
                                  "socketcan:IFACE | mcast:BUS (default: as hilbench run)");
  timing_baseline_cmd->add_option("--out", timing_baseline.out_dir,
                                  "directory for baseline.json (default: the run folder)");
  timing_baseline_cmd->add_flag("--sequential", timing_baseline.sequential,
                                "run cyclictest first, then the bench (default: together)");
  timing_baseline_cmd->add_flag("--require-target", timing_baseline.require_target,
                                "exit status 3 when the target (plant-loop p99 within 1.2x of "
                                "cyclictest's) is missed");

  // CLI11 reports a stray first argument only as "A subcommand is required"; name it instead.
  if (argc > 1) {
    const std::string first = argv[1];
    const bool help = first == "-h" || first == "--help";
    if (!help && first != "sim" && first != "analyze" && first != "config" && first != "vehicle" &&
        first != "can" && first != "run" && first != "serve" && first != "monitor" &&
        first != "timing" && first != "campaign") {
      std::fprintf(
          stderr,
          "hilbench: error: %s '%s': expected a subcommand: run, serve, monitor, sim, analyze, "
          "config, vehicle, can, timing or campaign\n",
          first.rfind('-', 0) == 0 ? "unknown option" : "unknown subcommand", first.c_str());
      return 2;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hilbench: error: %s (see hilbench --help)\n", e.what());
    return 2;
  }

  try {
    if (sim_cmd->parsed()) return run_sim_command(common, sim);
    if (analyze_cmd->parsed()) return run_analyze_command(common, analyze);
    if (config_cmd->parsed()) return run_config_command(common, config);
    if (vehicle_cmd->parsed()) return run_vehicle_command(common, vehicle);
    if (run_cmd->parsed()) return run_run_command(common, run);
    if (serve_cmd->parsed()) return run_serve_command(common, serve);
    if (monitor_cmd->parsed()) return run_monitor_command(common, monitor);
    if (campaign_validate_cmd->parsed()) return run_campaign_validate_command(common, campaign);
    if (campaign_list_cmd->parsed()) return run_campaign_list_command(common, campaign);
    if (campaign_show_cmd->parsed()) return run_campaign_show_command(common, campaign);
    if (campaign_run_cmd->parsed()) return run_campaign_run_command(common, campaign);
    if (timing_report_cmd->parsed()) return run_timing_report_command(timing_report);
    if (timing_baseline_cmd->parsed()) return run_timing_baseline_command(common, timing_baseline);
    if (busload_cmd->parsed()) return run_can_busload_command(busload);
    if (bridge_cmd->parsed()) return run_can_bridge_command(bridge);
    if (dump_cmd->parsed()) {
      if (dump.bus.empty() == dump.log_file.empty()) {
        std::fprintf(stderr, "hilbench: error: can dump: give exactly one of --bus or --log\n");
        return 2;
      }
      return run_can_dump_command(dump);
    }
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "hilbench: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hilbench: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilbench: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
