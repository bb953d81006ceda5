// The reference shapes of campaign steps (server/include/hilbench/server/reference_shape.hpp):
// values and rates against the formulas, the text form the bench receives, its errors.
#include "hilbench/server/reference_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hilbench::server {
namespace {

constexpr double kPi = 3.14159265358979323846;

ReferenceShape make(ShapeKind kind) {
  ReferenceShape s;
  s.kind = kind;
  s.offset_deg = 1.0;
  s.amplitude_deg = 4.0;
  return s;
}

TEST(ReferenceShape, StepSwitchesAtItsTime) {
  ReferenceShape s = make(ShapeKind::kStep);
  s.at_s = 2.0;
  EXPECT_DOUBLE_EQ(evaluate(s, 1.999).value_deg, 1.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 2.0).value_deg, 5.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 2.0).rate_deg_s, 0.0);
}

TEST(ReferenceShape, RampClimbsAtAmplitudeOverRampTime) {
  ReferenceShape s = make(ShapeKind::kRamp);
  s.at_s = 1.0;
  s.ramp_time_s = 2.0;
  EXPECT_DOUBLE_EQ(evaluate(s, 0.5).value_deg, 1.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 2.0).value_deg, 3.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 2.0).rate_deg_s, 2.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 9.0).value_deg, 5.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 9.0).rate_deg_s, 0.0);
}

TEST(ReferenceShape, SineAndItsDerivative) {
  ReferenceShape s = make(ShapeKind::kSine);
  s.frequency_hz = 0.5;
  s.phase_rad = 0.3;
  const double t = 0.7, w = 2 * kPi * 0.5;
  EXPECT_NEAR(evaluate(s, t).value_deg, 1.0 + 4.0 * std::sin(w * t + 0.3), 1e-12);
  EXPECT_NEAR(evaluate(s, t).rate_deg_s, 4.0 * w * std::cos(w * t + 0.3), 1e-12);
}

TEST(ReferenceShape, SquareTakesTheSignOfTheSine) {
  ReferenceShape s = make(ShapeKind::kSquare);
  s.frequency_hz = 1.0;
  EXPECT_DOUBLE_EQ(evaluate(s, 0.0).value_deg, 5.0);  // sgn(0) = +1
  EXPECT_DOUBLE_EQ(evaluate(s, 0.25).value_deg, 5.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 0.75).value_deg, -3.0);
}

TEST(ReferenceShape, ChirpFrequencyRisesLinearlyThenHolds) {
  ReferenceShape s = make(ShapeKind::kChirp);
  s.frequency_hz = 1.0;
  s.frequency_end_hz = 3.0;
  s.sweep_time_s = 2.0;
  // The instantaneous frequency is the phase's slope / 2 pi: check it numerically.
  auto phase_slope_hz = [&](double t) {
    // value = offset + A sin(phi): recover phi' from the rate at a zero crossing of cos is
    // awkward, so differentiate the value instead where cos(phi) is not small.
    const double h = 1e-6;
    const double dv = (evaluate(s, t + h).value_deg - evaluate(s, t - h).value_deg) / (2 * h);
    return dv;
  };
  for (double t : {0.3, 1.1, 1.9, 2.5, 3.7}) {
    EXPECT_NEAR(phase_slope_hz(t), evaluate(s, t).rate_deg_s, 1e-4) << "t = " << t;
  }
  // After the sweep the phase advances at f_end: one period later the value repeats.
  EXPECT_NEAR(evaluate(s, 2.5).value_deg, evaluate(s, 2.5 + 1.0 / 3.0).value_deg, 1e-9);
  // At t = 1 the frequency is 2 Hz: phi(1) = 2 pi (1 + 0.5) .
  EXPECT_NEAR(evaluate(s, 1.0).value_deg, 1.0 + 4.0 * std::sin(2 * kPi * 1.5), 1e-12);
}

TEST(ReferenceShape, ScriptHoldsEachStickPosition) {
  ReferenceShape s;
  s.kind = ShapeKind::kScript;
  s.script_points = 3;
  s.script_time_s = {0.5, 1.0, 2.0};
  s.script_deg = {2.0, -3.0, 0.0};
  EXPECT_DOUBLE_EQ(evaluate(s, 0.0).value_deg, 2.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 1.5).value_deg, -3.0);
  EXPECT_DOUBLE_EQ(evaluate(s, 5.0).value_deg, 0.0);
}

TEST(StepReferenceText, RoundTripsEveryShape) {
  StepReference r;
  r.axes[0] = make(ShapeKind::kChirp);
  r.axes[0].frequency_hz = 0.1;
  r.axes[0].frequency_end_hz = 2.5;
  r.axes[0].sweep_time_s = 8.0;
  r.axes[1] = make(ShapeKind::kRamp);
  r.axes[1].at_s = 0.25;
  r.axes[1].ramp_time_s = 1.5;
  r.axes[2].kind = ShapeKind::kScript;
  r.axes[2].script_points = 2;
  r.axes[2].script_time_s = {0.0, 3.0};
  r.axes[2].script_deg = {10.0, -10.0};
  r.altitude_m = 2.5;
  const std::string text = encode_step_reference(r);
  ASSERT_FALSE(text.empty());
  const StepReference back = decode_step_reference(text);
  EXPECT_EQ(encode_step_reference(back), text);
  for (double t : {0.0, 0.4, 1.3, 4.0, 9.0}) {
    for (std::size_t a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(evaluate(back.axes[a], t).value_deg, evaluate(r.axes[a], t).value_deg);
    }
  }
  EXPECT_DOUBLE_EQ(back.altitude_m, 2.5);
}

TEST(StepReferenceText, TooLongEncodesToNothing) {
  StepReference r;
  r.axes[0].kind = ShapeKind::kScript;
  r.axes[0].script_points = kMaxScriptPoints;
  for (std::size_t i = 0; i < kMaxScriptPoints; ++i) {
    r.axes[0].script_time_s[i] = 100.123456 + static_cast<double>(i);
    r.axes[0].script_deg[i] = -12.3456789;
  }
  EXPECT_EQ(encode_step_reference(r, 255), "");
  EXPECT_FALSE(encode_step_reference(r, 4096).empty());
}

TEST(StepReferenceText, ErrorsNameThePart) {
  auto error = [](const std::string& text) {
    try {
      (void)decode_step_reference(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("hold:0;hold:0;alt=1").find("parts"), std::string::npos);
  EXPECT_NE(error("wobble:1;hold:0;hold:0;alt=1").find("pitch: unknown shape 'wobble'"),
            std::string::npos);
  EXPECT_NE(error("hold:0;step:1,2;hold:0;alt=1").find("roll: step takes 3 values"),
            std::string::npos);
  EXPECT_NE(error("hold:0;hold:0;hold:x;alt=1").find("yaw: 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error("hold:0;hold:0;script:1,2,0.5,3;alt=1").find("increase"), std::string::npos);
  EXPECT_NE(error("hold:0;hold:0;hold:0;altitude=1").find("alt="), std::string::npos);
}

}  // namespace
}  // namespace hilbench::server
