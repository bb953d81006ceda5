// Tests of the CARE solver: known closed forms, refusal of problems without a stabilizing
// solution, and a random sweep over the weights the bench lets users pick.
#include "hilbench/controller/care.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "hilbench/controller/lqr.hpp"

namespace hilbench::controller {
namespace {

using Eigen::MatrixXd;

MatrixXd paper_a() { return error_state_a(); }
MatrixXd paper_b(double a_nominal) { return error_state_b(a_nominal); }
MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }

double max_real_closed_loop(const MatrixXd& A, const MatrixXd& B, const MatrixXd& R,
                            const MatrixXd& P) {
  const MatrixXd K = R.llt().solve(B.transpose() * P);
  return Eigen::EigenSolver<MatrixXd>(A - B * K).eigenvalues().real().maxCoeff();
}

void expect_refused(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                    const std::string& reason_part) {
  try {
    solve_care(A, B, Q, R);
    FAIL() << "expected std::invalid_argument mentioning '" << reason_part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(reason_part), std::string::npos) << e.what();
  }
}

TEST(Care, ScalarClosedForm) {
  // a p + p a - p^2 + 1 = 0 with a = 1  ->  p = 1 + sqrt(2).
  const CareSolution s = solve_care(scalar(1.0), scalar(1.0), scalar(1.0), scalar(1.0));
  EXPECT_NEAR(s.P(0, 0), 1.0 + std::sqrt(2.0), 1e-13);
  EXPECT_LE(s.relative_residual, 1e-14);
}

TEST(Care, DoubleIntegratorClosedForm) {
  // A = [[0,1],[0,0]], B = [0;1], Q = I, R = 1  ->  P = [[sqrt 3, 1], [1, sqrt 3]].
  MatrixXd A(2, 2);
  A << 0, 1, 0, 0;
  MatrixXd B(2, 1);
  B << 0, 1;
  const CareSolution s = solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1.0));
  MatrixXd expected(2, 2);
  expected << std::sqrt(3.0), 1.0, 1.0, std::sqrt(3.0);
  EXPECT_LE((s.P - expected).norm(), 1e-13);
}

TEST(Care, RefusesZeroAndSingularWeights) {
  const MatrixXd A = paper_a();
  const MatrixXd B = paper_b(2.963);
  expect_refused(A, B, MatrixXd::Zero(3, 3), scalar(1.0), "not detectable");
  expect_refused(A, B, Eigen::Vector3d(0, 0, 0).asDiagonal().toDenseMatrix(), scalar(1.0),
                 "not detectable");
  // No weight on the integral state: its mode at 0 is invisible to the cost.
  expect_refused(A, B, Eigen::Vector3d(100, 10, 0).asDiagonal().toDenseMatrix(), scalar(1.0),
                 "not detectable");
}

TEST(Care, RefusesBadInputs) {
  const MatrixXd A = paper_a();
  const MatrixXd B = paper_b(2.963);
  const MatrixXd Q = Eigen::Vector3d(100, 10, 1).asDiagonal();
  expect_refused(A, B, Eigen::Vector3d(100, -1, 1).asDiagonal().toDenseMatrix(), scalar(1.0),
                 "positive semidefinite");
  expect_refused(A, B, Q, scalar(0.0), "positive definite");
  expect_refused(A, B, Q, scalar(-1.0), "positive definite");
  MatrixXd q_nan = Q;
  q_nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  expect_refused(A, B, q_nan, scalar(1.0), "finite");
  expect_refused(A, B, Q, scalar(std::numeric_limits<double>::infinity()), "finite");
  MatrixXd q_asym = Q;
  q_asym(0, 1) = 1.0;
  expect_refused(A, B, q_asym, scalar(1.0), "symmetric");
  expect_refused(A, MatrixXd::Zero(2, 1), Q, scalar(1.0), "rows");
  expect_refused(A, B, MatrixXd::Identity(2, 2), scalar(1.0), "Q must be");
  expect_refused(MatrixXd::Zero(3, 2), B, Q, scalar(1.0), "square");
}

TEST(Care, RefusesUnstabilizable) {
  // An unstable mode the input cannot reach.
  MatrixXd A(2, 2);
  A << 1, 0, 0, -1;
  MatrixXd B(2, 1);
  B << 0, 1;
  expect_refused(A, B, MatrixXd::Identity(2, 2), scalar(1.0), "not stabilizable");
  // B = 0 on the paper's model (aN = 0).
  expect_refused(paper_a(), paper_b(0.0), MatrixXd::Identity(3, 3), scalar(1.0),
                 "not stabilizable");
}

TEST(Care, RefusesUndetectableOscillator) {
  // Undamped oscillator with no state weight: Hamiltonian eigenvalues +-i on the imaginary axis.
  MatrixXd A(2, 2);
  A << 0, 1, -1, 0;
  MatrixXd B(2, 1);
  B << 0, 1;
  expect_refused(A, B, MatrixXd::Zero(2, 2), scalar(1.0), "not detectable");
}

TEST(Care, AcceptsStableUncontrollableAndUnobservableModes) {
  // The second mode is stable, neither controllable nor observed: still a stabilizing solution.
  MatrixXd A(2, 2);
  A << 0, 0, 0, -2;
  MatrixXd B(2, 1);
  B << 1, 0;
  MatrixXd Q = MatrixXd::Zero(2, 2);
  Q(0, 0) = 1.0;
  const CareSolution s = solve_care(A, B, Q, scalar(1.0));
  EXPECT_NEAR(s.P(0, 0), 1.0, 1e-12);
  EXPECT_LT(max_real_closed_loop(A, B, scalar(1.0), s.P), 0.0);
}

TEST(Care, RandomSweepOfPaperModel) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) {
    return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * u01(rng));
  };
  for (int trial = 0; trial < 3000; ++trial) {
    const double a_nominal = log_uniform(0.01, 100.0);
    const double pi = log_uniform(1e-3, 1e4);
    const Eigen::Vector3d q(log_uniform(1e-4, 1e4), log_uniform(1e-4, 1e4), log_uniform(1e-4, 1e4));
    const MatrixXd A = paper_a();
    const MatrixXd B = paper_b(a_nominal);
    const MatrixXd Q = q.asDiagonal();
    CareSolution s;
    ASSERT_NO_THROW(s = solve_care(A, B, Q, scalar(pi)))
        << "aN=" << a_nominal << " pi=" << pi << " q=" << q.transpose();
    EXPECT_LE(s.relative_residual, 1e-9);
    EXPECT_LE((s.P - s.P.transpose()).norm(), 1e-14 * s.P.norm());
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(s.P).eigenvalues().minCoeff(), 0.0);
    EXPECT_LT(max_real_closed_loop(A, B, scalar(pi), s.P), 0.0);
  }
}

TEST(Care, RandomGeneralSystems) {
  std::mt19937 rng(777);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 8;
    const int m = 1 + trial % 3;
    MatrixXd A(n, n), B(n, m), C(n, n), D(m, m);
    for (int i = 0; i < n * n; ++i) A.data()[i] = normal(rng);
    for (int i = 0; i < n * m; ++i) B.data()[i] = normal(rng);
    for (int i = 0; i < n * n; ++i) C.data()[i] = normal(rng);
    for (int i = 0; i < m * m; ++i) D.data()[i] = normal(rng);
    const MatrixXd Q = C * C.transpose() + 1e-3 * MatrixXd::Identity(n, n);
    const MatrixXd R = D * D.transpose() + 0.1 * MatrixXd::Identity(m, m);
    CareSolution s;
    ASSERT_NO_THROW(s = solve_care(A, B, Q, R)) << "trial " << trial;
    EXPECT_LE(s.relative_residual, 1e-9);
    EXPECT_LT(max_real_closed_loop(A, B, R, s.P), 0.0);
  }
}

}  // namespace
}  // namespace hilbench::controller

namespace hilbench::controller {
namespace {

// Weights spanning twelve decades are unusual but legitimate: the structural check looks at the
// range of Q, not its magnitudes, and the solution passes the residual check.
TEST(CareWideRange, WeightsSpanningManyDecadesAreSolved) {
  for (const double pi : {1e-6, 1.0, 1e6}) {
    const AxisLqrDesign d = design_axis_lqr(1.0, AxisLqrWeights{{1e6, 0.0, 1e-6}, pi});
    EXPECT_LT(d.riccati_relative_residual, 1e-9) << pi;
    for (const auto& pole : d.closed_loop_poles) EXPECT_LT(pole.real(), 0.0) << pi;
  }
}

}  // namespace
}  // namespace hilbench::controller
