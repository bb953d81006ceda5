#pragma once
// Per-axis LQR of the paper (eq. 5-6).
//
// Error state e = [e1, e2, e3] = [angle - ref, d/dt e1, integral of e1]; nominal error model
//   e' = A e + B u,   A = [[0,1,0],[0,0,0],[1,0,0]],   B = [0, aN, 0]^T.
// Cost J = 1/2 integral (e^T Q e + pi u^2) dt; P solves A^T P + P A - P B B^T P / pi + Q = 0 and
//   K = B^T P / pi,   u_NO = -K e.
#include <Eigen/Core>
#include <array>
#include <complex>

namespace hilbench::controller {

struct AxisLqrWeights {
  Eigen::Vector3d q_diag{100.0, 10.0, 1.0};  ///< Q = diag(q_diag)
  double pi = 1.0;                           ///< input weight, > 0
};

struct AxisLqrDesign {
  double a_nominal = 0.0;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d B = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  double pi = 1.0;
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  Eigen::RowVector3d K = Eigen::RowVector3d::Zero();
  std::array<std::complex<double>, 3> closed_loop_poles{};  ///< eig(A - B K), slowest first
  double riccati_relative_residual = 0.0;
};

Eigen::Matrix3d error_state_a();
Eigen::Vector3d error_state_b(double a_nominal);

/// Designs the LQR for one axis. Throws std::invalid_argument naming the problem (aN <= 0,
/// pi <= 0, a negative Q entry, no stabilizing solution e.g. Q = diag(q1, q2, 0) with q1 = 0 ...).
AxisLqrDesign design_axis_lqr(double a_nominal, const AxisLqrWeights& weights);

}  // namespace hilbench::controller
