// Robust compensator (paper eq. 8): priming, the three update rules, disturbance estimation
// (F(0) = 1) and use of the input really applied under saturation.
#include "hilbench/controller/robust_compensator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hilbench/controller/lqr.hpp"

namespace hilbench::controller {
namespace {

constexpr double kFl = 1000.0;
constexpr double kFs = 200.0;
constexpr double kAn = 2.963;

constexpr Discretization kAll[] = {Discretization::kForwardEuler, Discretization::kZeroOrderHold,
                                   Discretization::kTustin};

/// Continuous compensator dynamics z' = Az z + Bz [e1; u].
Eigen::Vector2d z_dot(const Eigen::Vector2d& z, double e1, double u) {
  return {-kFs * z.x() - kFs * kFs * e1 + kAn * u, -kFl * z.y() + (kFl + kFs) * e1 + z.x()};
}

TEST(RobustCompensator, RejectsNonPositiveParameters) {
  EXPECT_THROW(RobustCompensator({0.0, kFs, kAn}, 1e-3, Discretization::kTustin),
               std::invalid_argument);
  EXPECT_THROW(RobustCompensator({kFl, -1.0, kAn}, 1e-3, Discretization::kTustin),
               std::invalid_argument);
  EXPECT_THROW(RobustCompensator({kFl, kFs, 0.0}, 1e-3, Discretization::kTustin),
               std::invalid_argument);
  EXPECT_THROW(RobustCompensator({kFl, kFs, kAn}, 0.0, Discretization::kTustin),
               std::invalid_argument);
}

TEST(RobustCompensator, PrimesToEquilibrium) {
  for (const Discretization method : kAll) {
    SCOPED_TRACE(std::string(to_string(method)));
    const RobustCompensator rc({kFl, kFs, kAn}, 1e-3, method);
    CompensatorState s;
    EXPECT_EQ(rc.step(s, 0.3), 0.0);
    EXPECT_TRUE(s.primed);
    EXPECT_DOUBLE_EQ(s.z2, 0.3);
    EXPECT_DOUBLE_EQ(s.z1, -kFs * 0.3);
    // Constant error with no input is an equilibrium (z' = 0), so u_RC stays zero.
    for (int k = 0; k < 50; ++k) {
      rc.record_applied(s, 0.0);
      EXPECT_NEAR(rc.step(s, 0.3), 0.0, 1e-9);
    }
  }
}

TEST(RobustCompensator, EulerAndTustinFollowTheirFormulas) {
  const double T = 1e-3;
  const double e_prev = 0.2, e_now = -0.1, u_prev = 0.7;
  const Eigen::Vector2d z0(-40.0, 0.2);
  Eigen::Matrix2d Az;
  Az << -kFs, 0, 1, -kFl;
  for (const Discretization method : {Discretization::kForwardEuler, Discretization::kTustin}) {
    const RobustCompensator rc({kFl, kFs, kAn}, T, method);
    CompensatorState s;
    s.primed = true;
    s.z1 = z0.x();
    s.z2 = z0.y();
    s.previous_e1 = e_prev;
    rc.record_applied(s, u_prev);
    const double u_rc = rc.step(s, e_now);
    Eigen::Vector2d expected;
    if (method == Discretization::kForwardEuler) {
      expected = z0 + T * z_dot(z0, e_prev, u_prev);
    } else {
      const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
      const Eigen::Vector2d forced = z_dot(Eigen::Vector2d::Zero(), 0.5 * (e_prev + e_now), u_prev);
      expected = (I - 0.5 * T * Az).inverse() * ((I + 0.5 * T * Az) * z0 + T * forced);
    }
    EXPECT_NEAR(s.z1, expected.x(), 1e-12);
    EXPECT_NEAR(s.z2, expected.y(), 1e-12);
    EXPECT_NEAR(u_rc, -kFl * kFs * (e_now - expected.y()) / kAn, 1e-9);
    EXPECT_DOUBLE_EQ(s.previous_e1, e_now);
  }
}

TEST(RobustCompensator, ZeroOrderHoldIsExactForHeldInputs) {
  // With e1 and u held over each interval, the ZOH update equals the continuous solution
  // (reference: RK4 with 2000 sub-steps per period).
  const double T = 2e-3;
  const RobustCompensator rc({kFl, kFs, kAn}, T, Discretization::kZeroOrderHold);
  CompensatorState s;
  rc.step(s, 0.1);
  Eigen::Vector2d z(s.z1, s.z2);
  double e_held = 0.1;
  for (int k = 1; k <= 20; ++k) {
    const double u_held = 0.5 * std::sin(0.7 * k);
    rc.record_applied(s, u_held);
    const int sub = 2000;
    const double h = T / sub;
    for (int i = 0; i < sub; ++i) {
      const Eigen::Vector2d k1 = z_dot(z, e_held, u_held);
      const Eigen::Vector2d k2 = z_dot(z + 0.5 * h * k1, e_held, u_held);
      const Eigen::Vector2d k3 = z_dot(z + 0.5 * h * k2, e_held, u_held);
      const Eigen::Vector2d k4 = z_dot(z + h * k3, e_held, u_held);
      z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const double e_now = 0.1 * std::cos(0.3 * k);
    rc.step(s, e_now);
    e_held = e_now;
    EXPECT_NEAR(s.z1, z.x(), 1e-9 * (1 + std::abs(z.x())));
    EXPECT_NEAR(s.z2, z.y(), 1e-9 * (1 + std::abs(z.y())));
  }
}

struct LoopResult {
  double u_rc = 0.0;
  double u_no = 0.0;
  double e1 = 0.0;
};

/// Plant e1'' = aN (u_applied + q) (exact ZOH), LQR on [e1, e2, e3] plus the compensator, with
/// the applied input clipped to +-u_limit. feed_applied: give the compensator the clipped input
/// (correct) rather than the command. Stops at stop_s.
LoopResult run_loop(Discretization method, double T, double q, double e1_0, double u_limit,
                    bool feed_applied, double stop_s) {
  const AxisLqrDesign d = design_axis_lqr(kAn, {});
  const RobustCompensator rc({kFl, kFs, kAn}, T, method);
  CompensatorState s;
  double angle = e1_0, rate = 0.0, e3 = 0.0, e1_prev = 0.0;
  LoopResult r;
  const int steps = static_cast<int>(std::lround(stop_s / T));
  for (int k = 0; k <= steps; ++k) {
    const double e1 = angle;
    if (k > 0) e3 += 0.5 * T * (e1_prev + e1);
    e1_prev = e1;
    r.e1 = e1;
    r.u_no = -d.K.dot(Eigen::Vector3d(e1, rate, e3));
    r.u_rc = rc.step(s, e1);
    const double u = r.u_no + r.u_rc;
    const double applied = std::clamp(u, -u_limit, u_limit);
    rc.record_applied(s, feed_applied ? applied : u);
    const double acc = kAn * (applied + q);
    angle += T * rate + 0.5 * T * T * acc;
    rate += T * acc;
  }
  return r;
}

TEST(RobustCompensator, EstimatesConstantDisturbance) {
  // F(0) = 1: with fine sampling the compensator converges to u_RC = -q and the LQR part to 0.
  const double q = 0.37;
  for (const Discretization method : kAll) {
    SCOPED_TRACE(std::string(to_string(method)));
    const LoopResult r = run_loop(method, 1e-4, q, 0.0, 1e9, true, 60.0);
    EXPECT_NEAR(r.u_rc, -q, 1e-6);
    EXPECT_NEAR(r.u_no, 0.0, 1e-6);
    EXPECT_NEAR(r.e1, 0.0, 1e-6);
  }
}

TEST(RobustCompensator, UsesTheAppliedInputUnderSaturation) {
  // A large initial error saturates the actuator for a while. Fed the applied (clipped) input,
  // the compensator keeps estimating q during saturation; fed the command, it is far off.
  const double q = 0.3, limit = 0.5;
  const double t_saturated = 0.1;  // the command is still far beyond the limit here
  for (const Discretization method : kAll) {
    SCOPED_TRACE(std::string(to_string(method)));
    const LoopResult applied = run_loop(method, 1e-4, q, 1.0, limit, true, t_saturated);
    const LoopResult command = run_loop(method, 1e-4, q, 1.0, limit, false, t_saturated);
    ASSERT_LT(applied.u_no + applied.u_rc, -limit);
    EXPECT_GT(std::abs(command.u_rc + q), 0.5);
    EXPECT_LT(std::abs(applied.u_rc + q), 0.25 * std::abs(command.u_rc + q));
    if (method != Discretization::kZeroOrderHold) {
      // The ZOH rule holds e1 over the period (about T/2 of lag on e1), which biases u_RC by
      // about -f_l f_s T e1' / (2 aN): here e1' is large, so only Euler and Tustin are tight.
      EXPECT_NEAR(applied.u_rc, -q, 1e-3);
    }
    // And the saturated loop recovers (the LQR's slow pole is at -0.1 rad/s).
    const LoopResult settled = run_loop(method, 1e-4, q, 1.0, limit, true, 150.0);
    EXPECT_NEAR(settled.u_rc, -q, 1e-6);
    EXPECT_NEAR(settled.e1, 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace hilbench::controller
