// AttitudeController: validation, the e1/e2/e3 rules, modes, and closed-loop disturbance
// rejection on all three axes.
#include "hilbench/controller/attitude_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hilbench/controller/axes.hpp"

namespace hilbench::controller {
namespace {

void expect_rejected(const AttitudeControllerConfig& c, const std::string& reason_part) {
  try {
    AttitudeController controller(c);
    FAIL() << "expected std::invalid_argument mentioning '" << reason_part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(reason_part), std::string::npos) << e.what();
  }
}

TEST(AttitudeController, ValidatesConfig) {
  AttitudeControllerConfig c;
  c.rate_hz = 49.0;
  expect_rejected(c, "rate_hz");
  c.rate_hz = 2001.0;
  expect_rejected(c, "rate_hz");
  c.rate_hz = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(c, "rate_hz");
  c = {};
  c.f_l_rad_s[kRoll] = 0.0;
  expect_rejected(c, "roll axis: f_l_rad_s");
  c = {};
  c.f_s_rad_s[kYaw] = -1.0;
  expect_rejected(c, "yaw axis: f_s_rad_s");
  c = {};
  c.mode = static_cast<ControlMode>(7);
  expect_rejected(c, "mode");
  c = {};
  c.a_nominal[kPitch] = 0.0;
  expect_rejected(c, "pitch axis: LQR");
  c = {};
  c.lqr[kRoll].q_diag = {100, 10, 0};
  expect_rejected(c, "roll axis: LQR: no stabilizing design");
  c = {};
  c.rate_hz = 50.0;
  EXPECT_NO_THROW(AttitudeController{c});
  c.rate_hz = 2000.0;
  EXPECT_NO_THROW(AttitudeController{c});
}

TEST(AttitudeController, DesignsMatchPerAxisLqr) {
  const AttitudeController controller(AttitudeControllerConfig{});
  for (int i = 0; i < 3; ++i) {
    const AxisLqrDesign d = design_axis_lqr(controller.config().a_nominal[i], {});
    EXPECT_LE((controller.design(i).K - d.K).norm(), 1e-14);
  }
  EXPECT_DOUBLE_EQ(controller.period_s(), 1e-3);
}

TEST(AttitudeController, ErrorsAndYawWrap) {
  const AttitudeController controller(AttitudeControllerConfig{});
  AttitudeControllerState s;
  AttitudeReference ref;
  ref.angle_rad = {0.1, -0.2, -3.0};
  ref.rate_rad_s = {0.5, 0.0, 0.1};
  AttitudeMeasurement m;
  m.angle_rad = {0.3, 0.2, 3.0};
  m.rate_rad_s = {0.0, 1.0, -0.1};
  const AttitudeCommand cmd = controller.step(s, ref, m);
  EXPECT_DOUBLE_EQ(cmd.e1[kPitch], 0.2);
  EXPECT_DOUBLE_EQ(cmd.e1[kRoll], 0.4);
  EXPECT_NEAR(cmd.e1[kYaw], 6.0 - 2.0 * std::numbers::pi, 1e-15);  // wrapped
  EXPECT_DOUBLE_EQ(cmd.e2[kPitch], -0.5);
  EXPECT_DOUBLE_EQ(cmd.e2[kRoll], 1.0);
  EXPECT_DOUBLE_EQ(cmd.e2[kYaw], -0.2);
  EXPECT_EQ(cmd.e3, Eigen::Vector3d::Zero());  // the first sample adds nothing
  // First sample in robust mode: u_RC = 0 and u = u_NO = -K e.
  EXPECT_EQ(cmd.u_rc, Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e(cmd.e1[i], cmd.e2[i], cmd.e3[i]);
    EXPECT_NEAR(cmd.u_no[i], -controller.design(i).K.dot(e), 1e-14);
    EXPECT_DOUBLE_EQ(cmd.u[i], cmd.u_no[i] + cmd.u_rc[i]);
  }
  // Wrap boundary: -pi stays, +pi maps to -pi.
  AttitudeControllerState s2;
  AttitudeMeasurement at_pi;
  at_pi.angle_rad[kYaw] = std::numbers::pi;
  EXPECT_NEAR(controller.step(s2, {}, at_pi).e1[kYaw], -std::numbers::pi, 1e-15);
}

TEST(AttitudeController, IntegralRules) {
  for (const Discretization method :
       {Discretization::kForwardEuler, Discretization::kZeroOrderHold, Discretization::kTustin}) {
    SCOPED_TRACE(std::string(to_string(method)));
    AttitudeControllerConfig c;
    c.discretization = method;
    c.rate_hz = 100.0;
    const AttitudeController controller(c);
    AttitudeControllerState s;
    AttitudeMeasurement m;
    m.angle_rad = {0.1, 0.1, 0.1};
    controller.step(s, {}, m);
    m.angle_rad = {0.3, 0.3, 0.3};
    const AttitudeCommand cmd = controller.step(s, {}, m);
    const double expected =
        method == Discretization::kForwardEuler ? 0.01 * 0.1 : 0.01 * 0.5 * (0.1 + 0.3);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(cmd.e3[i], expected, 1e-15);
  }
}

TEST(AttitudeController, LqrModeHasNoCompensation) {
  AttitudeControllerConfig c;
  c.mode = ControlMode::kLqr;
  const AttitudeController controller(c);
  AttitudeControllerState s;
  AttitudeMeasurement m;
  for (int k = 0; k < 10; ++k) {
    m.angle_rad = {0.1 * k, -0.05 * k, 0.02 * k};
    const AttitudeCommand cmd = controller.step(s, {}, m);
    controller.record_applied(s, cmd.u);
    EXPECT_EQ(cmd.u_rc, Eigen::Vector3d::Zero());
    EXPECT_EQ(cmd.u, cmd.u_no);
  }
  for (const CompensatorState& cs : s.compensator) {
    EXPECT_FALSE(cs.primed);
    EXPECT_EQ(cs.z1, 0.0);
    EXPECT_EQ(cs.z2, 0.0);
  }
}

TEST(AttitudeController, RejectsConstantDisturbanceOnAllAxes) {
  // Plant angle'' = aN (1 + delta) u + aN q (exact ZOH) at 1 kHz, Tustin: u_RC -> -q.
  const AttitudeController controller(AttitudeControllerConfig{});
  const Eigen::Vector3d a_nominal = controller.config().a_nominal;
  const Eigen::Vector3d delta(0.5, -0.4, 0.8);
  const Eigen::Vector3d q(0.2, -0.3, 0.1);
  const double T = controller.period_s();
  AttitudeControllerState s;
  AttitudeMeasurement m;
  m.angle_rad = {0.05, -0.1, 0.2};
  AttitudeCommand cmd;
  for (int k = 0; k < 200000; ++k) {  // 200 s: the LQR's slow pole is at -0.1 rad/s
    cmd = controller.step(s, {}, m);
    controller.record_applied(s, cmd.u);
    const Eigen::Vector3d acc =
        a_nominal.cwiseProduct((Eigen::Vector3d::Ones() + delta).cwiseProduct(cmd.u) + q);
    m.angle_rad += T * m.rate_rad_s + 0.5 * T * T * acc;
    m.rate_rad_s += T * acc;
  }
  EXPECT_LE((m.angle_rad).norm(), 1e-6);
  for (int i = 0; i < 3; ++i) {
    // Steady state: (1 + delta) u = -q, and the compensator carries all of it.
    EXPECT_NEAR(cmd.u[i], -q[i] / (1 + delta[i]), 1e-6);
    EXPECT_NEAR(cmd.u_rc[i], cmd.u[i], 1e-6);
  }
}

}  // namespace
}  // namespace hilbench::controller
