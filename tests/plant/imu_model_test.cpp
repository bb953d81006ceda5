// IMU model: determinism, noise and bias statistics, increments, quantization, saturation.
#include "hilbench/plant/imu_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace hilbench::plant {
namespace {

ImuParams noisy_params() {
  ImuParams p;
  p.rate_hz = 1000.0;
  p.gyro.noise_density_per_sqrt_hz = 0.003;
  p.gyro.bias_random_walk_per_sqrt_s = 1e-4;
  p.gyro.initial_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  p.gyro.scale_error = Eigen::Vector3d(0.002, -0.001, 0.003);
  p.accel.noise_density_per_sqrt_hz = 0.002;
  p.accel.bias_random_walk_per_sqrt_s = 3e-4;
  return p;
}

std::vector<ImuSample> run(const ImuModel& imu, std::uint64_t seed, int count) {
  ImuState state = imu.initial_state(seed);
  std::vector<ImuSample> out;
  const Eigen::Vector3d omega(0.1, -0.2, 0.3);
  const Eigen::Vector3d force(0.0, 0.0, -9.8);
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < 4; ++j) imu.accumulate(state, omega, force, 0.00025);
    out.push_back(imu.sample(state, i * 0.001, omega, force));
  }
  return out;
}

TEST(ImuModel, SameSeedSameSequenceBitForBitDifferentSeedDiffers) {
  const ImuModel imu(noisy_params());
  const auto a = run(imu, 123, 500);
  const auto b = run(imu, 123, 500);
  const auto c = run(imu, 124, 500);
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].gyro_rad_s, b[i].gyro_rad_s);
    ASSERT_EQ(a[i].accel_m_s2, b[i].accel_m_s2);
    ASSERT_EQ(a[i].delta_angle_rad, b[i].delta_angle_rad);
    ASSERT_EQ(a[i].delta_velocity_m_s, b[i].delta_velocity_m_s);
    differing += a[i].gyro_rad_s != c[i].gyro_rad_s ? 1 : 0;
  }
  EXPECT_EQ(differing, 500);
}

TEST(ImuModel, WhiteNoiseStdIsDensityTimesSqrtRate) {
  ImuParams p;
  p.rate_hz = 800.0;
  p.gyro.noise_density_per_sqrt_hz = 0.004;
  p.accel.noise_density_per_sqrt_hz = 0.02;
  const ImuModel imu(p);
  ImuState state = imu.initial_state(5);
  constexpr int kN = 100000;
  Eigen::Vector3d gyro_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d dangle_sq = Eigen::Vector3d::Zero();
  const double interval = 1.0 / p.rate_hz;
  for (int i = 0; i < kN; ++i) {
    imu.accumulate(state, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), interval);
    const ImuSample s = imu.sample(state, 0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    gyro_sq += s.gyro_rad_s.cwiseAbs2();
    accel_sq += s.accel_m_s2.cwiseAbs2();
    dangle_sq += s.delta_angle_rad.cwiseAbs2();
  }
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(std::sqrt(gyro_sq(axis) / kN) / (0.004 * std::sqrt(800.0)), 1.0, 0.05);
    EXPECT_NEAR(std::sqrt(accel_sq(axis) / kN) / (0.02 * std::sqrt(800.0)), 1.0, 0.05);
    EXPECT_NEAR(std::sqrt(dangle_sq(axis) / kN) / (0.004 * std::sqrt(interval)), 1.0, 0.05);
  }
}

TEST(ImuModel, BiasRandomWalkVarianceGrowsLinearly) {
  ImuParams p;
  p.rate_hz = 1000.0;
  p.gyro.bias_random_walk_per_sqrt_s = 0.01;
  const ImuModel imu(p);
  constexpr int kRuns = 1500;
  constexpr int kEarly = 250;
  constexpr int kLate = 1000;
  double early_sq = 0.0;
  double late_sq = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    ImuState state = imu.initial_state(1000 + run);
    for (int i = 0; i <= kLate; ++i) {
      // Sample i shows the bias after i walk steps.
      const ImuSample s = imu.sample(state, 0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      if (i == kEarly) early_sq += s.gyro_rad_s.squaredNorm();
      if (i == kLate) late_sq += s.gyro_rad_s.squaredNorm();
    }
  }
  const double var_per_step = 0.01 * 0.01 / p.rate_hz;
  EXPECT_NEAR(early_sq / (3 * kRuns) / (kEarly * var_per_step), 1.0, 0.08);
  EXPECT_NEAR(late_sq / (3 * kRuns) / (kLate * var_per_step), 1.0, 0.08);
}

TEST(ImuModel, NoiseFreeIncrementsEqualSumOfTruth) {
  const ImuModel imu(ImuParams{});
  ImuState state = imu.initial_state(1);
  Eigen::Vector3d angle = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d omega(0.1 * j, -0.2, 0.05 * j * j);
    const Eigen::Vector3d force(1.0, -j * 0.5, -9.8);
    imu.accumulate(state, omega, force, 0.00025);
    angle += omega * 0.00025;
    velocity += force * 0.00025;
  }
  const ImuSample s = imu.sample(state, 0.001, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6));
  EXPECT_LT((s.delta_angle_rad - angle).norm(), 1e-15);
  EXPECT_LT((s.delta_velocity_m_s - velocity).norm(), 1e-15);
  EXPECT_NEAR(s.integration_interval_s, 0.001, 1e-15);
  EXPECT_EQ(s.gyro_rad_s, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.accel_m_s2, Eigen::Vector3d(4, 5, 6));
  // The increments restart after a sample.
  const ImuSample next = imu.sample(state, 0.002, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(next.delta_angle_rad.norm(), 0.0);
  EXPECT_EQ(next.integration_interval_s, 0.0);
}

TEST(ImuModel, ScaleErrorAndBiasApplyToRatesAndIncrements) {
  ImuParams p;
  p.gyro.scale_error = Eigen::Vector3d(0.01, 0.0, -0.02);
  p.gyro.initial_bias = Eigen::Vector3d(0.1, 0.2, 0.3);
  const ImuModel imu(p);
  ImuState state = imu.initial_state(1);
  const Eigen::Vector3d omega(1.0, 1.0, 1.0);
  imu.accumulate(state, omega, Eigen::Vector3d::Zero(), 0.002);
  const ImuSample s = imu.sample(state, 0.0, omega, Eigen::Vector3d::Zero());
  EXPECT_LT((s.gyro_rad_s - Eigen::Vector3d(1.11, 1.2, 1.28)).norm(), 1e-12);
  EXPECT_LT((s.delta_angle_rad - 0.002 * Eigen::Vector3d(1.11, 1.2, 1.28)).norm(), 1e-15);
}

TEST(ImuModel, QuantizationAndSaturation) {
  ImuParams p;
  p.gyro.lsb = 0.01;
  p.gyro.full_scale = 2.0;
  p.accel.lsb = 0.5;
  p.accel.full_scale = 16.0;
  const ImuModel imu(p);
  ImuState state = imu.initial_state(1);
  const ImuSample s = imu.sample(state, 0.0, Eigen::Vector3d(0.123, 0.127, -0.126),
                                 Eigen::Vector3d(1.2, 40.0, -99.0));
  EXPECT_NEAR(s.gyro_rad_s.x(), 0.12, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s.y(), 0.13, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s.z(), -0.13, 1e-12);
  EXPECT_DOUBLE_EQ(s.accel_m_s2.x(), 1.0);
  EXPECT_DOUBLE_EQ(s.accel_m_s2.y(), 16.0);
  EXPECT_DOUBLE_EQ(s.accel_m_s2.z(), -16.0);
  const ImuSample big =
      imu.sample(state, 0.0, Eigen::Vector3d(5, -5, 1.999), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(big.gyro_rad_s.x(), 2.0);
  EXPECT_DOUBLE_EQ(big.gyro_rad_s.y(), -2.0);
  EXPECT_NEAR(big.gyro_rad_s.z(), 2.0, 1e-12);
}

void expect_invalid(const ImuParams& p, const std::string& name) {
  try {
    const ImuModel imu(p);
    ADD_FAILURE() << "no exception for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(ImuModel, ValidatesParametersNamingThem) {
  ImuParams p;
  p.rate_hz = 0.0;
  expect_invalid(p, "rate_hz");
  p = ImuParams{};
  p.gyro.noise_density_per_sqrt_hz = -1.0;
  expect_invalid(p, "gyro.noise_density_per_sqrt_hz");
  p = ImuParams{};
  p.accel.bias_random_walk_per_sqrt_s = -1.0;
  expect_invalid(p, "accel.bias_random_walk_per_sqrt_s");
  p = ImuParams{};
  p.accel.lsb = -0.1;
  expect_invalid(p, "accel.lsb");
  p = ImuParams{};
  p.gyro.full_scale = 0.0;
  expect_invalid(p, "gyro.full_scale");
}

}  // namespace
}  // namespace hilbench::plant
