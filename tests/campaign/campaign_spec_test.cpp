// Campaign files of the step format: a complete file loads as written; every kind of mistake is
// refused before anything runs, naming file, line and the key's path.
#include "hilbench/server/campaign/campaign_spec.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "hilbench/server/campaign/sweep.hpp"
#include "server/server_test_support.hpp"

namespace hilbench::server::campaign {
namespace {

using namespace hilbench::server::testing;

const char* kGood = R"(campaign: step_demo
description: a campaign of every feature
defaults:
  bench.duration_s: 30
runs:
  - name: steps
    set: {perturbation.effectiveness_delta.pitch: 0.2}
    seed: 11
    steps:
      - name: hover
        duration_s: 3
        reference: {pitch: 0, roll: {hold: {offset_deg: 1}}, altitude_m: 2}
        checks:
          - {check: max_abs_error_deg, axis: pitch, limit: 0.5, window_s: [1, 3], source: controller}
          - {check: no_failsafe}
      - name: pitch_step
        duration_s: 4
        reference:
          pitch: {step: {amplitude_deg: 5, at_s: 0.5}}
          yaw: {chirp: {amplitude_deg: 2, frequency_hz: 0.1, frequency_end_hz: 1, sweep_time_s: 3}}
        disturbance: {roll: {amplitude_rad_s2: 2, frequency_rad_s: 10}}
        perturbation: {effectiveness_delta.yaw: -0.5}
        faults:
          - {fault: motor_loss, at_s: 1, motor: 2, thrust_fraction: 0.5, duration_s: 1}
          - {fault: can_drop, at_s: 2, target: uavcan.equipment.ahrs.RawIMU, rate: 0.1}
        checks:
          - {check: overshoot_percent, axis: pitch, limit: 20}
          - {check: settling_time_s, axis: pitch, limit: 2, band_deg: 0.5}
          - {check: esc_timeout_within_s, motor: 2, limit: 0.2, record_only: true}
          - {check: max_tilt_deg, limit: 30, name: stayed_upright}
  - name: mc
    sweep:
      monte_carlo:
        samples: 5
        seed: 3
        parameters: {perturbation.effectiveness_delta.roll: {uniform: [-0.8, 0.8]}}
    steps:
      - {name: hold, duration_s: 2, reference: {roll: {script: [[0, 0], [1, 3]]}}}
  - name: grid
    sweep:
      grid:
        perturbation.effectiveness_delta.pitch: [-0.8, 0.8]
        perturbation.effectiveness_delta.yaw: [-0.5, 0, 0.5]
    steps:
      - {name: hold, duration_s: 1}
)";

class CampaignSpecTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    base_ = load_config_dir(kConfigDir);
  }
  CampaignSpec load(const std::string& yaml) {
    path_ = write("campaign.yaml", yaml);
    return load_campaign_spec(path_, base_);
  }
  /// Expects loading `yaml` to fail with "<file>:<line>: <key>: ..." containing `what`.
  void expect_error(const std::string& yaml, int line, const std::string& key,
                    const std::string& what) {
    path_ = write("campaign.yaml", yaml);
    const std::string message = config_error_of([&] { (void)load_campaign_spec(path_, base_); });
    EXPECT_TRUE(contains(message, path_ + ":" + std::to_string(line) + ": " + key))
        << "expected " << path_ << ":" << line << ": " << key << " in: " << message;
    EXPECT_TRUE(contains(message, what)) << "expected '" << what << "' in: " << message;
    EXPECT_FALSE(contains(message, "\n")) << message;
  }
  /// kGood with the first occurrence of `from` replaced by `to`.
  static std::string good_with(const std::string& from, const std::string& to) {
    std::string s = kGood;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  }
  ConfigTree base_;
  std::string path_;
};

TEST_F(CampaignSpecTest, LoadsEveryFeatureAsWritten) {
  const CampaignSpec c = load(kGood);
  EXPECT_EQ(c.name, "step_demo");
  ASSERT_EQ(c.runs.size(), 3u);
  const RunSpec& r = c.runs[0];
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.seed, std::optional<std::uint64_t>(11));
  EXPECT_DOUBLE_EQ(r.duration_s(), 7.0);
  const StepSpec& hover = r.steps[0];
  EXPECT_EQ(hover.reference.axes[0].kind, ShapeKind::kHold);
  EXPECT_DOUBLE_EQ(hover.reference.axes[1].offset_deg, 1.0);
  EXPECT_DOUBLE_EQ(hover.reference.altitude_m, 2.0);
  ASSERT_EQ(hover.checks.size(), 2u);
  EXPECT_EQ(hover.checks[0].name, "max_abs_error_deg.pitch");
  EXPECT_DOUBLE_EQ(hover.checks[0].window_from_s, 1.0);
  EXPECT_EQ(hover.checks[0].source, CheckSpec::Source::kController);
  EXPECT_EQ(hover.checks[1].source, CheckSpec::Source::kTruth);
  EXPECT_EQ(hover.checks[1].kind, CheckKind::kNoFailsafe);
  EXPECT_DOUBLE_EQ(hover.checks[1].window_to_s, 3.0);  // the whole step by default
  const StepSpec& step = r.steps[1];
  EXPECT_EQ(step.reference.axes[0].kind, ShapeKind::kStep);
  EXPECT_DOUBLE_EQ(step.reference.axes[0].at_s, 0.5);
  EXPECT_LT(step.reference.altitude_m, 0.0);  // unchanged
  EXPECT_EQ(step.reference.axes[2].kind, ShapeKind::kChirp);
  EXPECT_DOUBLE_EQ(step.disturbance.at(1).amplitude_rad_s2, 2.0);
  EXPECT_DOUBLE_EQ(step.perturbation.at("effectiveness_delta.yaw"), -0.5);
  ASSERT_EQ(step.faults.size(), 2u);
  EXPECT_EQ(step.faults[0].kind, FaultKind::kMotorLoss);
  EXPECT_DOUBLE_EQ(step.faults[0].values[0], 2.0);
  EXPECT_DOUBLE_EQ(step.faults[0].values[1], 0.5);
  EXPECT_EQ(step.faults[0].duration_s, std::optional<double>(1.0));
  EXPECT_EQ(step.faults[1].target, "uavcan.equipment.ahrs.RawIMU");
  EXPECT_DOUBLE_EQ(step.faults[1].values[0], 0.1);
  EXPECT_EQ(step.checks[2].name, "esc_timeout_within_s.motor2");
  EXPECT_TRUE(step.checks[2].record_only);
  EXPECT_EQ(step.checks[3].name, "stayed_upright");
  EXPECT_EQ(c.runs[1].sweep.kind, SweepSpec::Kind::kMonteCarlo);
  EXPECT_EQ(c.runs[1].steps[0].reference.axes[1].script_points, 2u);
  EXPECT_EQ(expand_runs(c).size(), 1u + 5u + 6u);
}

TEST_F(CampaignSpecTest, RefusesAnUnknownStepField) {
  expect_error(
      good_with("        duration_s: 3\n", "        duration_s: 3\n        durration: 1\n"), 12,
      "runs[0].steps[0].durration", "unknown field");
}

TEST_F(CampaignSpecTest, RefusesAnUnknownCheck) {
  expect_error(good_with("{check: no_failsafe}", "{check: no_crash}"), 15,
               "runs[0].steps[0].checks[1].check", "unknown check 'no_crash'");
}

TEST_F(CampaignSpecTest, RefusesAFaultParameterOutOfRange) {
  expect_error(good_with("motor: 2, thrust", "motor: 7, thrust"), 24,
               "runs[0].steps[1].faults[0].motor", "7 is outside [1, 6]");
}

TEST_F(CampaignSpecTest, RefusesAnUnknownFault) {
  expect_error(good_with("fault: motor_loss", "fault: motor_lost"), 24,
               "runs[0].steps[1].faults[0].fault", "unknown fault 'motor_lost'");
}

TEST_F(CampaignSpecTest, RefusesAFieldOfAnotherFault) {
  expect_error(good_with("rate: 0.1}", "rate: 0.1, motor: 1}"), 25,
               "runs[0].steps[1].faults[1].motor", "not a field of fault can_drop");
}

TEST_F(CampaignSpecTest, RefusesAnUnknownCanTarget) {
  expect_error(good_with("target: uavcan.equipment.ahrs.RawIMU", "target: RawIMU"), 25,
               "runs[0].steps[1].faults[1].target", "not \"all\"");
}

TEST_F(CampaignSpecTest, RefusesAFaultAfterTheStep) {
  expect_error(good_with("at_s: 2, target", "at_s: 4, target"), 25,
               "runs[0].steps[1].faults[1].at_s", "not before the step's end");
}

TEST_F(CampaignSpecTest, RefusesSettlingTimeWithoutAStep) {
  expect_error(
      good_with("{check: settling_time_s, axis: pitch", "{check: settling_time_s, axis: roll"), 28,
      "runs[0].steps[1].checks[1]", "needs a step reference on roll");
}

TEST_F(CampaignSpecTest, RefusesAFailsafeCheckWithoutAFault) {
  expect_error(good_with("{check: no_failsafe}", "{check: failsafe_within_s, limit: 0.05}"), 15,
               "runs[0].steps[0].checks[1]", "injects none");
}

TEST_F(CampaignSpecTest, RefusesAWindowBeyondTheStep) {
  expect_error(good_with("window_s: [1, 3]", "window_s: [1, 3.5]"), 14,
               "runs[0].steps[0].checks[0].window_s[1]", "outside [0, 3]");
}

TEST_F(CampaignSpecTest, RefusesTheSameCheckTwice) {
  expect_error(
      good_with("{check: no_failsafe}", "{check: max_abs_error_deg, axis: pitch, limit: 1}"), 15,
      "runs[0].steps[0].checks[1]", "already in this step");
}

TEST_F(CampaignSpecTest, RefusesASweepOfAnUnknownKey) {
  const std::string message = config_error_of([&] {
    path_ = write("campaign.yaml", good_with("perturbation.effectiveness_delta.roll: {uniform",
                                             "perturbation.effectivness_delta.roll: {uniform"));
    (void)load_campaign_spec(path_, base_);
  });
  EXPECT_TRUE(contains(message, "perturbation.effectivness_delta.roll")) << message;
  EXPECT_TRUE(contains(message, "sweep of run 'mc'")) << message;
}

TEST_F(CampaignSpecTest, RefusesASweepValueOutsideTheSchemaRange) {
  const std::string message = config_error_of([&] {
    path_ = write("campaign.yaml", good_with("pitch: [-0.8, 0.8]", "pitch: [-0.8, 1.8]"));
    (void)load_campaign_spec(path_, base_);
  });
  EXPECT_TRUE(contains(message, "effectiveness_delta.pitch")) << message;
  EXPECT_TRUE(contains(message, "grid")) << message;
}

TEST_F(CampaignSpecTest, RefusesAReferenceBeyondTheSticks) {
  const std::string message = config_error_of([&] {
    path_ = write("campaign.yaml", good_with("amplitude_deg: 5, at_s", "amplitude_deg: 50, at_s"));
    (void)load_campaign_spec(path_, base_);
  });
  EXPECT_TRUE(contains(message, path_ + ":16: steps.pitch_step.reference.pitch: reaches 50"))
      << message;
  EXPECT_TRUE(contains(message, "can.rc_max_tilt_deg")) << message;
}

TEST_F(CampaignSpecTest, RefusesAStepPerturbationOfAnUnknownKey) {
  const std::string message = config_error_of([&] {
    path_ =
        write("campaign.yaml", good_with("{effectiveness_delta.yaw: -0.5}", "{effect.yaw: -0.5}"));
    (void)load_campaign_spec(path_, base_);
  });
  EXPECT_TRUE(contains(message, "perturbation.effect.yaw")) << message;
  EXPECT_TRUE(contains(message, "pitch_step")) << message;
}

TEST_F(CampaignSpecTest, RefusesDuplicateStepNamesAndBadNames) {
  expect_error(good_with("name: pitch_step", "name: hover"), 16, "runs[0].steps[1].name",
               "appears twice");
  expect_error(good_with("name: pitch_step", "name: Pitch Step"), 16, "runs[0].steps[1].name",
               "a-z 0-9");
}

TEST_F(CampaignSpecTest, RefusesAnUnknownSourceAndASourceOnANonAngleCheck) {
  expect_error(good_with("source: controller}", "source: estimator}"), 14,
               "runs[0].steps[0].checks[0].source", "not truth or controller");
  expect_error(good_with("{check: no_failsafe}", "{check: no_failsafe, source: truth}"), 15,
               "runs[0].steps[0].checks[1].source", "not a field of check no_failsafe");
}

TEST_F(CampaignSpecTest, RefusesAnUnknownReferenceShape) {
  expect_error(good_with("roll: {hold: {offset_deg: 1}}", "roll: {triangle: {offset_deg: 1}}"), 12,
               "runs[0].steps[0].reference.roll.triangle", "unknown reference shape");
}

TEST_F(CampaignSpecTest, ShippedCampaignsAllLoad) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kConfigDir + "/campaigns")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW((void)load_campaign_spec(entry.path().string(), base_));
    ++loaded;
  }
  EXPECT_GE(loaded, 1);
}

}  // namespace
}  // namespace hilbench::server::campaign
