#pragma once
// Sampled-data stability of the attitude loop, per axis, before any run.
//
// Plant per axis (linear, as the controller sees it): angle'' = a u_act, a = aN (1 + delta),
// with u_act the output of an optional first-order actuator lag (time constant tau, the motor
// lag) driven by the zero-order-held command. With a one-sample actuation delay, the command
// computed at sample k is applied from sample k+1 on, and the compensator is fed the input
// really applied. Discretizing the plant exactly over one period and composing it with the
// controller's own step function (the same code that flies, applied to unit state vectors, so
// the analysis cannot drift from the implementation) gives the closed-loop transition matrix
// M(delta); the loop is stable iff the spectral radius of M is < 1.
//
// State of M, x[k] = [angle, rate, (actuator output if tau > 0), e3, previous_e1,
// (z1, z2, previous_u_applied in mode kLqrRobust), (pending command if one-sample delay)],
// i.e. the plant at sample k and the controller state left by sample k-1 (reference 0, the
// measured rate is the true rate). M uses the steady (primed) controller update.
#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "hilbench/controller/attitude_controller.hpp"

namespace hilbench::controller {

struct SampledDataOptions {
  double delta_min = -0.8;
  double delta_max = 0.8;
  int delta_steps = 33;                 ///< grid points including both ends
  double actuator_time_constant_s = 0;  ///< 0 = no actuator lag
  double rate_search_min_hz = 50.0;
  double rate_search_max_hz = 2000.0;
  double rate_search_step_hz = 5.0;
};

struct StabilityPoint {
  double delta = 0.0;
  double spectral_radius = 0.0;
  bool stable = false;
  std::vector<std::complex<double>> eigenvalues;
};

struct DelayCaseStability {
  bool one_sample_delay = false;
  std::vector<StabilityPoint> points;  ///< at the configured rate
  bool stable_over_range = false;      ///< at the configured rate
  double worst_spectral_radius = 0.0;
  double worst_delta = 0.0;
  /// Lowest rate on the search grid stable over the whole delta range; < 0 if none.
  double lowest_stable_rate_hz = -1.0;
  /// Lowest rate r such that every grid rate >= r is stable over the range; < 0 if none.
  double stable_at_and_above_hz = -1.0;
  std::vector<double> unstable_rates_hz;  ///< grid rates with an unstable delta somewhere
};

struct AxisStability {
  int axis = 0;
  AxisLqrDesign design;
  DelayCaseStability no_delay;
  DelayCaseStability one_sample_delay;
};

struct SampledDataReport {
  AttitudeControllerConfig config;
  SampledDataOptions options;
  std::array<AxisStability, 3> axes;
  bool stable_everywhere() const;  ///< configured rate, both delay cases, all axes
};

/// Closed-loop transition matrix for one axis (exposed for tests).
Eigen::MatrixXd closed_loop_matrix(const AttitudeControllerConfig& config, int axis, double delta,
                                   bool one_sample_delay, double actuator_time_constant_s);

SampledDataReport analyze_sampled_data(const AttitudeControllerConfig& config,
                                       const SampledDataOptions& options);

/// The analysis at config.rate_hz alone (no rate search): what a run at that rate will face.
SampledDataReport analyze_at_configured_rate(const AttitudeControllerConfig& config,
                                             SampledDataOptions options);

}  // namespace hilbench::controller
