// The per-axis LQR against docs reference-gains.md (SciPy / Octave) and against the
// return-difference identity of this plant.
#include "hilbench/controller/lqr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace hilbench::controller {
namespace {

struct ReferenceRow {
  const char* name;
  double a_nominal;
  Eigen::Vector3d q;
  double pi;
  Eigen::Vector3d k;
  std::array<std::complex<double>, 3> poles;  // slowest first, negative imaginary part first
};

// ../shared/notes/reference-gains.md, as printed there (5-6 significant figures).
const ReferenceRow kRows[] = {
    {"sim pitch",
     2.9630,
     {100, 10, 1},
     1,
     {10.4044, 4.12588, 1},
     {{{-0.10005, 0}, {-3.3907, 0}, {-8.7342, 0}}}},
    {"sim roll",
     1.8286,
     {100, 10, 1},
     1,
     {10.4527, 4.62952, 1},
     {{{-0.10005, 0}, {-4.1827, -0.88401}, {-4.1827, 0.88401}}}},
    {"sim yaw",
     0.3626,
     {100, 10, 1},
     1,
     {10.8020, 8.34151, 1},
     {{{-0.10005, 0}, {-1.4623, -1.2190}, {-1.4623, 1.2190}}}},
    {"exp pitch",
     2.9630,
     {800, 1, 0.0031},
     1000,
     {0.895958, 0.778308, 0.00176068},
     {{{-0.0019685, 0}, {-1.1521, -1.1502}, {-1.1521, 1.1502}}}},
    {"exp roll",
     1.8286,
     {800, 1, 0.0031},
     1000,
     {0.896375, 0.990654, 0.00176068},
     {{{-0.0019685, 0}, {-0.90477, -0.90385}, {-0.90477, 0.90385}}}},
    {"exp yaw",
     0.3626,
     {800, 1, 20},
     1000,
     {1.24099, 2.61647, 0.141421},
     {{{-0.15765, 0}, {-0.39554, -0.41087}, {-0.39554, 0.41087}}}},
};

/// The table rounds to 5-6 significant figures, so a value matches when it is within 1e-6
/// relative or within half a unit of the table's last printed digit (5 significant figures
/// for the poles, 6 for the gains), whichever is looser.
void expect_matches_table(double actual, double table, int significant, const char* what) {
  if (table == 0.0) {
    EXPECT_NEAR(actual, 0.0, 1e-9) << what;
    return;
  }
  const double last_digit =
      std::pow(10.0, std::floor(std::log10(std::abs(table))) - (significant - 1));
  const double tol = std::max(1e-6 * std::abs(table), 0.5 * last_digit * (1 + 1e-9));
  EXPECT_NEAR(actual, table, tol) << what;
}

TEST(Lqr, MatchesReferenceGains) {
  for (const ReferenceRow& row : kRows) {
    SCOPED_TRACE(row.name);
    const AxisLqrDesign d = design_axis_lqr(row.a_nominal, {row.q, row.pi});
    for (int i = 0; i < 3; ++i) {
      // Gains printed with 6 significant figures.
      expect_matches_table(d.K[i], row.k[i], 6, "K");
      expect_matches_table(d.closed_loop_poles[i].real(), row.poles[i].real(), 5, "pole re");
      expect_matches_table(d.closed_loop_poles[i].imag(), row.poles[i].imag(), 5, "pole im");
    }
    EXPECT_LE(d.riccati_relative_residual, 1e-12);
  }
}

TEST(Lqr, SatisfiesReturnDifferenceIdentity) {
  // |1 + K (jw - A)^-1 B|^2 pi = pi + B^T (-jw - A^T)^-1 Q (jw - A)^-1 B gives, for this plant
  // (characteristic polynomial s^3 + aN (k2 s^2 + k1 s + k3)), the exact identities
  //   k3^2 = q3/pi,  k1^2 - 2 k2 k3 = q1/pi,  k2^2 - 2 k1/aN = q2/pi.
  for (const ReferenceRow& row : kRows) {
    SCOPED_TRACE(row.name);
    const AxisLqrDesign d = design_axis_lqr(row.a_nominal, {row.q, row.pi});
    const double k1 = d.K[0], k2 = d.K[1], k3 = d.K[2];
    EXPECT_NEAR(k3 * k3, row.q[2] / row.pi, 1e-12 * (1 + row.q[2] / row.pi));
    EXPECT_NEAR(k1 * k1 - 2 * k2 * k3, row.q[0] / row.pi, 1e-11 * (1 + k1 * k1));
    EXPECT_NEAR(k2 * k2 - 2 * k1 / row.a_nominal, row.q[1] / row.pi, 1e-11 * (1 + k2 * k2));
  }
}

TEST(Lqr, PolesAreEigenvaluesOfClosedLoop) {
  const AxisLqrDesign d = design_axis_lqr(1.8286, {});
  const Eigen::Matrix3d Acl = d.A - d.B * d.K;
  for (const auto& p : d.closed_loop_poles) {
    const Eigen::Matrix3cd shifted =
        Acl.cast<std::complex<double>>() - p * Eigen::Matrix3cd::Identity();
    EXPECT_LT(std::abs(shifted.determinant()), 1e-10);
    EXPECT_LT(p.real(), 0.0);
  }
  EXPECT_GE(d.closed_loop_poles[0].real(), d.closed_loop_poles[1].real());
  EXPECT_GE(d.closed_loop_poles[1].real(), d.closed_loop_poles[2].real());
}

TEST(Lqr, RefusesInvalidDesigns) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(design_axis_lqr(0.0, {}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(-1.0, {}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(nan, {}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(1.0, {{100, 10, 1}, 0.0}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(1.0, {{100, 10, 1}, -1.0}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(1.0, {{100, -10, 1}, 1.0}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(1.0, {{0, 0, 0}, 1.0}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(1.0, {{100, 10, 0}, 1.0}), std::invalid_argument);
  EXPECT_THROW(design_axis_lqr(1.0, {{nan, 10, 1}, 1.0}), std::invalid_argument);
  try {
    design_axis_lqr(1.0, {{100, 10, 0}, 1.0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not detectable"), std::string::npos) << e.what();
  }
}

TEST(Lqr, IntegralWeightOnlyIsEnough) {
  // Q = diag(0, 0, q3): e3 sees e1 and e2 through the integrator chain, so (Q, A) is detectable.
  const AxisLqrDesign d = design_axis_lqr(1.0, {{0, 0, 1}, 1.0});
  EXPECT_NEAR(d.K[2], 1.0, 1e-12);
  for (const auto& p : d.closed_loop_poles) EXPECT_LT(p.real(), 0.0);
}

}  // namespace
}  // namespace hilbench::controller
