#include "hilbench/server/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace hilbench::server {

void MetricsAccumulator::add(const std::array<double, 3>& error_deg,
                             const std::array<double, 3>& estimated_error_deg,
                             const std::array<double, 3>& u, const std::array<double, 3>& u_no,
                             const std::array<double, 3>& u_rc,
                             const std::array<bool, 3>& axis_saturated, bool any_saturation,
                             bool collective_trimmed, double altitude_error_m, double dt_s) {
  for (int i = 0; i < 3; ++i) {
    AxisMetrics& a = axes_[i];
    sum_sq_[i] += error_deg[i] * error_deg[i];
    sum_sq_estimated_[i] += estimated_error_deg[i] * estimated_error_deg[i];
    a.max_abs_error_deg = std::max(a.max_abs_error_deg, std::abs(error_deg[i]));
    a.max_abs_estimated_error_deg =
        std::max(a.max_abs_estimated_error_deg, std::abs(estimated_error_deg[i]));
    a.max_abs_u = std::max(a.max_abs_u, std::abs(u[i]));
    a.max_abs_u_no = std::max(a.max_abs_u_no, std::abs(u_no[i]));
    a.max_abs_u_rc = std::max(a.max_abs_u_rc, std::abs(u_rc[i]));
    if (axis_saturated[i]) a.saturation_time_s += dt_s;
  }
  if (any_saturation) saturation_time_s_ += dt_s;
  if (collective_trimmed) collective_trim_time_s_ += dt_s;
  max_abs_altitude_error_m_ = std::max(max_abs_altitude_error_m_, std::abs(altitude_error_m));
  ++samples_;
}

RunMetrics MetricsAccumulator::finish(RunMetrics base) const {
  base.axes = axes_;
  for (int i = 0; i < 3; ++i) {
    if (samples_ > 0) {
      base.axes[i].rms_error_deg = std::sqrt(sum_sq_[i] / static_cast<double>(samples_));
      base.axes[i].rms_estimated_error_deg =
          std::sqrt(sum_sq_estimated_[i] / static_cast<double>(samples_));
    }
  }
  base.metric_samples = samples_;
  base.saturation_time_s = saturation_time_s_;
  base.collective_trim_time_s = collective_trim_time_s_;
  base.max_abs_altitude_error_m = max_abs_altitude_error_m_;
  return base;
}

}  // namespace hilbench::server
