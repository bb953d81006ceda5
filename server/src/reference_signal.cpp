#include "hilbench/server/reference_signal.hpp"

#include <cmath>

namespace hilbench::server {

controller::AttitudeReference attitude_reference(const std::array<AxisReference, 3>& reference,
                                                 double time_s) {
  constexpr double kRadPerDeg = M_PI / 180.0;
  controller::AttitudeReference out;
  for (int i = 0; i < 3; ++i) {
    const AxisReference& r = reference[i];
    const double step = time_s >= r.step_time_s ? r.step_deg : 0.0;
    out.angle_rad[i] = kRadPerDeg * (r.offset_deg + step);
    if (r.amplitude_deg != 0.0) {
      const double phase = r.frequency_rad_s * time_s + r.phase_rad;
      out.angle_rad[i] += kRadPerDeg * r.amplitude_deg * std::sin(phase);
      out.rate_rad_s[i] = kRadPerDeg * r.amplitude_deg * r.frequency_rad_s * std::cos(phase);
    }
  }
  return out;
}

}  // namespace hilbench::server
