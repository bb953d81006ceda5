#pragma once
// Runs a campaign on real-time benches over DDS (`hilbench campaign run`): every bench action is
// a hilbench/command, every verdict comes from the bench's DDS telemetry (bench_client.hpp).
//
// One run on one bench, in order:
//   1. RESET (the vehicle back to its start, faults cleared), DISARM (the arm switch low: the
//      flight controller arms on its edge), CLEAR_FAULT all
//   2. SET_PARAMETER "begin" (staging from the bench's startup configuration), SET_PARAMETER for
//      every leaf of the campaign defaults, the run's set, the sweep's values and bench.seed (the
//      run's seed), SET_PARAMETER "commit": the bench's model is the run's, checked as a whole;
//      controller.* and failsafe.* keys only a bench that owns its flight controller takes
//      (serve --fc)
//   3. SET_REFERENCE_PROGRAM level, then the flight controller restarted (INJECT_FAULT
//      fc_restart: uavcan.protocol.RestartNode, or on a bench with staged flight-controller keys
//      a new process with them; fc_restart_s to come back)
//   4. DISARM, ARM, then wait for the flight controller to report itself armed and hold for
//      settle_s
//   5. each step: its disturbances (SET_DISTURBANCE) and perturbations (SET_PERTURBATION), then
//      SET_REFERENCE_PROGRAM with the step's references; that command's ack stamp is the step's
//      start in bench time. Faults are injected (INJECT_FAULT) at start + at_s and cleared
//      (CLEAR_FAULT) after their duration: on the wall clock on a real-time bench (it keeps bench
//      time within its jitter of it), by ADVANCE to the exact bench time on a lockstep bench;
//      each fault's effective time is its fault_injected event.
//   6. DISARM, CLEAR_FAULT all; the telemetry is judged step by step (checks.hpp), written to
//      <out>/runs/<run_id>/telemetry.csv, and the run recorded in the results store.
//
// Benches: every bench given (or, with none given, every bench heard) takes runs from one queue;
// a bench that stops announcing itself (no bench_status for bench_lost_s) or stops answering
// loses its run, which goes back to the queue for another bench with a note saying so, and the
// bench takes no more runs. With no bench left, the remaining runs are recorded as errors.
//
// Real-time validity: on a real-time bench, a run during which the bench itself fell behind
// real time (a physics tick more than max_lateness_ms late, or ticks skipped: the host held the
// bench's thread up) is not judged: its verdict would be the host's, not the flight
// controller's. It is run again (realtime_reruns times at most, with a note saying why each
// time), then recorded as an error. Every judged run gets a note with the bench's latest tick.
#include <functional>
#include <string>
#include <vector>

#include "hilbench/server/campaign/bench_client.hpp"
#include "hilbench/server/campaign/campaign_results.hpp"
#include "hilbench/server/campaign/campaign_spec.hpp"
#include "hilbench/server/campaign/sweep.hpp"

namespace hilbench::server::campaign {

struct RunnerProgress {
  std::size_t runs_done = 0;
  std::size_t runs_total = 0;
  std::string run_id;  ///< the run that changed
  std::string bench_id;
  std::string what;  ///< "started", "step <name>", "passed", "failed", "error", "re-queued"
};

struct RunnerOptions {
  std::vector<std::string> bench_ids;  ///< empty: every bench heard within bench_wait_s
  /// Lockstep benches (hilbench serve --lockstep): bench time moves only by ADVANCE, faults
  /// and step ends fall on exact bench times, as fast as bench and flight controller allow.
  bool lockstep = false;
  std::string out_dir;          ///< results store, JUnit, report, runs/
  double bench_wait_s = 20.0;   ///< for the benches to be heard at the start
  double arm_timeout_s = 10.0;  ///< for the flight controller to report armed
  double settle_s = 2.0;        ///< flight before the first step
  double fc_restart_s = 0.5;    ///< after restarting the flight controller
  /// Lockstep, from a run's first fault to its end: ADVANCE in slices this long, so
  /// that what the flight controller says (a failsafe) reaches the bench within it, in bench
  /// time, even while it takes no control steps the bench would wait for (4 ms: one sample of
  /// vehicle_state at its default 250 Hz).
  double lockstep_fault_slice_s = 0.004;
  double bench_lost_s = 3.0;  ///< no bench_status this long: the bench is gone
  double command_timeout_s = 5.0;
  /// An ADVANCE of T s may take command_timeout_s + lockstep_slowdown T of wall time.
  double lockstep_slowdown = 20.0;
  /// Real time only: a run is judged only when its bench kept real time over it, from the
  /// flight controller's arming to the end of the last step (realtime_validity.hpp): no physics
  /// tick woke more than max_lateness_ms after its deadline, none was skipped. 0: not checked.
  /// 10 ms is ten physics periods at the default 1 kHz and half the flight controller's 20 ms
  /// control period.
  double max_lateness_ms = 10.0;
  /// A run its bench fell behind in goes back to the queue (the same bench may take it again),
  /// at most this many times; the next time it is an error naming the lateness.
  int realtime_reruns = 3;
  /// How long to wait for the timing_statistics window that covers a run's end (the bench
  /// publishes one about every telemetry.statistics_rate_hz period, 1 s by default).
  double realtime_window_wait_s = 2.5;
  std::function<void(const RunnerProgress&)> on_progress;
  /// Called after a run's telemetry.csv is written (e.g. to plot it); folder is absolute.
  std::function<void(const std::string& run_folder)> after_run;
};

/// The configuration leaves a run sets on the bench, as (dotted key, value text), in order:
/// campaign defaults, the run's set, the sweep's values, bench.seed (unless set explicitly).
std::vector<std::pair<std::string, std::string>> run_parameters(const CampaignSpec& campaign,
                                                                const RunPlan& plan);

/// The keys a running bench can change (SET_PARAMETER): its own model, not the flight
/// controller's. Empty when every leaf of every run is changeable, else one line per key that is
/// not, naming run and key.
std::vector<std::string> keys_a_bench_cannot_set(const CampaignSpec& campaign);

class CampaignRunner {
 public:
  CampaignRunner(const CampaignSpec& campaign, BenchClient& client, RunnerOptions options);
  /// Runs every run; writes <out>/campaign.sqlite (as it goes), junit.xml, report.md and
  /// report.html (at the end). Throws std::runtime_error when no bench is heard at all or the
  /// output cannot be written.
  CampaignResult run();

 private:
  const CampaignSpec& campaign_;
  BenchClient& client_;
  RunnerOptions options_;
};

}  // namespace hilbench::server::campaign
