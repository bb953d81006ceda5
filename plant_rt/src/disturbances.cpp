// Disturbances (model in disturbances.hpp). The gust is advanced with the exact discretization
// of the Gauss-Markov process g' = -g / tau + sigma sqrt(2 / tau) n(t):
//   g[k+1] = a g[k] + sigma sqrt(1 - a^2) N(0, 1),  a = exp(-dt / tau)
// whose stationary std is sigma for every dt.
#include "hilbench/plant/disturbances.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hilbench::plant {

DisturbanceModel::DisturbanceModel(const DisturbanceParams& params) : params_(params) {
  if (!(params.gust_std_m_s >= 0.0)) {
    throw std::invalid_argument("DisturbanceModel: gust_std_m_s must be >= 0");
  }
  if (!(params.gust_time_constant_s > 0.0)) {
    throw std::invalid_argument("DisturbanceModel: gust_time_constant_s must be > 0");
  }
}

Eigen::Vector3d DisturbanceModel::angular_acceleration_rad_s2(double time_s) const {
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i) {
    w(i) = params_.sine_amplitude_rad_s2(i) == 0.0
               ? 0.0
               : params_.sine_amplitude_rad_s2(i) *
                     std::sin(params_.sine_frequency_rad_s(i) * time_s + params_.sine_phase_rad(i));
    if (time_s >= params_.step_time_s(i)) w(i) += params_.step_magnitude_rad_s2(i);
  }
  return w;
}

DisturbanceOverStep DisturbanceModel::sample_step(DisturbanceState& state, double time_s,
                                                  double dt_s) const {
  // Tick times n dt and the accumulated next_time_s may differ by rounding only.
  const bool continues = dt_s == state.step_s &&
                         std::abs(time_s - state.next_time_s) <= 1e-9 * std::max(1.0, time_s) &&
                         state.steps_since_anchor < kReanchorSteps;
  if (!continues) {
    for (int i = 0; i < 3; ++i) {
      const double phase = params_.sine_frequency_rad_s(i) * time_s + params_.sine_phase_rad(i);
      state.phasor_sin(i) = std::sin(phase);
      state.phasor_cos(i) = std::cos(phase);
      if (dt_s != state.step_s) {
        state.half_step_cos(i) = std::cos(0.5 * params_.sine_frequency_rad_s(i) * dt_s);
        state.half_step_sin(i) = std::sin(0.5 * params_.sine_frequency_rad_s(i) * dt_s);
      }
    }
    state.step_s = dt_s;
    state.steps_since_anchor = 0;
  }
  DisturbanceOverStep out;
  for (int i = 0; i < 3; ++i) {
    const double c = state.half_step_cos(i);
    const double s = state.half_step_sin(i);
    const double sin_start = state.phasor_sin(i);
    const double cos_start = state.phasor_cos(i);
    const double sin_mid = sin_start * c + cos_start * s;
    const double cos_mid = cos_start * c - sin_start * s;
    const double sin_end = sin_mid * c + cos_mid * s;
    const double cos_end = cos_mid * c - sin_mid * s;
    const double amplitude = params_.sine_amplitude_rad_s2(i);
    const double step = params_.step_magnitude_rad_s2(i);
    const double step_time = params_.step_time_s(i);
    out.start_rad_s2(i) = amplitude * sin_start + (time_s >= step_time ? step : 0.0);
    out.mid_rad_s2(i) = amplitude * sin_mid + (time_s + 0.5 * dt_s >= step_time ? step : 0.0);
    out.end_rad_s2(i) = amplitude * sin_end + (time_s + dt_s >= step_time ? step : 0.0);
    state.phasor_sin(i) = sin_end;
    state.phasor_cos(i) = cos_end;
  }
  state.next_time_s = time_s + dt_s;
  ++state.steps_since_anchor;
  return out;
}

Eigen::Vector3d DisturbanceModel::advance_wind(DisturbanceState& state, double dt_s) const {
  if (params_.gust_std_m_s == 0.0) return params_.wind_mean_ned_m_s;  // no gust: nothing to draw
  const double a = std::exp(-std::max(0.0, dt_s) / params_.gust_time_constant_s);
  const double drive = params_.gust_std_m_s * std::sqrt(1.0 - a * a);
  for (int i = 0; i < 3; ++i) {
    state.gust_ned_m_s(i) = a * state.gust_ned_m_s(i) + drive * standard_normal(state.random);
  }
  return params_.wind_mean_ned_m_s + state.gust_ned_m_s;
}

}  // namespace hilbench::plant
