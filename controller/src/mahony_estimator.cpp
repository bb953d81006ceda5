#include "hilbench/controller/mahony_estimator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hilbench/controller/euler.hpp"

namespace hilbench::controller {
namespace {

void require_non_negative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("estimator ") + name +
                                " must be a finite non-negative number, got " +
                                std::to_string(value));
  }
}

// Horizontal unit vector of v, or zero when v is (nearly) vertical.
Eigen::Vector3d horizontal_unit(const Eigen::Vector3d& v_ned) {
  const Eigen::Vector3d h(v_ned.x(), v_ned.y(), 0.0);
  const double norm = h.norm();
  return norm > 1e-9 ? Eigen::Vector3d(h / norm) : Eigen::Vector3d::Zero();
}

// q <- q (x) exp(rotation_body_rad / 2): the exact rotation for a rate held over the step.
// For the small angles of one sample (< 1e-3 rad) the series of cos(a/2) and sin(a/2)/a are exact
// to double precision and avoid the trigonometric calls.
void rotate_by(Eigen::Quaterniond& q, const Eigen::Vector3d& rotation_body_rad) {
  const double a2 = rotation_body_rad.squaredNorm();
  double w = 0.0;
  double s = 0.0;  // sin(a/2) / a
  if (a2 < 1e-6) {
    w = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
    s = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
  } else {
    const double a = std::sqrt(a2);
    w = std::cos(0.5 * a);
    s = std::sin(0.5 * a) / a;
  }
  const Eigen::Vector3d v = s * rotation_body_rad;
  q = q * Eigen::Quaterniond(w, v.x(), v.y(), v.z());
  q.normalize();
}

}  // namespace

MahonyEstimator::MahonyEstimator(const MahonyParams& params, const Eigen::Vector3d& field_ned_gauss)
    : params_(params), field_ned_horizontal_unit_(horizontal_unit(field_ned_gauss)) {
  require_non_negative(params.proportional_gain, "proportional_gain");
  require_non_negative(params.integral_gain, "integral_gain");
  require_non_negative(params.accel_weight, "accel_weight");
  require_non_negative(params.mag_weight, "mag_weight");
  require_non_negative(params.accel_gate_fraction, "accel_gate_fraction");
  require_non_negative(params.max_bias_rad_s, "max_bias_rad_s");
  require_non_negative(params.startup_gain_multiplier, "startup_gain_multiplier");
  require_non_negative(params.startup_time_s, "startup_time_s");
  require_non_negative(params.drag_velocity_gain_1_s, "drag_velocity_gain_1_s");
  require_non_negative(params.drag_tilt_weight, "drag_tilt_weight");
  if (params.drag_velocity_gain_1_s > 0.0 && !(params.linear_drag_per_mass_1_s.minCoeff() > 0.0)) {
    throw std::invalid_argument("estimator: drag aiding needs linear_drag_per_mass_1_s > 0");
  }
  if (!(params.gravity_m_s2 > 0.0)) throw std::invalid_argument("estimator gravity must be > 0");
  if (params.mag_weight > 0.0 && field_ned_horizontal_unit_.isZero()) {
    throw std::invalid_argument(
        "estimator: the magnetic field has no horizontal component, it cannot give yaw");
  }
}

void MahonyEstimator::initialize(EstimatorState& state, const Eigen::Vector3d& accel_m_s2,
                                 const Eigen::Vector3d* mag_gauss) const {
  // At rest the accelerometer reads -g expressed in body axes: f = R^T [0 0 -g].
  const Eigen::Vector3d down_body = -accel_m_s2.normalized();  // R^T e_z: world down in body axes
  const double roll_rad = std::atan2(down_body.y(), down_body.z());
  const double pitch_rad = std::atan2(-down_body.x(), std::hypot(down_body.y(), down_body.z()));
  double yaw_rad = 0.0;
  if (mag_gauss != nullptr && params_.mag_weight > 0.0) {
    // Level the measured field with roll and pitch, then compare its heading with the world's.
    const Eigen::Quaterniond tilt = quaternion_from_euler_paper({pitch_rad, roll_rad, 0.0});
    const Eigen::Vector3d level = tilt * (*mag_gauss);
    yaw_rad = std::atan2(field_ned_horizontal_unit_.y(), field_ned_horizontal_unit_.x()) -
              std::atan2(level.y(), level.x());
    yaw_rad = std::remainder(yaw_rad, 2.0 * M_PI);
  }
  state.q_world_from_body = quaternion_from_euler_paper({pitch_rad, roll_rad, yaw_rad});
  state.gyro_bias_rad_s.setZero();
  state.corrected_rate_rad_s.setZero();
  state.velocity_body_m_s.setZero();
  restart_mean_rate(state);
  state.time_since_initialization_s = 0.0;
  state.initialized = true;
}

void MahonyEstimator::update(EstimatorState& state, const Eigen::Vector3d& gyro_rad_s,
                             const Eigen::Vector3d& accel_m_s2, const Eigen::Vector3d* mag_gauss,
                             double dt_s) const {
  if (!state.initialized) initialize(state, accel_m_s2, mag_gauss);
  // 1. Propagate over the interval that ends with this sample, with the bias-corrected gyro.
  state.corrected_rate_rad_s = gyro_rad_s - state.gyro_bias_rad_s;
  state.rate_integral_rad += state.corrected_rate_rad_s * dt_s;
  state.rate_integral_time_s += dt_s;
  rotate_by(state.q_world_from_body, state.corrected_rate_rad_s * dt_s);

  // 2. Compare the vector measurements of this instant with the propagated attitude.
  const Eigen::Matrix3d r_world_from_body = state.q_world_from_body.toRotationMatrix();
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  const double accel_norm = accel_m_s2.norm();
  const double gate = params_.accel_gate_fraction * params_.gravity_m_s2;
  const Eigen::Vector3d predicted_down = r_world_from_body.transpose().col(2);
  const bool starting = state.time_since_initialization_s < params_.startup_time_s;
  const bool in_gate = accel_norm > 1e-6 && std::abs(accel_norm - params_.gravity_m_s2) <= gate;
  const double a = params_.drag_velocity_gain_1_s;
  if (a > 0.0) {
    // Drag aiding: propagate v_hat over the interval, then its innovation r (header comment).
    const Eigen::Vector2d& mu = params_.linear_drag_per_mass_1_s;
    Eigen::Vector2d& v = state.velocity_body_m_s;
    const double wz = state.corrected_rate_rad_s.z();
    v += dt_s * (accel_m_s2.head<2>() + params_.gravity_m_s2 * predicted_down.head<2>() -
                 Eigen::Vector2d(-wz * v.y(), wz * v.x()));
    if (in_gate) {
      const Eigen::Vector2d r = accel_m_s2.head<2>() + mu.cwiseProduct(v);
      const Eigen::Vector2d a_over_mu = a * mu.cwiseInverse();
      v -= dt_s * a_over_mu.cwiseProduct(r);
      if (!starting) {
        const Eigen::Vector2d delta = -a_over_mu.cwiseProduct(r) / params_.gravity_m_s2;
        correction += params_.drag_tilt_weight *
                      Eigen::Vector3d(delta.x(), delta.y(), 0.0).cross(predicted_down);
      }
    }
  }
  if (in_gate && (a == 0.0 || starting)) {
    const Eigen::Vector3d measured_down = -accel_m_s2 / accel_norm;
    correction += params_.accel_weight * measured_down.cross(predicted_down);
  }
  if (mag_gauss != nullptr && params_.mag_weight > 0.0) {
    // Only the horizontal (world) part of the measured field carries yaw information; the
    // cross product of two horizontal vectors is vertical, so this corrects yaw only.
    const Eigen::Vector3d measured_h = horizontal_unit(r_world_from_body * (*mag_gauss));
    if (!measured_h.isZero()) {
      const Eigen::Vector3d error_world = measured_h.cross(field_ned_horizontal_unit_);
      correction += params_.mag_weight * (r_world_from_body.transpose() * error_world);
    }
  }

  // 3. Integral (bias) and proportional feedback.
  state.gyro_bias_rad_s -= params_.integral_gain * correction * dt_s;
  state.gyro_bias_rad_s =
      state.gyro_bias_rad_s.cwiseMax(-params_.max_bias_rad_s).cwiseMin(params_.max_bias_rad_s);
  const double gain =
      params_.proportional_gain * (starting ? params_.startup_gain_multiplier : 1.0);
  rotate_by(state.q_world_from_body, gain * correction * dt_s);
  state.time_since_initialization_s += dt_s;
}

Eigen::Vector3d MahonyEstimator::mean_rate_rad_s(const EstimatorState& state) const {
  if (!params_.mean_rate_over_period || !(state.rate_integral_time_s > 0.0)) {
    return state.corrected_rate_rad_s;
  }
  return state.rate_integral_rad / state.rate_integral_time_s;
}

void MahonyEstimator::restart_mean_rate(EstimatorState& state) {
  state.rate_integral_rad.setZero();
  state.rate_integral_time_s = 0.0;
}

}  // namespace hilbench::controller
