#pragma once
// Whether a real-time bench kept real time over a run: a verdict is the flight controller's only
// when the plant it flew against ran on time.
//
// A real-time bench runs its physics ticks on an absolute schedule; when its thread is held up
// (here: a virtual machine whose vCPU the hypervisor takes away, SCHED_FIFO or not), the ticks
// due meanwhile run late, back to back (realtime.overrun_policy catch_up), or beyond
// max_catch_up_ticks are skipped and the schedule re-based. The flight controller then sees the
// sensor stream stop and resume in a burst: a 47 ms hold-up on this project's 2-core VM latched
// hexa-fc's 50 ms IMU-silence failsafe in a hover, with no fault injected (measured, see
// docs/timing.md "When the host holds the bench up"). Such a run says nothing about the flight
// controller.
//
// Evidence: hilbench/timing_statistics, about once a second: per window, the physics loop's
// latest wake-up (wake_max_us, against its absolute deadline) and the skipped-tick counter
// (cumulative since the bench started). A window stamped t (bench time) covers the ticks after
// the previous window's stamp up to t.
//
// The rule, over [from_s, to_s] of bench time: every window that covers part of it must have
// wake_max <= max_lateness_ms, and no window may add skipped ticks. The windows are taken in the
// order they arrived, from the last time bench time went back on (a bench whose time starts
// over: the windows before belong to an earlier run). `covered` says whether a window at or
// after to_s arrived (the end of the run judged too). Plain function: O(windows).
#include <cstdint>
#include <string>
#include <vector>

#include "hilbench/server/campaign/run_telemetry.hpp"

namespace hilbench::server::campaign {

struct RealtimeValidity {
  bool on_time = true;              ///< no window over the interval late or with skipped ticks
  bool covered = false;             ///< a window stamped at or after to_s was there
  double worst_wake_ms = 0.0;       ///< the latest wake-up of the windows over the interval
  std::uint64_t skipped_ticks = 0;  ///< ticks skipped over the interval
  double worst_window_s = 0.0;      ///< the stamp of the window with worst_wake_ms
  std::string reason;               ///< why not on time, naming lateness, limit and window
};

RealtimeValidity judge_realtime(const std::vector<RealtimeWindow>& windows_in_arrival_order,
                                double from_s, double to_s, double max_lateness_ms);

}  // namespace hilbench::server::campaign
