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

/// The disturbance at the start, middle and end of one integration step (RK4's stage times).
struct DisturbanceOverStep {
  Eigen::Vector3d start_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mid_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d end_rad_s2 = Eigen::Vector3d::Zero();
};

struct DisturbanceState {
  Eigen::Vector3d gust_ned_m_s = Eigen::Vector3d::Zero();
  RandomState random{};
  // Sinusoid phasors sin/cos(omega t + phase) at next_time_s, advanced by rotation (see
  // sample_step); re-anchored with exact sin/cos every kReanchorSteps steps.
  Eigen::Vector3d phasor_sin = Eigen::Vector3d::Zero();
  Eigen::Vector3d phasor_cos = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_step_cos = Eigen::Vector3d::Ones();
  Eigen::Vector3d half_step_sin = Eigen::Vector3d::Zero();
  double step_s = 0.0;
  double next_time_s = -1.0;
  int steps_since_anchor = 0;
};

class DisturbanceModel {
 public:
  explicit DisturbanceModel(const DisturbanceParams& params);  ///< throws on negative std/tau
  /// Paper-order angular acceleration disturbance at time t.
  Eigen::Vector3d angular_acceleration_rad_s2(double time_s) const;
  /// The disturbance over the step [t, t + dt]. For consecutive steps of one dt the sinusoids
  /// are advanced by rotating their phasors (sin(a + b) = sin a cos b + cos a sin b) instead of
  /// calling sin three times per axis; exact sin/cos re-anchor them every kReanchorSteps steps,
  /// so the rounding drift stays below 1e-13. Any other call pattern evaluates them directly.
  DisturbanceOverStep sample_step(DisturbanceState& state, double time_s, double dt_s) const;
  static constexpr int kReanchorSteps = 1000;
  /// Advances the gust by dt and returns the total wind.
  Eigen::Vector3d advance_wind(DisturbanceState& state, double dt_s) const;
  const DisturbanceParams& params() const { return params_; }

 private:
  DisturbanceParams params_;
};

}  // namespace hilbench::plant
