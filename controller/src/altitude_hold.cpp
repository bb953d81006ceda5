#include "hilbench/controller/altitude_hold.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hilbench::controller {

AltitudeHold::AltitudeHold(const AltitudeHoldParams& params) : params_(params) {
  if (!(params.mass_kg > 0) || !(params.gravity_m_s2 > 0) || !(params.max_thrust_n > 0)) {
    throw std::invalid_argument("altitude hold: mass, gravity and max thrust must be > 0");
  }
  if (params.proportional_gain_1_s2 < 0 || params.derivative_gain_1_s < 0 ||
      params.integral_gain_1_s3 < 0) {
    throw std::invalid_argument("altitude hold: gains must be >= 0");
  }
  if (!(params.min_tilt_cosine > 0 && params.min_tilt_cosine <= 1)) {
    throw std::invalid_argument("altitude hold: min_tilt_cosine must be in (0, 1]");
  }
}

double AltitudeHold::step(AltitudeHoldState& state, double altitude_ref_m,
                          double climb_rate_ref_m_s, double altitude_m, double climb_rate_m_s,
                          const Eigen::Vector3d& euler_paper_rad, double dt_s) const {
  const double error_m = altitude_ref_m - altitude_m;
  const double accel_up_m_s2 = params_.proportional_gain_1_s2 * error_m +
                               params_.derivative_gain_1_s * (climb_rate_ref_m_s - climb_rate_m_s) +
                               params_.integral_gain_1_s3 * state.integral_m_s;
  const double tilt_cosine = std::max(std::cos(euler_paper_rad[0]) * std::cos(euler_paper_rad[1]),
                                      params_.min_tilt_cosine);
  const double thrust_n = params_.mass_kg * (params_.gravity_m_s2 + accel_up_m_s2) / tilt_cosine;
  const double clamped_n = std::clamp(thrust_n, 0.0, params_.max_thrust_n);
  // Anti-windup: integrate only while the output is not clamped, or when it pulls back.
  const bool clamped_high = thrust_n > params_.max_thrust_n && error_m > 0;
  const bool clamped_low = thrust_n < 0.0 && error_m < 0;
  if (!clamped_high && !clamped_low) state.integral_m_s += error_m * dt_s;
  return clamped_n;
}

}  // namespace hilbench::controller
