// MEMS IMU: y = Q_lsb(sat((1 + s) x + b + n)) per axis, plus integrated increments
// (equations in imu_model.hpp). Per sample at rate f_s (dt = 1 / f_s):
//   rate noise std       N_d sqrt(f_s)            (white noise of density N_d seen through f_s)
//   increment noise std  N_d sqrt(T_interval)     (the same draw integrated over the interval)
//   bias walk step std   sigma_rw sqrt(dt)        (applied after the sample, so the first sample
//                                                  carries exactly the initial bias)
// Increments are neither saturated nor quantized (DroneCAN carries them as floats).
// The normals are always drawn in the same order (gyro/delta angle, accel/delta velocity, gyro
// walk, accel walk; x y z each), whatever the parameters, so a seed fixes the sequence.
#include "hilbench/plant/imu_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hilbench::plant {
namespace {

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("ImuModel: " + what);
}

void validate_axis(const InertialAxisParams& p, const std::string& name) {
  require(std::isfinite(p.noise_density_per_sqrt_hz) && p.noise_density_per_sqrt_hz >= 0.0,
          name + ".noise_density_per_sqrt_hz must be >= 0");
  require(std::isfinite(p.bias_random_walk_per_sqrt_s) && p.bias_random_walk_per_sqrt_s >= 0.0,
          name + ".bias_random_walk_per_sqrt_s must be >= 0");
  require(std::isfinite(p.lsb) && p.lsb >= 0.0, name + ".lsb must be >= 0");
  require(p.full_scale > 0.0, name + ".full_scale must be > 0");
  require(p.initial_bias.allFinite(), name + ".initial_bias must be finite");
  require(p.scale_error.allFinite(), name + ".scale_error must be finite");
}

Eigen::Vector3d standard_normal3(RandomState& random) {
  const double x = standard_normal(random);
  const double y = standard_normal(random);
  const double z = standard_normal(random);
  return {x, y, z};
}

/// Nearest integer (ties to even) for |x| < 2^51 by the float-adding trick, without a libm call
/// (std::round is not inlined on baseline x86-64). |x| here is at most full_scale / lsb.
double round_to_nearest(double x) {
  constexpr double kShift = 0x1.8p52;
  volatile double shifted = x + kShift;  // volatile: keep the rounding step from being folded
  return shifted - kShift;
}

/// Q_lsb(sat(v)): saturate to +/- full_scale, then round to the nearest LSB (if lsb > 0).
Eigen::Vector3d saturate_quantize(const InertialAxisParams& p, Eigen::Vector3d v) {
  for (int i = 0; i < 3; ++i) {
    v(i) = std::clamp(v(i), -p.full_scale, p.full_scale);
    if (p.lsb > 0.0) v(i) = round_to_nearest(v(i) / p.lsb) * p.lsb;
  }
  return v;
}

Eigen::Vector3d scaled(const InertialAxisParams& p, const Eigen::Vector3d& truth) {
  return (Eigen::Vector3d::Ones() + p.scale_error).cwiseProduct(truth);
}

}  // namespace

ImuModel::ImuModel(const ImuParams& params) : params_(params) {
  require(std::isfinite(params.rate_hz) && params.rate_hz > 0.0, "rate_hz must be > 0");
  validate_axis(params.gyro, "gyro");
  validate_axis(params.accel, "accel");
}

ImuState ImuModel::initial_state(std::uint64_t seed) const {
  ImuState state;
  state.gyro_bias = params_.gyro.initial_bias;
  state.accel_bias = params_.accel.initial_bias;
  state.random = seed_random(seed);
  return state;
}

void ImuModel::accumulate(ImuState& state, const Eigen::Vector3d& omega_body_rad_s,
                          const Eigen::Vector3d& specific_force_body_m_s2, double dt_s) const {
  state.accumulated_angle_rad += omega_body_rad_s * dt_s;
  state.accumulated_velocity_m_s += specific_force_body_m_s2 * dt_s;
  state.accumulated_time_s += dt_s;
}

ImuSample ImuModel::sample(ImuState& state, double time_s, const Eigen::Vector3d& omega_body_rad_s,
                           const Eigen::Vector3d& specific_force_body_m_s2) const {
  const InertialAxisParams& gyro = params_.gyro;
  const InertialAxisParams& accel = params_.accel;
  const double sqrt_rate = std::sqrt(params_.rate_hz);
  const double interval_s = std::max(0.0, state.accumulated_time_s);
  const double sqrt_interval = std::sqrt(interval_s);

  ImuSample out;
  out.time_s = time_s;
  out.integration_interval_s = interval_s;
  // One white-noise draw per axis and sample serves both outputs: the rate sample sees it
  // through the sample rate, the increment integrates it over the interval (the same noise, as
  // in a real part, and std N_d sqrt(T) when T = 1 / f_s).
  const Eigen::Vector3d gyro_noise = standard_normal3(state.random);
  const Eigen::Vector3d accel_noise = standard_normal3(state.random);
  out.gyro_rad_s =
      saturate_quantize(gyro, scaled(gyro, omega_body_rad_s) + state.gyro_bias +
                                  gyro.noise_density_per_sqrt_hz * sqrt_rate * gyro_noise);
  out.accel_m_s2 =
      saturate_quantize(accel, scaled(accel, specific_force_body_m_s2) + state.accel_bias +
                                   accel.noise_density_per_sqrt_hz * sqrt_rate * accel_noise);
  out.delta_angle_rad = scaled(gyro, state.accumulated_angle_rad) + state.gyro_bias * interval_s +
                        gyro.noise_density_per_sqrt_hz * sqrt_interval * gyro_noise;
  out.delta_velocity_m_s = scaled(accel, state.accumulated_velocity_m_s) +
                           state.accel_bias * interval_s +
                           accel.noise_density_per_sqrt_hz * sqrt_interval * accel_noise;

  const double sqrt_dt = 1.0 / sqrt_rate;
  state.gyro_bias += gyro.bias_random_walk_per_sqrt_s * sqrt_dt * standard_normal3(state.random);
  state.accel_bias += accel.bias_random_walk_per_sqrt_s * sqrt_dt * standard_normal3(state.random);

  state.accumulated_angle_rad.setZero();
  state.accumulated_velocity_m_s.setZero();
  state.accumulated_time_s = 0.0;
  return out;
}

}  // namespace hilbench::plant
