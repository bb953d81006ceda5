#include "hilbench/server/campaign/realtime_validity.hpp"

#include <cstdio>

namespace hilbench::server::campaign {

RealtimeValidity judge_realtime(const std::vector<RealtimeWindow>& windows, double from_s,
                                double to_s, double max_lateness_ms) {
  RealtimeValidity v;
  // The run's windows: from the last time bench time went back on (a bench whose time starts
  // over; a real-time bench's time runs on across RESETs, and the overlap test below suffices).
  std::size_t first = 0;
  for (std::size_t i = 1; i < windows.size(); ++i) {
    if (windows[i].t_s < windows[i - 1].t_s) first = i;
  }
  for (std::size_t i = first; i < windows.size(); ++i) {
    const RealtimeWindow& w = windows[i];
    if (w.t_s >= to_s) v.covered = true;
    // The window covers (the previous stamp, its stamp]; the first one taken, from time 0.
    const double begin_s = i > first ? windows[i - 1].t_s : 0.0;
    if (w.t_s < from_s || begin_s >= to_s) continue;
    // The counters are cumulative: this window's share is the rise since the window before
    // (also one from before bench time went back); unknown for the very first window heard.
    if (i > 0 && w.skipped_ticks >= windows[i - 1].skipped_ticks) {
      v.skipped_ticks += w.skipped_ticks - windows[i - 1].skipped_ticks;
    }
    if (w.wake_max_ms > v.worst_wake_ms) {
      v.worst_wake_ms = w.wake_max_ms;
      v.worst_window_s = w.t_s;
    }
  }
  v.on_time = v.worst_wake_ms <= max_lateness_ms && v.skipped_ticks == 0;
  if (!v.on_time) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the bench fell behind real time: a physics tick woke %.1f ms after its "
                  "deadline (limit %g ms) in the statistics window ending at %.3f s of bench "
                  "time; %llu tick(s) skipped over the run",
                  v.worst_wake_ms, max_lateness_ms, v.worst_window_s,
                  static_cast<unsigned long long>(v.skipped_ticks));
    v.reason = text;
  }
  return v;
}

}  // namespace hilbench::server::campaign
