#pragma once
// Continuous-time algebraic Riccati equation (CARE)
//
//   A^T P + P A - P B R^{-1} B^T P + Q = 0,   P = P^T >= 0,
//
// solved for the stabilizing P (A - B R^{-1} B^T P Hurwitz).
//
// Method: the Hamiltonian H = [[A, -B R^{-1} B^T], [-Q, -A^T]] has no eigenvalues on the imaginary
// axis exactly when a stabilizing solution exists (for (A, B) stabilizable and (Q, A) detectable
// on the imaginary axis). We take the matrix sign function of H by the scaled Newton iteration,
// read P from the stable invariant subspace, then polish with Newton-Kleinman steps and check the
// residual. Sizes are small (n <= 12); this runs at configuration time, never on the hot path.
#include <Eigen/Core>
#include <string>

namespace hilbench::controller {

struct CareSolution {
  Eigen::MatrixXd P;
  /// ||A^T P + P A - P B R^-1 B^T P + Q||_F / max(1, ||Q||_F + ||A^T P + P A||_F).
  double relative_residual = 0.0;
};

/// Solves the CARE. Throws std::invalid_argument with a reason a user can act on when the
/// problem has no stabilizing solution (dimension mismatch, Q not symmetric PSD, R not SPD,
/// (A, B) not stabilizable, Hamiltonian eigenvalue on the imaginary axis) or when the residual
/// check fails (relative residual above 1e-9).
CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

}  // namespace hilbench::controller
