// Checks judged on synthetic telemetry whose answer is known: each check passes and fails on
// the right side of its limit, and never passes on missing data.
#include "hilbench/server/campaign/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hilbench::server::campaign {
namespace {

// 10 s of attitude at 100 Hz; pitch follows err(t) below the reference 0.
RunTelemetry series(const std::function<double(double)>& pitch_deg, double step_start_s = 0.0) {
  RunTelemetry t;
  for (int i = 0; i <= 1000; ++i) {
    AttitudeSample s;
    s.t_s = step_start_s + 0.01 * i;
    s.angle_deg[0] = pitch_deg(0.01 * i);
    t.attitude.push_back(s);
  }
  return t;
}

CheckSpec check(CheckKind kind, double limit, int axis = 0) {
  CheckSpec c;
  c.kind = kind;
  c.name = check_kind_name(kind);
  c.limit = limit;
  c.axis = axis;
  c.window_to_s = 10.0;
  return c;
}

StepSpec step_with(std::vector<CheckSpec> checks) {
  StepSpec s;
  s.name.assign(1, 's');
  s.duration_s = 10.0;
  s.checks = std::move(checks);
  return s;
}

std::vector<CheckVerdict> judge(const StepSpec& s, const RunTelemetry& t, StepTiming timing = {}) {
  std::vector<CheckVerdict> v;
  (void)evaluate_step(s, timing, t, v);
  return v;
}

TEST(Checks, MaxAndRmsErrorOnBothSidesOfTheLimit) {
  // pitch = 0.2 sin(t): max |e| 0.2, RMS 0.2 / sqrt 2 over whole periods.
  const RunTelemetry t = series([](double x) { return 0.2 * std::sin(2 * M_PI * x); });
  const auto pass = judge(
      step_with({check(CheckKind::kMaxAbsErrorDeg, 0.21), check(CheckKind::kRmsErrorDeg, 0.15)}),
      t);
  EXPECT_TRUE(pass[0].passed) << pass[0].message;
  EXPECT_NEAR(pass[0].value, 0.2, 1e-3);
  EXPECT_NEAR(pass[1].value, 0.2 / std::sqrt(2.0), 1e-3);
  EXPECT_TRUE(pass[1].passed);
  const auto fail = judge(
      step_with({check(CheckKind::kMaxAbsErrorDeg, 0.19), check(CheckKind::kRmsErrorDeg, 0.14)}),
      t);
  EXPECT_FALSE(fail[0].passed);
  EXPECT_FALSE(fail[1].passed);
  EXPECT_NE(fail[0].message.find("> 0.19"), std::string::npos) << fail[0].message;
}

TEST(Checks, WindowsCountFromTheStepStart) {
  // A 1 deg excursion at 1..2 s into the step, the step starting at bench time 50 s.
  const RunTelemetry t = series([](double x) { return x >= 1.0 && x < 2.0 ? 1.0 : 0.0; }, 50.0);
  CheckSpec late = check(CheckKind::kMaxAbsErrorDeg, 0.1);
  late.window_from_s = 2.5;
  StepTiming timing;
  timing.start_s = 50.0;
  EXPECT_TRUE(judge(step_with({late}), t, timing)[0].passed);
  late.window_from_s = 1.5;
  EXPECT_FALSE(judge(step_with({late}), t, timing)[0].passed);
}

TEST(Checks, OvershootAndSettlingOfAStep) {
  // A 5 deg step at 1 s, answered by a second-order response peaking 20 % over.
  const double zeta = 0.456;  // overshoot exp(-zeta pi / sqrt(1 - zeta^2)) = 0.2
  const double wn = 8.0, wd = wn * std::sqrt(1 - zeta * zeta);
  auto response = [&](double x) {
    if (x < 1.0) return 0.0;
    const double u = x - 1.0;
    return 5.0 *
           (1 - std::exp(-zeta * wn * u) *
                    (std::cos(wd * u) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * u)));
  };
  RunTelemetry t = series(response);
  for (AttitudeSample& s : t.attitude) s.reference_deg[0] = s.t_s >= 1.0 ? 5.0 : 0.0;
  StepSpec s =
      step_with({check(CheckKind::kOvershootPercent, 21), check(CheckKind::kSettlingTimeS, 1.5)});
  s.reference.axes[0].kind = ShapeKind::kStep;
  s.reference.axes[0].amplitude_deg = 5.0;
  s.reference.axes[0].at_s = 1.0;
  s.checks[1].band_deg = 0.1;  // 2 % of 5 deg: settles after ~4 / (zeta wn) = 1.1 s
  const auto v = judge(s, t);
  EXPECT_NEAR(v[0].value, 20.0, 0.5);
  EXPECT_TRUE(v[0].passed);
  EXPECT_GT(v[1].value, 0.6);
  EXPECT_LT(v[1].value, 1.2);
  EXPECT_TRUE(v[1].passed) << v[1].message;
  s.checks[0].limit = 19.0;
  s.checks[1].limit = 0.5;
  const auto f = judge(s, t);
  EXPECT_FALSE(f[0].passed);
  EXPECT_FALSE(f[1].passed);
}

TEST(Checks, NotSettledAtTheEndFails) {
  RunTelemetry t = series([](double x) { return x > 9.0 ? 1.0 : 0.0; });
  StepSpec s = step_with({check(CheckKind::kSettlingTimeS, 100)});
  s.reference.axes[0].kind = ShapeKind::kStep;
  s.checks[0].band_deg = 0.5;
  const auto v = judge(s, t);
  EXPECT_FALSE(v[0].passed);
  EXPECT_NE(v[0].message.find("not settled"), std::string::npos) << v[0].message;
}

TEST(Checks, FailsafeWithinCountsFromTheFaultEvent) {
  RunTelemetry t = series([](double) { return 0.0; });
  for (AttitudeSample& s : t.attitude) s.failsafe = s.t_s >= 3.04 ? 1 : 0;
  CheckSpec c = check(CheckKind::kFailsafeWithinS, 0.05, -1);
  StepTiming timing;
  timing.fault_at_s = {3.0};
  auto v = judge(step_with({c}), t, timing);
  EXPECT_TRUE(v[0].passed) << v[0].message;
  EXPECT_NEAR(v[0].value, 0.04, 1e-9);
  timing.fault_at_s = {2.98};
  v = judge(step_with({c}), t, timing);
  EXPECT_FALSE(v[0].passed);  // 60 ms
  timing.fault_at_s = {};
  v = judge(step_with({c}), t, timing);
  EXPECT_FALSE(v[0].passed);  // the event never came: no pass on missing data
  EXPECT_NE(v[0].message.find("no data"), std::string::npos);
  for (AttitudeSample& s : t.attitude) s.failsafe = 0;
  timing.fault_at_s = {3.0};
  v = judge(step_with({c}), t, timing);
  EXPECT_FALSE(v[0].passed);
  EXPECT_NE(v[0].message.find("no failsafe"), std::string::npos) << v[0].message;
}

TEST(Checks, NoFailsafeAndEscTimeout) {
  RunTelemetry t = series([](double) { return 0.0; });
  EXPECT_TRUE(judge(step_with({check(CheckKind::kNoFailsafe, 0, -1)}), t)[0].passed);
  t.attitude[500].failsafe = 2;
  EXPECT_FALSE(judge(step_with({check(CheckKind::kNoFailsafe, 0, -1)}), t)[0].passed);
  for (int i = 0; i <= 100; ++i) {
    EscSample e;
    e.t_s = 0.1 * i;
    e.timed_out[2] = e.t_s >= 4.25;
    t.esc.push_back(e);
  }
  CheckSpec c = check(CheckKind::kEscTimeoutWithinS, 0.3, -1);
  c.motor = 3;
  StepTiming timing;
  timing.fault_at_s = {4.0};
  const auto v = judge(step_with({c}), t, timing);
  EXPECT_TRUE(v[0].passed) << v[0].message;
  EXPECT_NEAR(v[0].value, 0.3, 1e-9);
  c.motor = 2;
  EXPECT_FALSE(judge(step_with({c}), t, timing)[0].passed);
}

TEST(Checks, SaturationCountsRotorsAtTheirEnds) {
  RunTelemetry t;
  for (int i = 0; i < 100; ++i) {
    EscSample e;
    e.t_s = 0.05 * i;
    e.command_raw.fill(4000);
    if (i % 4 == 0) e.command_raw[5] = 8191;
    t.esc.push_back(e);
  }
  const auto v = judge(step_with({check(CheckKind::kSaturationFraction, 0.3, -1)}), t);
  EXPECT_NEAR(v[0].value, 0.25, 1e-12);
  EXPECT_TRUE(v[0].passed);
}

TEST(Checks, MissingTelemetryNeverPasses) {
  const RunTelemetry empty;
  for (CheckKind k :
       {CheckKind::kMaxAbsErrorDeg, CheckKind::kNoFailsafe, CheckKind::kClosedLoopLatencyMs,
        CheckKind::kSaturationFraction, CheckKind::kMaxTiltDeg}) {
    const auto v = judge(step_with({check(k, 1e9)}), empty);
    EXPECT_FALSE(v[0].passed) << check_kind_name(k);
    EXPECT_NE(v[0].message.find("no data"), std::string::npos) << v[0].message;
  }
}

TEST(Checks, RecordOnlyKeepsTheOutcomeButCannotFail) {
  const RunTelemetry t = series([](double x) { return x > 5 ? 60.0 : 0.0; });
  CheckSpec c = check(CheckKind::kMaxTiltDeg, 30, -1);
  c.record_only = true;
  const auto v = judge(step_with({c}), t);
  EXPECT_TRUE(v[0].passed);
  EXPECT_DOUBLE_EQ(v[0].value, 60.0);
  EXPECT_EQ(v[0].comparison, "record");
  EXPECT_NE(v[0].message.find("beyond the limit"), std::string::npos) << v[0].message;
}

TEST(Checks, ControllerSourceJudgesTheControllersOwnError) {
  // The truth is 0.3 deg off; the controller believes itself 0.05 deg off.
  RunTelemetry t = series([](double) { return -0.3; });
  CheckSpec c = check(CheckKind::kMaxAbsErrorDeg, 0.1);
  EXPECT_FALSE(judge(step_with({c}), t)[0].passed);
  c.source = CheckSpec::Source::kController;
  auto v = judge(step_with({c}), t);
  EXPECT_FALSE(v[0].passed);  // no estimate reported: no data, no pass
  EXPECT_NE(v[0].message.find("no attitude estimate"), std::string::npos) << v[0].message;
  for (AttitudeSample& s : t.attitude) {
    s.has_controller_error = true;
    s.controller_error_deg = {0.05, 0.0, 0.0};
  }
  v = judge(step_with({c}), t);
  EXPECT_TRUE(v[0].passed) << v[0].message;
  EXPECT_NEAR(v[0].value, 0.05, 1e-12);
  EXPECT_NE(v[0].metric.find("controller's"), std::string::npos);
  std::vector<CheckVerdict> verdicts;
  const StepResult r = evaluate_step(step_with({}), {}, t, verdicts);
  EXPECT_NEAR(r.metrics.at("max_abs_error_deg.pitch"), 0.3, 1e-12);
  EXPECT_NEAR(r.metrics.at("max_abs_error_deg.pitch.controller"), 0.05, 1e-12);
}

TEST(Checks, YawErrorWrapsAround) {
  AttitudeSample s;
  s.reference_deg[2] = 179.0;
  s.angle_deg[2] = -179.0;
  EXPECT_NEAR(tracking_error_deg(s, 2), -2.0, 1e-12);
}

}  // namespace
}  // namespace hilbench::server::campaign
