#pragma once
// MEMS IMU model (6-axis) and magnetometer.
//
// Per axis, with truth x (body rate [rad/s] or specific force [m/s^2]):
//   y = Q_lsb( sat( (1 + s) x + b + n ) )
//   b: initial bias + random walk b[k+1] = b[k] + sigma_rw sqrt(dt) N(0,1)
//   n: white noise of density N_d [unit/sqrt(Hz)] sampled at f_s: std = N_d sqrt(f_s)
//   s: fixed scale-factor error; sat: full-scale range; Q_lsb: rounding to the LSB.
// Integrated increments (what a DroneCAN RawIMU frame carries): the plant truth is accumulated
// every physics step between samples (delta_angle = sum omega dt, delta_velocity = sum f dt), and
// the sample reports the increment over its interval with the same scale error and bias applied
// (bias times interval) plus the noise integrated over the interval.
// Magnetometer: y = R^T m_ned + hard_iron + n, n white with std noise_std_gauss per sample.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hilbench/plant/random.hpp"

namespace hilbench::plant {

struct InertialAxisParams {
  double noise_density_per_sqrt_hz = 0.0;  ///< unit/sqrt(Hz)
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();
  double bias_random_walk_per_sqrt_s = 0.0;               ///< unit/sqrt(s)
  Eigen::Vector3d scale_error = Eigen::Vector3d::Zero();  ///< fraction, e.g. 0.002
  double full_scale = 1e9;                                ///< saturation, +/- unit
  double lsb = 0.0;                                       ///< quantization step, 0 = none
};

struct ImuParams {
  double rate_hz = 1000.0;
  InertialAxisParams gyro;   ///< units rad/s
  InertialAxisParams accel;  ///< units m/s^2
};

struct MagParams {
  double rate_hz = 100.0;
  Eigen::Vector3d field_ned_gauss{0.21, 0.0, 0.43};
  Eigen::Vector3d hard_iron_gauss = Eigen::Vector3d::Zero();
  double noise_std_gauss = 0.0;
};

struct ImuSample {
  double time_s = 0.0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_angle_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_velocity_m_s = Eigen::Vector3d::Zero();
  double integration_interval_s = 0.0;
};

struct ImuState {
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accumulated_angle_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d accumulated_velocity_m_s = Eigen::Vector3d::Zero();
  double accumulated_time_s = 0.0;
  RandomState random{};
};

class ImuModel {
 public:
  explicit ImuModel(const ImuParams& params);  ///< throws std::invalid_argument on bad params
  ImuState initial_state(std::uint64_t seed) const;
  /// Adds one physics step of truth to the increments.
  void accumulate(ImuState& state, const Eigen::Vector3d& omega_body_rad_s,
                  const Eigen::Vector3d& specific_force_body_m_s2, double dt_s) const;
  /// Produces a sample from the current truth and the accumulated increments, then resets them.
  ImuSample sample(ImuState& state, double time_s, const Eigen::Vector3d& omega_body_rad_s,
                   const Eigen::Vector3d& specific_force_body_m_s2) const;
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
};

struct MagState {
  RandomState random{};
};

class MagnetometerModel {
 public:
  explicit MagnetometerModel(const MagParams& params);
  MagState initial_state(std::uint64_t seed) const;
  Eigen::Vector3d sample_gauss(MagState& state, const Eigen::Quaterniond& q_world_from_body) const;
  const MagParams& params() const { return params_; }

 private:
  MagParams params_;
};

}  // namespace hilbench::plant
