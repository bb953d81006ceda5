#pragma once
// External disturbances as functions of time.
//
// Angular-acceleration disturbances w_i [rad/s^2] (paper order [pitch, roll, yaw]) enter the
// plant as body torques J w (so with nominal inertia they add exactly w to the angular
// acceleration, as in the paper's eq. 3):
//   sinusoids  w_i(t) = A_i sin(omega_i t + phase_i)  (paper: 2 sin 10t, 10 cos 10t, 20 sin 10t)
//   steps      w_i(t) = S_i for t >= t_step_i
// Wind [m/s, NED]: mean + gust, the gust a first-order Gauss-Markov process per axis
//   g' = -g / tau_gust + sigma sqrt(2 / tau_gust) n(t)  (stationary std sigma),
// advanced once per physics step with the run's seeded generator; wind enters the plant through
// the linear drag on the air-relative velocity.
#include <Eigen/Core>

#include "hilbench/plant/random.hpp"

namespace hilbench::plant {

struct DisturbanceParams {
  Eigen::Vector3d sine_amplitude_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d sine_frequency_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d sine_phase_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d step_magnitude_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d step_time_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_mean_ned_m_s = Eigen::Vector3d::Zero();
  double gust_std_m_s = 0.0;
  double gust_time_constant_s = 1.0;
};

struct DisturbanceState {
  Eigen::Vector3d gust_ned_m_s = Eigen::Vector3d::Zero();
  RandomState random{};
};

class DisturbanceModel {
 public:
  explicit DisturbanceModel(const DisturbanceParams& params);  ///< throws on negative std/tau
  /// Paper-order angular acceleration disturbance at time t.
  Eigen::Vector3d angular_acceleration_rad_s2(double time_s) const;
  /// Advances the gust by dt and returns the total wind.
  Eigen::Vector3d advance_wind(DisturbanceState& state, double dt_s) const;
  const DisturbanceParams& params() const { return params_; }

 private:
  DisturbanceParams params_;
};

}  // namespace hilbench::plant
