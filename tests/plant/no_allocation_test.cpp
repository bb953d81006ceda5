// The hot path (plant step, IMU accumulate/sample, magnetometer, wind) must not allocate.
// This file replaces the global allocation functions for the whole plant_tests executable with
// counting versions; only the count taken around the hot-path loop is asserted.
#include <gtest/gtest.h>

#include "common/counting_allocator.hpp"
#include "hilbench/plant/disturbances.hpp"
#include "hilbench/plant/hexarotor_plant.hpp"
#include "hilbench/plant/imu_model.hpp"

namespace hilbench::plant {
namespace {

TEST(NoAllocation, CounterSeesAllocations) {
  const long before = hilbench::testing::allocation_count();
  int* volatile p = new int(3);  // volatile: the compiler may not elide the new/delete pair
  delete p;
  EXPECT_EQ(hilbench::testing::allocation_count() - before, 1);
}

TEST(NoAllocation, PlantStepImuAndDisturbancesDoNotAllocate) {
  const HexarotorPlant plant(VehicleParams{}, Perturbation{});
  ImuParams imu_params;
  imu_params.gyro.noise_density_per_sqrt_hz = 0.003;
  imu_params.gyro.bias_random_walk_per_sqrt_s = 1e-4;
  imu_params.gyro.lsb = 1e-4;
  const ImuModel imu(imu_params);
  const MagnetometerModel mag(MagParams{});
  DisturbanceParams disturbance_params;
  disturbance_params.sine_amplitude_rad_s2 = Eigen::Vector3d(2, 10, 20);
  disturbance_params.sine_frequency_rad_s = Eigen::Vector3d(10, 10, 10);
  disturbance_params.gust_std_m_s = 1.0;
  const DisturbanceModel disturbances(disturbance_params);

  PlantState state = plant.hover_state(20.0);
  ImuState imu_state = imu.initial_state(1);
  MagState mag_state = mag.initial_state(2);
  DisturbanceState disturbance_state;
  disturbance_state.random = seed_random(3);
  ActuatorInput input;
  input.esc_command.fill(static_cast<int>(plant.hover_command()));
  ExternalInput external;
  double checksum = 0.0;

  const long before = hilbench::testing::allocation_count();
  for (int i = 0; i < 1000; ++i) {
    external.disturbance_rad_s2 = disturbances.angular_acceleration_rad_s2(state.time_s);
    external.wind_ned_m_s = disturbances.advance_wind(disturbance_state, 0.001);
    plant.step(state, input, external, 0.001);
    const Eigen::Vector3d force = plant.specific_force_body_m_s2(state, input, external);
    imu.accumulate(imu_state, state.omega_body_rad_s, force, 0.001);
    const ImuSample sample = imu.sample(imu_state, state.time_s, state.omega_body_rad_s, force);
    checksum +=
        sample.gyro_rad_s.sum() + mag.sample_gauss(mag_state, state.q_world_from_body).sum();
  }
  const long allocations = hilbench::testing::allocation_count() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace hilbench::plant
