#include "hilbench/controller/care.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hilbench::controller {
namespace {

using Eigen::MatrixXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kMaxRelativeResidual = 1e-9;
// Relative singular-value threshold for the rank decisions of the structural tests.
constexpr double kRankTolerance = 1e-10;
constexpr int kMaxSignIterations = 100;
constexpr int kMaxNewtonSteps = 6;

[[noreturn]] void fail(const std::string& reason) {
  throw std::invalid_argument("solve_care: " + reason);
}

std::string shape(const MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

MatrixXd symmetric_part(const MatrixXd& m) { return 0.5 * (m + m.transpose()); }

void check_symmetric(const MatrixXd& m, const char* name) {
  if ((m - m.transpose()).norm() > 1e-12 * std::max(1.0, m.norm())) {
    fail(std::string(name) + " must be symmetric");
  }
}

void check_inputs(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  const Eigen::Index n = A.rows();
  if (n == 0 || A.cols() != n) fail("A must be square and non-empty, got " + shape(A));
  if (B.rows() != n || B.cols() == 0)
    fail("B must have " + std::to_string(n) + " rows and at least one column, got " + shape(B));
  if (Q.rows() != n || Q.cols() != n) fail("Q must be " + shape(A) + ", got " + shape(Q));
  if (R.rows() != B.cols() || R.cols() != B.cols()) {
    fail("R must be " + std::to_string(B.cols()) + "x" + std::to_string(B.cols()) + ", got " +
         shape(R));
  }
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    fail("A, B, Q and R must be finite (found NaN or infinity)");
  }
  check_symmetric(Q, "Q");
  check_symmetric(R, "R");
  const double q_min =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(symmetric_part(Q)).eigenvalues().minCoeff();
  if (q_min < -1e-12 * std::max(1.0, Q.norm())) {
    std::ostringstream os;
    os << "Q must be positive semidefinite (smallest eigenvalue " << q_min << ")";
    fail(os.str());
  }
  const double r_min =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(symmetric_part(R)).eigenvalues().minCoeff();
  if (!(r_min > 0.0)) {
    std::ostringstream os;
    os << "R must be positive definite (smallest eigenvalue " << r_min << ")";
    fail(os.str());
  }
}

/// Orthonormal basis (columns) of the orthogonal complement of range(M), by SVD.
MatrixXd range_complement(const MatrixXd& M) {
  Eigen::JacobiSVD<MatrixXd> svd(M, Eigen::ComputeFullU);
  const auto& s = svd.singularValues();
  const double s_max = s.size() > 0 ? s(0) : 0.0;
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s(i) > kRankTolerance * s_max && s_max > 0.0) ++rank;
  }
  return svd.matrixU().rightCols(M.rows() - rank);
}

/// Eigenvalues of the block W^T A W, W orthonormal, listed when not in the open left half plane.
/// W spans either an A-invariant subspace (the unobservable one) or the complement of one (the
/// controllable one); in both cases A is block triangular in [V W] and W^T A W is a diagonal
/// block, so its eigenvalues are exactly the modes in question.
std::string modes_not_in_open_lhp(const MatrixXd& A, const MatrixXd& W) {
  if (W.cols() == 0) return {};
  const MatrixXd block = W.transpose() * A * W;
  const Eigen::VectorXcd eig = Eigen::EigenSolver<MatrixXd>(block, false).eigenvalues();
  const double tol = 1e-10 * std::max(1.0, A.norm());
  std::ostringstream os;
  bool first = true;
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    if (eig(i).real() >= -tol) {
      os << (first ? "" : ", ") << eig(i).real() << (eig(i).imag() < 0 ? "" : "+") << eig(i).imag()
         << "i";
      first = false;
    }
  }
  return os.str();
}

/// Krylov matrix [X, A X, ..., A^{n-1} X] with A scaled to unit norm (the subspace is unchanged).
MatrixXd krylov(const MatrixXd& A, const MatrixXd& X) {
  const Eigen::Index n = A.rows();
  const MatrixXd As = A / std::max(1.0, A.norm());
  MatrixXd K(n, n * X.cols());
  MatrixXd block = X / std::max(X.norm(), std::numeric_limits<double>::min());
  for (Eigen::Index k = 0; k < n; ++k) {
    K.middleCols(k * X.cols(), X.cols()) = block;
    block = As * block;
  }
  return K;
}

/// (A, B) stabilizable and (Q, A) detectable; otherwise no stabilizing solution exists.
void check_structure(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q) {
  // Uncontrollable modes: A restricted to the complement of the controllable subspace.
  const std::string uncontrollable = modes_not_in_open_lhp(A, range_complement(krylov(A, B)));
  if (!uncontrollable.empty()) {
    fail("(A, B) is not stabilizable: mode(s) " + uncontrollable +
         " cannot be moved by the input, so no stabilizing solution exists");
  }
  // Unobservable modes: A restricted to the null space of [Q; Q A; ...] = complement of the
  // Krylov space of (A^T, Q). Only the range of Q matters, not its magnitudes, so Q is replaced
  // by the projector onto its range: weights spanning many decades (1e-6 next to 1e6) must not
  // look like a zero weight to the rank decision.
  const Eigen::SelfAdjointEigenSolver<MatrixXd> q_eigen(Q);
  const double q_max = q_eigen.eigenvalues().cwiseAbs().maxCoeff();
  MatrixXd q_support = MatrixXd::Zero(Q.rows(), Q.cols());
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    if (q_eigen.eigenvalues()(i) > 1e-14 * q_max) {
      q_support += q_eigen.eigenvectors().col(i) * q_eigen.eigenvectors().col(i).transpose();
    }
  }
  const std::string unobservable =
      modes_not_in_open_lhp(A, range_complement(krylov(A.transpose(), q_support)));
  if (!unobservable.empty()) {
    fail("(Q, A) is not detectable: mode(s) " + unobservable +
         " are not penalized by Q (give the states involved a positive weight), so no "
         "stabilizing solution exists");
  }
}

/// Kronecker-form solve of the Lyapunov equation Ak^T X + X Ak = -C (Ak Hurwitz).
MatrixXd solve_lyapunov(const MatrixXd& Ak, const MatrixXd& C) {
  const Eigen::Index n = Ak.rows();
  MatrixXd L = MatrixXd::Zero(n * n, n * n);
  // Column-major vec: vec(Ak^T X) = (I (x) Ak^T) vec X,  vec(X Ak) = (Ak^T (x) I) vec X.
  for (Eigen::Index j = 0; j < n; ++j) {
    L.block(j * n, j * n, n, n) += Ak.transpose();
    for (Eigen::Index i = 0; i < n; ++i) {
      L.block(j * n, i * n, n, n) += Ak(i, j) * MatrixXd::Identity(n, n);
    }
  }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(C.data(), n * n);
  const Eigen::VectorXd x = L.partialPivLu().solve(rhs);
  return symmetric_part(Eigen::Map<const MatrixXd>(x.data(), n, n));
}

struct Residual {
  MatrixXd value;
  double relative = 0.0;
};

Residual riccati_residual(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                          const MatrixXd& P) {
  const MatrixXd lin = A.transpose() * P + P * A;
  Residual r;
  r.value = symmetric_part(lin - P * G * P + Q);
  r.relative = r.value.norm() / std::max(1.0, Q.norm() + lin.norm());
  return r;
}

/// sign(H) by Newton's iteration Z <- (Z/c + c Z^-1)/2 with determinant scaling
/// c = |det Z|^(1/N) (scaling dropped once close, to keep the quadratic convergence).
MatrixXd matrix_sign(const MatrixXd& H) {
  const Eigen::Index N = H.rows();
  MatrixXd Z = H;
  bool scale = true;
  for (int it = 0; it < kMaxSignIterations; ++it) {
    const Eigen::PartialPivLU<MatrixXd> lu(Z);
    double log_det = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) log_det += std::log(std::abs(lu.matrixLU()(i, i)));
    if (!std::isfinite(log_det)) {
      fail(
          "the Hamiltonian matrix has an eigenvalue on the imaginary axis (singular sign "
          "iterate), so no stabilizing solution exists");
    }
    const double c = scale ? std::exp(log_det / static_cast<double>(N)) : 1.0;
    const MatrixXd next = 0.5 * (Z / c + c * lu.inverse());
    if (!next.allFinite())
      fail("sign iteration diverged: Hamiltonian eigenvalue near the imaginary axis");
    const double change = (next - Z).lpNorm<1>() / next.lpNorm<1>();
    Z = next;
    if (change < 1e-2) scale = false;
    if (change < 1e3 * kEps) return Z;
  }
  fail("sign iteration did not converge: Hamiltonian eigenvalue near the imaginary axis");
}

}  // namespace

CareSolution solve_care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                        const MatrixXd& R) {
  check_inputs(A, B, Q, R);
  check_structure(A, B, Q);
  const Eigen::Index n = A.rows();
  const MatrixXd G = symmetric_part(B * symmetric_part(R).llt().solve(B.transpose()));

  // Hamiltonian H = [[A, -G], [-Q, -A^T]]; its eigenvalues come in pairs (lambda, -lambda).
  MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  const Eigen::VectorXcd h_eig = Eigen::EigenSolver<MatrixXd>(H, false).eigenvalues();
  const double min_abs_real = h_eig.real().cwiseAbs().minCoeff();
  if (min_abs_real <= 100.0 * kEps * std::max(1.0, H.norm())) {
    std::ostringstream os;
    // Structure was checked above, so an exactly imaginary eigenvalue is not expected here:
    // what remains is a pole too slow to resolve against the matrix's scale.
    os << "the Hamiltonian matrix has an eigenvalue within rounding of the imaginary axis (|Re| = "
       << min_abs_real << " against a norm of " << H.norm()
       << "): the weights span too many decades for a reliable solution; bring Q, R and the "
          "input gain closer in scale";
    fail(os.str());
  }

  // sign(H) = -I on the stable invariant subspace span [I; P], so
  // [W12; W22 + I] P = -[W11 + I; W21]  (least squares, 2n x n).
  const MatrixXd W = matrix_sign(H);
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd lhs(2 * n, n);
  MatrixXd rhs(2 * n, n);
  lhs << W.topRightCorner(n, n), W.bottomRightCorner(n, n) + I;
  rhs << -(W.topLeftCorner(n, n) + I), -W.bottomLeftCorner(n, n);
  MatrixXd P = symmetric_part(lhs.colPivHouseholderQr().solve(rhs));
  if (!P.allFinite()) fail("could not extract P from the stable invariant subspace");

  // Newton-Kleinman polish: (A - G P)^T X + X (A - G P) = -Res(P), P <- P + X.
  Residual res = riccati_residual(A, G, Q, P);
  for (int k = 0; k < kMaxNewtonSteps && res.relative > 10.0 * kEps; ++k) {
    const MatrixXd Ak = A - G * P;
    if (Eigen::EigenSolver<MatrixXd>(Ak, false).eigenvalues().real().maxCoeff() >= 0.0) break;
    const MatrixXd candidate = symmetric_part(P + solve_lyapunov(Ak, res.value));
    Residual next = riccati_residual(A, G, Q, candidate);
    if (!candidate.allFinite() || !(next.relative < res.relative)) break;
    P = candidate;
    res = std::move(next);
  }

  const double cl_max_real =
      Eigen::EigenSolver<MatrixXd>(A - G * P, false).eigenvalues().real().maxCoeff();
  if (!(cl_max_real < 0.0)) {
    std::ostringstream os;
    os << "the computed P is not stabilizing (closed-loop eigenvalue with real part " << cl_max_real
       << ")";
    fail(os.str());
  }
  const double p_min = Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues().minCoeff();
  if (p_min < -1e-9 * std::max(1.0, P.norm())) {
    std::ostringstream os;
    os << "the computed P is not positive semidefinite (smallest eigenvalue " << p_min << ")";
    fail(os.str());
  }
  if (!(res.relative <= kMaxRelativeResidual)) {
    std::ostringstream os;
    os << "relative residual " << res.relative << " exceeds " << kMaxRelativeResidual
       << " (problem too ill-conditioned)";
    fail(os.str());
  }
  return CareSolution{std::move(P), res.relative};
}

}  // namespace hilbench::controller
