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
// Drag aiding (drag_velocity_gain_1_s = a > 0). A multirotor's accelerometer reads thrust
// (body z) and rotor drag only: a_xy = -mu v_xy, with v the body velocity (air-relative) and
// mu = linear drag / mass [1/s]. At rest a_xy = -g d_xy (d = R^T e_z, world down in body axes),
// so the quasi-static term above sees a tilt error only once the drag has built up (1/mu = 8 s
// for the bench's vehicle): with the controller holding the estimate level, tilt error and
// velocity form the mode s^2 + mu s + k_p mu (0.35 rad/s, damping 0.18). Drag aiding replaces
// the accelerometer term by an observer on the body horizontal velocity (Leishman et al. 2014):
//   v_hat' = a_xy + g d_hat_xy - (omega x v_hat)_xy - (a / mu) r,   r = a_xy + mu v_hat   [m/s^2]
//   e    += k_d ((delta, 0) x d_hat),  delta = -(a / (mu g)) r   [rad: the tilt error estimate]
// (v_z taken as 0; k_d = drag_tilt_weight in place of k_acc). With r = -mu (v - v_hat) the tilt
// and velocity errors obey s^2 + a s + k_p k_d a = 0; an accelerometer bias b still leaves the
// tilt error b / g. delta's white noise is a / mu times the quasi-static term's, so the gains
// trade the gyro's angle random walk against it: the steady-state Kalman gains for the bench's
// IMU (both noise densities, the gyro bias walk) are a = 0.6, k_p k_d = 0.3 (poles
// -0.3 +- 0.3j rad/s without the bias integrator) and k_i = 0.11 k_p. While starting
// (startup_time_s) the quasi-static term is used: at boot the vehicle rests.
//
// Rate for a slower controller (mean_rate_over_period): the body rate handed to a controller
// that runs every n IMU samples is the mean of gyro - b over those samples (the delta angle over
// the period, as RawIMU's integral carries it), not the last sample: the last sample aliases
// the gyro's white noise up to the IMU's Nyquist frequency into the controller's band (sqrt(n)
// times the noise: 4.5x at 1 kHz / 50 Hz), which the rate feedback turns into attitude motion.
// The mean lags by half a controller period; at the IMU's rate it is the last sample.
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
  double drag_velocity_gain_1_s = 0.0;  ///< a [1/s]; 0: quasi-static accelerometer term
  double drag_tilt_weight = 0.3;        ///< k_d, the drag-aided term's k_acc
  /// mu = linear drag / mass, body x and y [1/s] (the bench sets it from the vehicle).
  Eigen::Vector2d linear_drag_per_mass_1_s{0.125, 0.125};
  bool mean_rate_over_period = false;  ///< mean_rate_rad_s(): the mean since restart_mean_rate()
};

struct EstimatorState {
  Eigen::Quaterniond q_world_from_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d corrected_rate_rad_s = Eigen::Vector3d::Zero();  ///< gyro - bias, body axes
  Eigen::Vector3d magnetic_reference_body = Eigen::Vector3d::Zero();
  Eigen::Vector2d velocity_body_m_s = Eigen::Vector2d::Zero();  ///< drag aiding's v_hat, x y
  Eigen::Vector3d rate_integral_rad = Eigen::Vector3d::Zero();  ///< sum of (gyro - b) dt
  double rate_integral_time_s = 0.0;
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

  /// The body rate for a controller tick: corrected_rate_rad_s, or with mean_rate_over_period
  /// its mean since restart_mean_rate() (corrected_rate_rad_s before any sample).
  Eigen::Vector3d mean_rate_rad_s(const EstimatorState& state) const;
  /// Starts the next controller period's mean.
  static void restart_mean_rate(EstimatorState& state);

  const MahonyParams& params() const { return params_; }

 private:
  MahonyParams params_;
  Eigen::Vector3d field_ned_horizontal_unit_;
};

}  // namespace hilbench::controller
