#pragma once
// Thrust / altitude-hold channel: makes hover meaningful while the attitude loop is under test.
//
// Altitude h = -z_ned [m], climb rate h' [m/s]. A PID on the altitude error gives a vertical
// acceleration demand, tilt-compensated into a collective thrust:
//   a_up = k_p (h_ref - h) + k_d (h'_ref - h') + k_i integral(h_ref - h)
//   T    = m_nominal (g + a_up) / max(cos(theta) cos(phi), min_tilt_cosine),  T in [0, T_max]
// The integral stops growing while T is clamped (anti-windup). With h_ref following a ramp this
// also serves take-off from the ground.
//
// Immutable; state apart; step() does not allocate or throw.
#include <Eigen/Core>

namespace hilbench::controller {

struct AltitudeHoldParams {
  double mass_kg = 2.0;  ///< nominal mass the controller believes
  double gravity_m_s2 = 9.80665;
  double proportional_gain_1_s2 = 4.0;  ///< k_p [1/s^2]
  double derivative_gain_1_s = 4.0;     ///< k_d [1/s]
  double integral_gain_1_s3 = 1.0;      ///< k_i [1/s^3]
  double max_thrust_n = 48.0;           ///< all rotors at full speed
  double min_tilt_cosine = 0.5;
};

struct AltitudeHoldState {
  double integral_m_s = 0.0;
};

class AltitudeHold {
 public:
  explicit AltitudeHold(const AltitudeHoldParams& params);  ///< throws on non-positive mass etc.
  /// Collective thrust [N] for the attitude euler_paper_rad = [theta phi psi].
  double step(AltitudeHoldState& state, double altitude_ref_m, double climb_rate_ref_m_s,
              double altitude_m, double climb_rate_m_s, const Eigen::Vector3d& euler_paper_rad,
              double dt_s) const;
  const AltitudeHoldParams& params() const { return params_; }

 private:
  AltitudeHoldParams params_;
};

}  // namespace hilbench::controller
