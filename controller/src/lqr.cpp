#include "hilbench/controller/lqr.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hilbench/controller/care.hpp"

namespace hilbench::controller {

Eigen::Matrix3d error_state_a() {
  Eigen::Matrix3d A;
  // e1' = e2, e2' = aN u (input column), e3' = e1.
  A << 0.0, 1.0, 0.0,  //
      0.0, 0.0, 0.0,   //
      1.0, 0.0, 0.0;
  return A;
}

Eigen::Vector3d error_state_b(double a_nominal) { return {0.0, a_nominal, 0.0}; }

AxisLqrDesign design_axis_lqr(double a_nominal, const AxisLqrWeights& weights) {
  if (!std::isfinite(a_nominal) || !(a_nominal > 0.0)) {
    throw std::invalid_argument("LQR: nominal effectiveness aN must be finite and > 0, got " +
                                std::to_string(a_nominal));
  }
  if (!std::isfinite(weights.pi) || !(weights.pi > 0.0)) {
    throw std::invalid_argument("LQR: input weight pi must be finite and > 0, got " +
                                std::to_string(weights.pi));
  }
  for (int i = 0; i < 3; ++i) {
    const double q = weights.q_diag[i];
    if (!std::isfinite(q) || q < 0.0) {
      throw std::invalid_argument("LQR: Q entry q" + std::to_string(i + 1) +
                                  " must be finite and >= 0, got " + std::to_string(q));
    }
  }

  AxisLqrDesign d;
  d.a_nominal = a_nominal;
  d.A = error_state_a();
  d.B = error_state_b(a_nominal);
  d.Q = weights.q_diag.asDiagonal();
  d.pi = weights.pi;
  CareSolution care;
  try {
    care = solve_care(d.A, d.B, d.Q, Eigen::Matrix<double, 1, 1>::Constant(weights.pi));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("LQR: no stabilizing design: ") + e.what());
  }
  d.P = care.P;
  d.riccati_relative_residual = care.relative_residual;
  d.K = d.B.transpose() * d.P / d.pi;  // K = B^T P / pi

  const Eigen::Vector3cd poles =
      Eigen::EigenSolver<Eigen::Matrix3d>(d.A - d.B * d.K, false).eigenvalues();
  for (int i = 0; i < 3; ++i) d.closed_loop_poles[i] = poles[i];
  // Slowest first (real part descending); of a conjugate pair the negative imaginary part first.
  std::sort(d.closed_loop_poles.begin(), d.closed_loop_poles.end(),
            [](const std::complex<double>& a, const std::complex<double>& b) {
              if (a.real() != b.real()) return a.real() > b.real();
              return a.imag() < b.imag();
            });
  return d;
}

}  // namespace hilbench::controller
