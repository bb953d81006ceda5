// Disturbance model: paper sinusoids, steps and the Gauss-Markov gust.
#include "hilbench/plant/disturbances.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hilbench::plant {
namespace {

TEST(Disturbances, PaperSinusoids) {
  // Paper: w_theta = 2 sin 10t, w_phi = 10 cos 10t (= sin with phase pi/2), w_psi = 20 sin 10t.
  DisturbanceParams p;
  p.sine_amplitude_rad_s2 = Eigen::Vector3d(2.0, 10.0, 20.0);
  p.sine_frequency_rad_s = Eigen::Vector3d(10.0, 10.0, 10.0);
  p.sine_phase_rad = Eigen::Vector3d(0.0, std::numbers::pi / 2, 0.0);
  const DisturbanceModel model(p);
  for (double t : {0.0, 0.05, 0.1234, 1.0, 3.7}) {
    const Eigen::Vector3d w = model.angular_acceleration_rad_s2(t);
    EXPECT_NEAR(w(0), 2.0 * std::sin(10 * t), 1e-12);
    EXPECT_NEAR(w(1), 10.0 * std::cos(10 * t), 1e-12);
    EXPECT_NEAR(w(2), 20.0 * std::sin(10 * t), 1e-12);
  }
}

TEST(Disturbances, StepsStartAtTheirTime) {
  DisturbanceParams p;
  p.step_magnitude_rad_s2 = Eigen::Vector3d(1.0, -2.0, 3.0);
  p.step_time_s = Eigen::Vector3d(1.0, 2.0, 3.0);
  const DisturbanceModel model(p);
  EXPECT_EQ(model.angular_acceleration_rad_s2(0.5), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(model.angular_acceleration_rad_s2(2.0), Eigen::Vector3d(1, -2, 0));
  EXPECT_EQ(model.angular_acceleration_rad_s2(10.0), Eigen::Vector3d(1, -2, 3));
}

TEST(Disturbances, GustStationaryStdIsSigmaAndMeanIsAdded) {
  DisturbanceParams p;
  p.wind_mean_ned_m_s = Eigen::Vector3d(4.0, -1.0, 0.0);
  p.gust_std_m_s = 1.5;
  p.gust_time_constant_s = 0.5;
  const DisturbanceModel model(p);
  DisturbanceState state;
  state.random = seed_random(77);
  constexpr double kDt = 0.05;
  for (int i = 0; i < 200; ++i) model.advance_wind(state, kDt);  // burn-in: 20 tau
  constexpr int kN = 400000;  // 20000 s = 20000 independent stretches of 2 tau
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector3d gust = model.advance_wind(state, kDt) - p.wind_mean_ned_m_s;
    sum += gust;
    sum_sq += gust.cwiseAbs2();
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double mean = sum(axis) / kN;
    EXPECT_NEAR(mean, 0.0, 0.05);
    EXPECT_NEAR(std::sqrt(sum_sq(axis) / kN - mean * mean) / 1.5, 1.0, 0.05);
  }
}

TEST(Disturbances, GustCorrelationDecaysWithTimeConstant) {
  // E[g(t + dt) g(t)] / sigma^2 = exp(-dt / tau).
  DisturbanceParams p;
  p.gust_std_m_s = 1.0;
  p.gust_time_constant_s = 0.2;
  const DisturbanceModel model(p);
  DisturbanceState state;
  state.random = seed_random(5);
  constexpr double kDt = 0.1;
  double previous = model.advance_wind(state, kDt).x();
  double sum_product = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double current = model.advance_wind(state, kDt).x();
    sum_product += previous * current;
    previous = current;
  }
  EXPECT_NEAR(sum_product / kN, std::exp(-0.5), 0.02);
}

TEST(Disturbances, RejectsNegativeStdAndNonPositiveTimeConstant) {
  DisturbanceParams p;
  p.gust_std_m_s = -1.0;
  EXPECT_THROW(DisturbanceModel{p}, std::invalid_argument);
  p = DisturbanceParams{};
  p.gust_time_constant_s = 0.0;
  EXPECT_THROW(DisturbanceModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hilbench::plant

namespace hilbench::plant {
namespace {

// The phasor-rotation sampling used by the lockstep loop agrees with direct evaluation at the
// start, middle and end of every step, across re-anchoring and a step disturbance.
TEST(DisturbanceSampling, StepSamplesMatchDirectEvaluation) {
  DisturbanceParams p;
  p.sine_amplitude_rad_s2 = {2.0, 10.0, 20.0};
  p.sine_frequency_rad_s = {10.0, 10.0, 10.0};
  p.sine_phase_rad = {0.0, M_PI / 2.0, 0.3};
  p.step_magnitude_rad_s2 = {0.5, 0.0, -1.0};
  p.step_time_s = {1.2345, 0.0, 3.0};
  const DisturbanceModel model(p);
  DisturbanceState state;
  const double dt = 1e-3;
  double worst = 0.0;
  for (int n = 0; n < 5000; ++n) {
    const double t = n * dt;
    const DisturbanceOverStep s = model.sample_step(state, t, dt);
    worst = std::max(worst,
                     (s.start_rad_s2 - model.angular_acceleration_rad_s2(t)).cwiseAbs().maxCoeff());
    worst = std::max(
        worst,
        (s.mid_rad_s2 - model.angular_acceleration_rad_s2(t + 0.5 * dt)).cwiseAbs().maxCoeff());
    worst = std::max(
        worst, (s.end_rad_s2 - model.angular_acceleration_rad_s2(t + dt)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-11);
}

}  // namespace
}  // namespace hilbench::plant
