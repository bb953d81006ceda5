#pragma once
// The figures a run is judged by, accumulated on every controller tick with t >= settle time:
// per axis RMS and max |e1| of the TRUE attitude error (what the vehicle really did) and of the
// error the controller saw (estimate; equal to the truth in true_state feedback), max |u| of the
// total, nominal and compensating inputs, and the time the mixer spent saturating that axis.
#include <array>
#include <cstdint>

namespace hilbench::server {

struct AxisMetrics {
  double rms_error_deg = 0.0;
  double max_abs_error_deg = 0.0;
  double rms_estimated_error_deg = 0.0;
  double max_abs_estimated_error_deg = 0.0;
  double max_abs_u = 0.0;
  double max_abs_u_no = 0.0;
  double max_abs_u_rc = 0.0;
  double saturation_time_s = 0.0;
};

struct RunMetrics {
  std::array<AxisMetrics, 3> axes{};
  double saturation_time_s = 0.0;  ///< any mixer saturation, whole run after settling
  double collective_trim_time_s = 0.0;
  double max_abs_altitude_error_m = 0.0;
  double simulated_time_s = 0.0;
  std::uint64_t physics_steps = 0;
  std::uint64_t controller_steps = 0;
  std::uint64_t metric_samples =
      0;                  ///< controller ticks after settling; 0: no metrics (null in JSON)
  bool diverged = false;  ///< stopped early: attitude beyond 80 deg or a non-finite state
  double diverged_at_s = 0.0;
};

/// Accumulates sums; finish() turns them into RMS values.
class MetricsAccumulator {
 public:
  void add(const std::array<double, 3>& error_deg, const std::array<double, 3>& estimated_error_deg,
           const std::array<double, 3>& u, const std::array<double, 3>& u_no,
           const std::array<double, 3>& u_rc, const std::array<bool, 3>& axis_saturated,
           bool any_saturation, bool collective_trimmed, double altitude_error_m, double dt_s);
  RunMetrics finish(RunMetrics base) const;

 private:
  std::array<AxisMetrics, 3> axes_{};
  std::array<double, 3> sum_sq_{};
  std::array<double, 3> sum_sq_estimated_{};
  double saturation_time_s_ = 0.0;
  double collective_trim_time_s_ = 0.0;
  double max_abs_altitude_error_m_ = 0.0;
  std::uint64_t samples_ = 0;
};

}  // namespace hilbench::server
