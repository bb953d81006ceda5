#include "hilbench/controller/altitude_hold.hpp"

#include <gtest/gtest.h>

namespace hilbench::controller {
namespace {

TEST(AltitudeHold, HoverThrustIsWeightAndTiltCompensated) {
  const AltitudeHold hold(AltitudeHoldParams{});
  AltitudeHoldState s;
  EXPECT_NEAR(hold.step(s, 10, 0, 10, 0, Eigen::Vector3d::Zero(), 0.001), 2.0 * 9.80665, 1e-9);
  const double tilted = hold.step(s, 10, 0, 10, 0, {0.3, 0.2, 0.0}, 0.001);
  EXPECT_NEAR(tilted, 2.0 * 9.80665 / (std::cos(0.3) * std::cos(0.2)), 1e-9);
}

TEST(AltitudeHold, ClimbsToTheReferenceOnAPointMass) {
  const AltitudeHold hold(AltitudeHoldParams{});
  AltitudeHoldState s;
  double h = 0.0;
  double v = 0.0;
  const double mass_kg = 2.2;  // 10 % heavier than the controller believes: the integral fixes it
  for (int k = 0; k < 30000; ++k) {
    const double thrust = hold.step(s, 5.0, 0.0, h, v, Eigen::Vector3d::Zero(), 1e-3);
    v += (thrust / mass_kg - 9.80665) * 1e-3;
    h += v * 1e-3;
  }
  EXPECT_NEAR(h, 5.0, 1e-3);
}

TEST(AltitudeHold, ClampsAndStopsIntegratingWhenSaturated) {
  const AltitudeHold hold(AltitudeHoldParams{});
  AltitudeHoldState s;
  for (int k = 0; k < 1000; ++k) {
    EXPECT_LE(hold.step(s, 1000.0, 0, 0, 0, Eigen::Vector3d::Zero(), 1e-3), 48.0);
  }
  EXPECT_EQ(s.integral_m_s, 0.0);
}

}  // namespace
}  // namespace hilbench::controller
