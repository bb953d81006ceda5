#include "hilbench/controller/attitude_controller.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hilbench/controller/axes.hpp"

namespace hilbench::controller {
namespace {

constexpr double kMinRateHz = 50.0;
constexpr double kMaxRateHz = 2000.0;

std::string axis_prefix(int axis) {
  return "AttitudeController: " + std::string(kAxisNames[axis]) + " axis: ";
}

const AttitudeControllerConfig& validated(const AttitudeControllerConfig& c) {
  if (!std::isfinite(c.rate_hz) || c.rate_hz < kMinRateHz || c.rate_hz > kMaxRateHz) {
    throw std::invalid_argument("AttitudeController: rate_hz must be within 50..2000 Hz, got " +
                                std::to_string(c.rate_hz));
  }
  if (c.mode != ControlMode::kLqr && c.mode != ControlMode::kLqrRobust) {
    throw std::invalid_argument("AttitudeController: unknown control mode");
  }
  if (c.discretization != Discretization::kForwardEuler &&
      c.discretization != Discretization::kZeroOrderHold &&
      c.discretization != Discretization::kTustin) {
    throw std::invalid_argument("AttitudeController: unknown discretization");
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c.f_l_rad_s[i]) || !(c.f_l_rad_s[i] > 0.0)) {
      throw std::invalid_argument(axis_prefix(i) + "f_l_rad_s must be finite and > 0, got " +
                                  std::to_string(c.f_l_rad_s[i]));
    }
    if (!std::isfinite(c.f_s_rad_s[i]) || !(c.f_s_rad_s[i] > 0.0)) {
      throw std::invalid_argument(axis_prefix(i) + "f_s_rad_s must be finite and > 0, got " +
                                  std::to_string(c.f_s_rad_s[i]));
    }
  }
  return c;
}

std::array<AxisLqrDesign, 3> design_all(const AttitudeControllerConfig& c) {
  std::array<AxisLqrDesign, 3> designs;
  for (int i = 0; i < 3; ++i) {
    try {
      designs[i] = design_axis_lqr(c.a_nominal[i], c.lqr[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(axis_prefix(i) + e.what());
    }
  }
  return designs;
}

RobustCompensator make_compensator(const AttitudeControllerConfig& c, int i) {
  return RobustCompensator(CompensatorParams{c.f_l_rad_s[i], c.f_s_rad_s[i], c.a_nominal[i]},
                           1.0 / c.rate_hz, c.discretization);
}

// RobustCompensator has no default constructor, so the array is built element-wise here.
std::array<RobustCompensator, 3> make_compensators(const AttitudeControllerConfig& c) {
  return {make_compensator(c, 0), make_compensator(c, 1), make_compensator(c, 2)};
}

/// Wraps an angle to [-pi, pi).
double wrap_pi(double angle_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  return angle_rad - two_pi * std::floor((angle_rad + std::numbers::pi) / two_pi);
}

}  // namespace

AttitudeController::AttitudeController(const AttitudeControllerConfig& config)
    : config_(validated(config)),
      designs_(design_all(config_)),
      compensators_(make_compensators(config_)) {}

AttitudeCommand AttitudeController::step(AttitudeControllerState& state,
                                         const AttitudeReference& reference,
                                         const AttitudeMeasurement& measurement) const {
  const double T = period_s();
  const bool trapezoid = config_.discretization != Discretization::kForwardEuler;
  AttitudeCommand cmd;
  for (int i = 0; i < 3; ++i) {
    double e1 = measurement.angle_rad[i] - reference.angle_rad[i];
    if (i == kYaw) e1 = wrap_pi(e1);
    const double e2 = measurement.rate_rad_s[i] - reference.rate_rad_s[i];
    if (state.primed) {
      // e3 integrates e1 over the interval that just ended (nothing on the first sample).
      state.e3[i] += trapezoid ? 0.5 * T * (state.previous_e1[i] + e1) : T * state.previous_e1[i];
    }
    state.previous_e1[i] = e1;
    const Eigen::Vector3d e(e1, e2, state.e3[i]);
    const double u_no = -designs_[i].K.dot(e);
    const double u_rc = config_.mode == ControlMode::kLqrRobust
                            ? compensators_[i].step(state.compensator[i], e1)
                            : 0.0;
    cmd.e1[i] = e1;
    cmd.e2[i] = e2;
    cmd.e3[i] = state.e3[i];
    cmd.u_no[i] = u_no;
    cmd.u_rc[i] = u_rc;
    cmd.u[i] = u_no + u_rc;
  }
  state.primed = true;
  return cmd;
}

void AttitudeController::record_applied(AttitudeControllerState& state,
                                        const Eigen::Vector3d& u_applied) const {
  for (int i = 0; i < 3; ++i) compensators_[i].record_applied(state.compensator[i], u_applied[i]);
}

}  // namespace hilbench::controller
