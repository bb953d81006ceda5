#pragma once
// The paper's robust optimal attitude controller: per axis u = u_NO + u_RC (eq. 4), u_NO = -K e
// (eq. 6), u_RC from the robust compensator (eq. 8). Axes in paper order [pitch, roll, yaw].
//
// Per step, for each axis i:
//   e1 = angle - ref (yaw wrapped to [-pi, pi)),  e2 = angle_rate - ref_rate,
//   e3[k] = e3[k-1] + T e1[k-1]            (euler)
//         = e3[k-1] + T (e1[k-1] + e1[k])/2 (zoh, tustin; the first sample adds nothing)
//   u_NO = -K e,  u_RC = compensator.step(e1) (zero in mode kLqr),  u = u_NO + u_RC.
// The caller applies u (the mixer may saturate it) and must then call record_applied() with the
// input really applied, which the compensator needs (see robust_compensator.hpp).
//
// Immutable after construction; state lives in AttitudeControllerState. step() does not
// allocate, lock or throw.
#include <Eigen/Core>
#include <array>

#include "hilbench/controller/discretization.hpp"
#include "hilbench/controller/lqr.hpp"
#include "hilbench/controller/robust_compensator.hpp"

namespace hilbench::controller {

enum class ControlMode { kLqr, kLqrRobust };

struct AttitudeControllerConfig {
  Eigen::Vector3d a_nominal{2.9630, 1.8286, 0.3626};  ///< paper order
  std::array<AxisLqrWeights, 3> lqr{};
  Eigen::Vector3d f_l_rad_s{1000.0, 1000.0, 1000.0};
  Eigen::Vector3d f_s_rad_s{200.0, 200.0, 200.0};
  ControlMode mode = ControlMode::kLqrRobust;
  double rate_hz = 1000.0;  ///< 50 .. 2000
  Discretization discretization = Discretization::kTustin;
};

struct AttitudeControllerState {
  Eigen::Vector3d e3 = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_e1 = Eigen::Vector3d::Zero();
  std::array<CompensatorState, 3> compensator{};
  bool primed = false;
};

struct AttitudeReference {
  Eigen::Vector3d angle_rad = Eigen::Vector3d::Zero();   ///< paper order
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();  ///< d/dt of angle_rad
};

struct AttitudeMeasurement {
  Eigen::Vector3d angle_rad = Eigen::Vector3d::Zero();   ///< Euler [theta phi psi]
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();  ///< Euler angle rates, same order
};

struct AttitudeCommand {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();  ///< u_NO + u_RC, normalized (see CONVENTIONS)
  Eigen::Vector3d u_no = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_rc = Eigen::Vector3d::Zero();
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d e2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d e3 = Eigen::Vector3d::Zero();
};

class AttitudeController {
 public:
  /// Designs the three LQRs and compensators. Throws std::invalid_argument naming the axis and
  /// the problem (rate outside 50..2000 Hz, non-positive f_l/f_s, LQR without a solution ...).
  explicit AttitudeController(const AttitudeControllerConfig& config);

  AttitudeCommand step(AttitudeControllerState& state, const AttitudeReference& reference,
                       const AttitudeMeasurement& measurement) const;
  void record_applied(AttitudeControllerState& state, const Eigen::Vector3d& u_applied) const;

  const AttitudeControllerConfig& config() const { return config_; }
  const AxisLqrDesign& design(int axis) const { return designs_[axis]; }
  double period_s() const { return 1.0 / config_.rate_hz; }

 private:
  AttitudeControllerConfig config_;
  std::array<AxisLqrDesign, 3> designs_;
  std::array<RobustCompensator, 3> compensators_;
};

}  // namespace hilbench::controller
