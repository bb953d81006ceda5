#pragma once
// Judging a step of a run from its telemetry (run_telemetry.hpp). Every check looks at the
// window [step start + window_from_s, step start + window_to_s] of bench time; e is the
// tracking error reference - angle (yaw wrapped):
//
//   max_abs_error_deg        max |e|
//   rms_error_deg            sqrt(mean e^2)
//   overshoot_percent        the axis's step of size A at t0 = start + at_s: the peak of
//                            (angle - r(t0-)) sgn A after t0, beyond |A|, as 100 (peak - |A|) / |A|
//                            (0 when it never passes |A|)
//   settling_time_s          from t0 to the last sample with |e| > band_deg (0: never outside);
//                            still outside at the window's end: the check fails, "not settled"
//   steady_state_error_deg   mean |e| over the window's last last_s
//   saturation_fraction      ESC samples with any rotor at raw 0 or >= 8191 (full) while the
//                            flight controller is armed, over all ESC samples in the window
//   closed_loop_latency_ms   the largest closed-loop p99 of the bench's 1 s timing windows
//                            ending in the window
//   max_abs_altitude_error_m max |altitude reference - altitude|
//   no_failsafe              no sample with a failsafe
//   failsafe_within_s        time from the step's first fault taking effect (its
//                            fault_injected event) to the first sample with a failsafe
//   esc_timeout_within_s     the same, to the first ESC sample with that motor timed out
//   max_tilt_deg             max(|pitch|, |roll|)
// A check without data in its window (no samples, no fault event) fails and says so: a check
// never passes on missing telemetry.
#include <vector>

#include "hilbench/server/campaign/campaign_results.hpp"
#include "hilbench/server/campaign/campaign_spec.hpp"
#include "hilbench/server/campaign/run_telemetry.hpp"

namespace hilbench::server::campaign {

struct StepTiming {
  double start_s = 0.0;  ///< bench time the step's references took effect
  /// Bench time each of the step's faults took effect (its fault_injected event), in the order
  /// of StepSpec::faults; < 0 when never seen.
  std::vector<double> fault_at_s;
};

/// One verdict per check of the step, in the step's order, and the step's metrics (the measured
/// value of every check, and max |e| per axis over the whole step).
StepResult evaluate_step(const StepSpec& step, const StepTiming& timing,
                         const RunTelemetry& telemetry, std::vector<CheckVerdict>& verdicts);

}  // namespace hilbench::server::campaign
