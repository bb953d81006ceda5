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
