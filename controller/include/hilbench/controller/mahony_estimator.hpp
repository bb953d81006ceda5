#pragma once
// Attitude estimation from IMU (and optionally magnetometer) samples: a Mahony-type
// complementary filter on SO(3) with gyro-bias estimation (Mahony, Hamel, Pflimlin 2008).
//
// With q the estimate (world-from-body), v_a = R^T [0 0 -1] the predicted direction of the
// specific force at rest (up in NED is -z, the accelerometer reads -g e_z in body axes) and
// a_hat = -accel/|accel| the measured one, m the measured magnetic field and b_hat the predicted
// one (world field with its vertical part removed, rotated into body axes, likewise projected):
//   e     = k_acc (a_hat x v_a) + k_mag ((m_h x b_h))          [body, rad]
//   b'    = -k_i e                                              (gyro bias estimate)
//   omega = gyro - b + k_p e
//   q'    = 1/2 q (x) [0, omega]
// Discretely, per sample: propagate q with gyro - b over the interval ending at the sample,
// compute e from that sample's vectors at the propagated attitude, then apply b and k_p e.
// The accelerometer correction is faded out when |accel| differs from g by more than
// accel_gate_fraction (in free fall or under hard manoeuvre it is not a gravity reference). The
// magnetometer only corrects yaw: its vector is projected onto the horizontal plane.
//
// Immutable after construction; update() does not allocate, lock or throw.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hilbench::controller {

struct MahonyParams {
  double proportional_gain = 1.0;  ///< k_p [1/s]
  double integral_gain = 0.05;     ///< k_i [1/s^2]
  double accel_weight = 1.0;       ///< k_acc
  double mag_weight = 0.1;         ///< k_mag, 0 disables the magnetometer
  double accel_gate_fraction = 0.15;
  double gravity_m_s2 = 9.80665;
  double max_bias_rad_s = 0.1;  ///< the bias estimate is clamped to +/- this
  /// For the first startup_time_s after initialization k_p and k_mag are multiplied by
  /// startup_gain_multiplier, so that the one-sample initial attitude (noisy) converges within
  /// a fraction of a second, as autopilots do at boot.
  double startup_gain_multiplier = 10.0;
  double startup_time_s = 1.0;
};

struct EstimatorState {
  Eigen::Quaterniond q_world_from_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d corrected_rate_rad_s = Eigen::Vector3d::Zero();  ///< gyro - bias, body axes
  Eigen::Vector3d magnetic_reference_body = Eigen::Vector3d::Zero();
  double time_since_initialization_s = 0.0;
  bool initialized = false;
};

class MahonyEstimator {
 public:
  /// Throws std::invalid_argument naming the parameter when a gain is negative.
  explicit MahonyEstimator(const MahonyParams& params,
                           const Eigen::Vector3d& field_ned_gauss = {0.21, 0.0, 0.43});

  /// Initializes roll and pitch from the accelerometer and yaw from the magnetometer (or 0).
  void initialize(EstimatorState& state, const Eigen::Vector3d& accel_m_s2,
                  const Eigen::Vector3d* mag_gauss) const;

  /// One update with gyro [rad/s], accel [m/s^2] in body axes over dt_s; mag may be null.
  void update(EstimatorState& state, const Eigen::Vector3d& gyro_rad_s,
              const Eigen::Vector3d& accel_m_s2, const Eigen::Vector3d* mag_gauss,
              double dt_s) const;

  const MahonyParams& params() const { return params_; }

 private:
  MahonyParams params_;
  Eigen::Vector3d field_ned_horizontal_unit_;
};

}  // namespace hilbench::controller
