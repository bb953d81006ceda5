// Why two of the paper's (d)-vs-(b) claims cannot be met at delta = -0.8, independently of the
// simulation (docs/paper-reproduction.md gives the derivation):
//
// 1. The paper's own linear model. With e1'' = a (u + ...) + w, a = aN (1 + delta), LQR
//    C(s) = k1 + k2 s + k3 / s and the compensator realizing u_RC = -F (e1'' / aN - u), the
//    disturbance-to-error responses are
//        LQR:       e1 / w = 1 / (s^2 + a C(s))
//        LQR + RC:  e1 / w = (1 - F) / (s^2 (1 + delta F) + a C(s))
//    The 1 + delta F term is 0.2 near F = 1 when delta = -0.8: the compensator's rejection
//    shrinks five-fold. At the paper's 10 rad/s the improvement is below 5x on every axis.
// 2. Yaw authority. The paper's w_psi = 20 rad/s^2 exceeds what a hexarotor's drag torques (and
//    rotor spin-up reactions) can produce when only 20 % of them reach the body (delta = -0.8),
//    seven-fold.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "hilbench/controller/axes.hpp"
#include "hilbench/controller/hex_mixer.hpp"
#include "hilbench/controller/lqr.hpp"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/lockstep_run.hpp"

namespace hilbench {
namespace {

using Complex = std::complex<double>;

double improvement_at(int axis, double delta, double omega_rad_s) {
  const server::BenchConfig config = server::build_bench_config(
      server::load_config_dir(HILBENCH_SOURCE_DIR "/config"));  // the paper's simulation set
  const double a_nominal = config.attitude.a_nominal[axis];
  const auto design = controller::design_axis_lqr(a_nominal, config.attitude.lqr[axis]);
  const double f_l = config.attitude.f_l_rad_s[axis];
  const double f_s = config.attitude.f_s_rad_s[axis];
  const Complex s(0.0, omega_rad_s);
  const Complex c = design.K[0] + design.K[1] * s + design.K[2] / s;
  const Complex f = f_l * f_s / ((s + f_l) * (s + f_s));
  const double a = a_nominal * (1.0 + delta);
  const Complex lqr = 1.0 / (s * s + a * c);
  const Complex robust = (1.0 - f) / (s * s * (1.0 + delta * f) + a * c);
  return std::abs(lqr) / std::abs(robust);
}

TEST(ClaimAnalysis, LinearModelMeetsFiveTimesOnlyForPositiveDelta) {
  for (int axis = 0; axis < 3; ++axis) {
    const double plus = improvement_at(axis, +0.8, 10.0);
    const double minus = improvement_at(axis, -0.8, 10.0);
    std::printf(
        "linear model, %s at 10 rad/s: improvement %.2fx (delta +0.8), %.2fx (delta -0.8)\n",
        std::string(controller::kAxisNames[axis]).c_str(), plus, minus);
    EXPECT_GT(plus, 5.0);
    EXPECT_LT(minus, 5.0);
  }
}

TEST(ClaimAnalysis, YawAuthorityAtMinusEightyPercentIsFarBelowThePapersDisturbance) {
  const server::BenchConfig config =
      server::build_bench_config(server::load_config_dir(HILBENCH_SOURCE_DIR "/config"));
  const controller::HexMixer mixer(server::flight_control_config(config).mixer);
  // Ask for far more yaw than exists; the mixer keeps what fits (trimming the collective).
  const controller::MixerOutput out =
      mixer.mix(config.vehicle.mass_kg * config.vehicle.gravity_m_s2, {0.0, 0.0, 1e6});
  const double static_yaw_accel = config.attitude.a_nominal[controller::kYaw] * out.u_applied[2];
  // At the disturbance's 10 rad/s a rotor-speed swing dw also gives the spin-up reaction
  // J_r s dw' (90 deg ahead of the drag torque 2 k_m w_hover dw), through the motor lag:
  // authority x |1 + j omega J_r / (2 k_m w_hover)| / |1 + j omega tau|.
  const auto& rotor = config.vehicle.rotor;
  const double omega = config.disturbance.sine_frequency_rad_s[controller::kYaw];
  const double hover_speed = std::sqrt(config.vehicle.mass_kg * config.vehicle.gravity_m_s2 /
                                       (6.0 * rotor.thrust_coefficient_n_per_rad2_s2));
  const double reaction_gain =
      std::abs(Complex(1.0, omega * rotor.inertia_kg_m2 /
                                (2.0 * rotor.drag_coefficient_nm_per_rad2_s2 * hover_speed)));
  const double lag_gain = 1.0 / std::abs(Complex(1.0, omega * rotor.motor_time_constant_s));
  const double dynamic_yaw_accel = static_yaw_accel * reaction_gain * lag_gain;
  const double w_psi_amplitude = config.disturbance.sine_amplitude_rad_s2[controller::kYaw];
  std::printf(
      "yaw authority at %.0f rad/s: %.2f rad/s^2 nominal (%.2f from drag alone), %.2f at delta "
      "-0.8, %.2f at +0.8; w_psi = %.0f\n",
      omega, dynamic_yaw_accel, static_yaw_accel, 0.2 * dynamic_yaw_accel, 1.8 * dynamic_yaw_accel,
      w_psi_amplitude);
  EXPECT_EQ(w_psi_amplitude, 20.0);
  EXPECT_LT(5.0 * 0.2 * dynamic_yaw_accel, w_psi_amplitude);  // short by more than 5x at -0.8
  EXPECT_GT(1.8 * dynamic_yaw_accel, w_psi_amplitude);        // enough at +0.8 (claim met there)
}

}  // namespace
}  // namespace hilbench
