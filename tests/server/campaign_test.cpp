// Campaign files: the paper campaign, the precedence of the layers, and one-line errors naming
// the campaign file, the line and (for a run's overrides) the run.
#include "hilbench/server/campaign.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "server_test_support.hpp"

namespace hilbench::server {
namespace {

using namespace hilbench::server::testing;

const CampaignRun& find_run(const Campaign& campaign, const std::string& name) {
  for (const CampaignRun& run : campaign.runs) {
    if (run.name == name) return run;
  }
  throw std::runtime_error("no run " + name);
}

class CampaignTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    base_ = load_config_dir(kConfigDir);
  }
  // Writes `yaml` as a campaign and returns the ConfigError load_campaign throws for it.
  std::string load_error(const std::string& yaml, const std::vector<std::string>& cli = {}) {
    path_ = write("campaign.yaml", yaml);
    try {
      (void)load_campaign(path_, base_, cli);
    } catch (const ConfigError& e) {
      const std::string message = e.what();
      EXPECT_FALSE(contains(message, "\n")) << "not one line: " << message;
      return message;
    }
    ADD_FAILURE() << "expected a ConfigError for:\n" << yaml;
    return {};
  }
  std::string path_;
  ConfigTree base_;
};

TEST_F(CampaignTest, PaperCampaignLoadsWithItsRuns) {
  const Campaign c = load_campaign(kPaperCampaign, base_, {});
  EXPECT_EQ(c.file, kPaperCampaign);
  EXPECT_EQ(c.name, "paper");
  EXPECT_FALSE(c.description.empty());
  std::vector<std::string> names;
  for (const CampaignRun& run : c.runs) names.push_back(run.name);
  const std::vector<std::string> expected = {"a_nominal_lqr",
                                             "b_lqr_delta_plus",
                                             "b_lqr_delta_minus",
                                             "c_rc_moderate_delta_plus",
                                             "c_rc_moderate_delta_minus",
                                             "d_rc_large_delta_plus",
                                             "d_rc_large_delta_minus",
                                             "e_hover_experiment"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(c.runs.front().figure, "Fig. 4");
  EXPECT_EQ(c.runs.back().figure, "Fig. 10-11");
  EXPECT_FALSE(c.runs.back().description.empty());
}

TEST_F(CampaignTest, HoverExperimentRunHasTheExperimentSet) {
  const Campaign c = load_campaign(kPaperCampaign, base_, {});
  const BenchConfig e =
      build_bench_config(run_tree(base_, c, find_run(c, "e_hover_experiment"), {}));
  EXPECT_EQ(e.attitude.rate_hz, 50.0);
  EXPECT_EQ(e.feedback, FeedbackMode::kEstimator);
  EXPECT_EQ(e.attitude.mode, controller::ControlMode::kLqrRobust);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(e.attitude.lqr[i].pi, 1000.0);
    EXPECT_EQ(e.attitude.f_l_rad_s[i], 5.0);
    EXPECT_EQ(e.attitude.f_s_rad_s[i], 1.0);
    EXPECT_EQ(e.disturbance.sine_amplitude_rad_s2[i], 0.0);
    EXPECT_EQ(e.reference[i].amplitude_deg, 0.0);
  }
  EXPECT_EQ(e.attitude.lqr[0].q_diag, Eigen::Vector3d(800, 1, 0.0031));
  EXPECT_EQ(e.attitude.lqr[1].q_diag, Eigen::Vector3d(800, 1, 0.0031));
  EXPECT_EQ(e.attitude.lqr[2].q_diag, Eigen::Vector3d(800, 1, 20));
  EXPECT_EQ(e.duration_s, 20.0);
  EXPECT_EQ(e.settle_time_s, 5.0);
}

TEST_F(CampaignTest, OtherPaperRuns) {
  const Campaign c = load_campaign(kPaperCampaign, base_, {});
  const BenchConfig a = build_bench_config(run_tree(base_, c, find_run(c, "a_nominal_lqr"), {}));
  EXPECT_EQ(a.attitude.mode, controller::ControlMode::kLqr);
  EXPECT_EQ(a.disturbance.sine_amplitude_rad_s2, Eigen::Vector3d::Zero());
  EXPECT_EQ(a.perturbation.effectiveness_delta, Eigen::Vector3d::Zero());
  EXPECT_EQ(a.feedback, FeedbackMode::kTrueState);
  EXPECT_EQ(a.attitude.rate_hz, 1000.0);

  const BenchConfig b =
      build_bench_config(run_tree(base_, c, find_run(c, "b_lqr_delta_minus"), {}));
  EXPECT_EQ(b.attitude.mode, controller::ControlMode::kLqr);
  EXPECT_EQ(b.perturbation.effectiveness_delta, Eigen::Vector3d(-0.8, -0.8, -0.8));
  EXPECT_EQ(b.disturbance.sine_amplitude_rad_s2, Eigen::Vector3d(2, 10, 20));

  const BenchConfig cp =
      build_bench_config(run_tree(base_, c, find_run(c, "c_rc_moderate_delta_plus"), {}));
  EXPECT_EQ(cp.attitude.mode, controller::ControlMode::kLqrRobust);
  EXPECT_EQ(cp.attitude.f_l_rad_s, Eigen::Vector3d(50, 50, 50));
  EXPECT_EQ(cp.attitude.f_s_rad_s, Eigen::Vector3d(10, 10, 10));
  EXPECT_EQ(cp.perturbation.effectiveness_delta, Eigen::Vector3d(0.8, 0.8, 0.8));

  const BenchConfig d =
      build_bench_config(run_tree(base_, c, find_run(c, "d_rc_large_delta_plus"), {}));
  EXPECT_EQ(d.attitude.f_l_rad_s, Eigen::Vector3d(1000, 1000, 1000));
  EXPECT_EQ(d.attitude.f_s_rad_s, Eigen::Vector3d(200, 200, 200));
}

TEST_F(CampaignTest, PrecedenceBaseDefaultsRunSetThenCommandLine) {
  path_ = write("prec.yaml",
                "campaign: prec\n"
                "defaults:\n"
                "  controller.rate_hz: 500\n"
                "  bench.duration_s: 12\n"
                "  bench.seed: 3\n"
                "runs:\n"
                "  - name: with_set\n"
                "    set:\n"
                "      controller.rate_hz: 250\n"
                "      bench.seed: 4\n"
                "  - name: without_set\n");
  const std::vector<std::string> cli = {"bench.seed=9"};
  const Campaign c = load_campaign(path_, base_, cli);
  ASSERT_EQ(c.runs.size(), 2u);
  EXPECT_TRUE(c.runs[1].set.IsMap());
  EXPECT_EQ(c.runs[1].set.size(), 0u);

  const ConfigTree with_set = run_tree(base_, c, c.runs[0], {});
  const BenchConfig ws = build_bench_config(with_set);
  EXPECT_EQ(ws.attitude.rate_hz, 250.0);  // run set over defaults
  EXPECT_EQ(ws.duration_s, 12.0);         // defaults over base
  EXPECT_EQ(ws.settle_time_s, 5.0);       // base
  EXPECT_EQ(ws.seed, 4u);
  EXPECT_EQ(with_set.find("controller.rate_hz")->source.describe(), path_ + ":9");
  EXPECT_EQ(with_set.find("bench.duration_s")->source.describe(), path_ + ":4");
  EXPECT_EQ(with_set.find("bench.settle_time_s")->source.describe(),
            kConfigDir + "/bench.yaml:" +
                std::to_string(line_starting_with(kConfigDir + "/bench.yaml", "  settle_time_s:")));

  const BenchConfig wo = build_bench_config(run_tree(base_, c, c.runs[1], {}));
  EXPECT_EQ(wo.attitude.rate_hz, 500.0);
  EXPECT_EQ(wo.duration_s, 12.0);
  EXPECT_EQ(wo.seed, 3u);

  const ConfigTree with_cli = run_tree(base_, c, c.runs[0], cli);
  EXPECT_EQ(build_bench_config(with_cli).seed, 9u);  // --set over everything
  EXPECT_EQ(build_bench_config(run_tree(base_, c, c.runs[1], cli)).seed, 9u);
  EXPECT_EQ(with_cli.find("bench.seed")->source.describe(), "--set bench.seed=9");
}

TEST_F(CampaignTest, RunTreeLeavesTheBaseTreeAlone) {
  const ConfigTree before = base_;
  const Campaign c = load_campaign(kPaperCampaign, base_, {"bench.seed=5"});
  for (const CampaignRun& run : c.runs) (void)run_tree(base_, c, run, {"bench.seed=5"});
  ASSERT_EQ(base_.entries().size(), before.entries().size());
  EXPECT_EQ(base_.find("controller.rate_hz")->value.as<double>(), 1000.0);
  EXPECT_EQ(base_.find("controller.mode")->value.Scalar(), "lqr_rc");
  EXPECT_EQ(base_.find("controller.feedback")->value.Scalar(), "estimator");
  EXPECT_EQ(base_.find("bench.seed")->value.as<int>(), 1);
  EXPECT_EQ(base_.find("controller.lqr.yaw.q_diag")->value[0].as<double>(), 100.0);
  EXPECT_EQ(base_.find("controller.rate_hz")->source.describe(),
            kConfigDir + "/controller.yaml:" +
                std::to_string(line_starting_with(kConfigDir + "/controller.yaml", "  rate_hz:")));
  // And the runs do not leak into each other: run a after run e still has 1 kHz.
  const BenchConfig a = build_bench_config(run_tree(base_, c, find_run(c, "a_nominal_lqr"), {}));
  EXPECT_EQ(a.attitude.rate_hz, 1000.0);
  EXPECT_EQ(a.attitude.lqr[2].pi, 1.0);
}

TEST_F(CampaignTest, UnknownTopLevelField) {
  const std::string message = load_error(
      "campaign: x\n"
      "description: test\n"
      "runz:\n"
      "  - name: a\n");
  EXPECT_TRUE(contains(message, path_ + ":3: runz: unknown field")) << message;
}

TEST_F(CampaignTest, UnknownRunField) {
  const std::string message = load_error(
      "campaign: x\n"
      "runs:\n"
      "  - name: a\n"
      "    sett:\n"
      "      controller.rate_hz: 500\n");
  EXPECT_TRUE(contains(message, path_ + ":4: run field sett: unknown field")) << message;
}

TEST_F(CampaignTest, DuplicateRunName) {
  const std::string message = load_error(
      "campaign: x\n"
      "runs:\n"
      "  - name: a\n"
      "  - name: b\n"
      "  - name: a\n");
  EXPECT_TRUE(contains(message, path_ + ":5: name: run 'a' appears twice")) << message;
}

TEST_F(CampaignTest, BadRunNames) {
  EXPECT_TRUE(contains(load_error("campaign: x\nruns:\n  - name: ok\n  - name: A B\n"),
                       path_ + ":4: name: 'A B'"));
  EXPECT_TRUE(contains(load_error("campaign: x\nruns:\n  - name: ../up\n"), path_ + ":3: name:"));
  EXPECT_TRUE(
      contains(load_error("campaign: x\nruns:\n  - description: no name\n"), path_ + ":3: name:"));
  EXPECT_TRUE(contains(load_error("campaign: x\nruns:\n  - name: [a]\n"), path_ + ":3: name:"));
}

TEST_F(CampaignTest, BadCampaignName) {
  EXPECT_TRUE(
      contains(load_error("campaign: Paper X\nruns:\n  - name: a\n"), path_ + ":1: campaign:"));
  EXPECT_TRUE(contains(load_error("runs:\n  - name: a\n"), path_ + ":1: campaign:"));
}

// Regression: the empty-runs error used to name no line.
TEST_F(CampaignTest, EmptyRunsListNamesItsLine) {
  const std::string message = load_error("campaign: x\nruns: []\n");
  EXPECT_TRUE(contains(message, path_ + ":2: runs:")) << message;
}

// Regression: a bad campaign name used to be reported on line 1 wherever it was.
TEST_F(CampaignTest, BadCampaignNameNamesItsLine) {
  const std::string message = load_error(
      "# header\n"
      "# comment\n"
      "campaign: Paper X\n"
      "runs:\n"
      "  - name: a\n");
  EXPECT_TRUE(contains(message, path_ + ":3: campaign:")) << message;
}

TEST_F(CampaignTest, RunsMustBeANonEmptyList) {
  EXPECT_TRUE(contains(load_error("campaign: x\nruns: []\n"), path_));
  EXPECT_TRUE(contains(load_error("campaign: x\nruns: []\n"), "runs: expected a non-empty list"));
  EXPECT_TRUE(contains(load_error("campaign: x\nruns:\n"), path_ + ":2: runs:"));
  EXPECT_TRUE(contains(load_error("campaign: x\n"), path_ + ": runs:"));
  EXPECT_TRUE(contains(load_error("campaign: x\nruns: {name: a}\n"), path_ + ":2: runs:"));
  EXPECT_TRUE(contains(load_error("campaign: x\nruns:\n  - just_text\n"), path_ + ":3: runs:"));
}

TEST_F(CampaignTest, SetAndDefaultsMustBeMaps) {
  EXPECT_TRUE(contains(load_error("campaign: x\nruns:\n  - name: a\n    set: [1, 2]\n"),
                       path_ + ":4: set:"));
  EXPECT_TRUE(contains(load_error("campaign: x\ndefaults: 5\nruns:\n  - name: a\n"),
                       path_ + ":2: defaults:"));
}

TEST_F(CampaignTest, BadKeyInsideARunsSetNamesFileLineAndRun) {
  const std::string message = load_error(
      "campaign: x\n"
      "runs:\n"
      "  - name: first\n"
      "    set:\n"
      "      controller.rate_hz: 500\n"
      "  - name: second\n"
      "    set:\n"
      "      controller.mode: lqr\n"
      "      controller.rate_hx: 500\n");
  EXPECT_TRUE(contains(message, path_ + ":9: controller.rate_hx: unknown key")) << message;
  EXPECT_TRUE(contains(message, "did you mean controller.rate_hz?")) << message;
  EXPECT_TRUE(contains(message, "(in run 'second')")) << message;
}

TEST_F(CampaignTest, BadKeyInsideANestedSetBlock) {
  const std::string message = load_error(
      "campaign: x\n"
      "runs:\n"
      "  - name: nested\n"
      "    set:\n"
      "      controller.lqr:\n"
      "        pitch: {q_diag: [1, 2, 3], py: 4}\n");
  EXPECT_TRUE(contains(message, path_ + ":6: controller.lqr.pitch.py: unknown key")) << message;
  EXPECT_TRUE(contains(message, "(in run 'nested')")) << message;
}

TEST_F(CampaignTest, BadValueInsideARunsSet) {
  const std::string message = load_error(
      "campaign: x\n"
      "runs:\n"
      "  - name: r1\n"
      "    set:\n"
      "      controller.mode: lqr\n"
      "      controller.rate_hz: abc\n");
  EXPECT_TRUE(contains(message, path_ + ":6: controller.rate_hz: expected a number")) << message;
  EXPECT_TRUE(contains(message, "(in run 'r1')")) << message;

  const std::string range = load_error(
      "campaign: x\n"
      "runs:\n"
      "  - name: r2\n"
      "    set:\n"
      "      perturbation.effectiveness_delta: {pitch: 0.8, roll: 1.2}\n");
  EXPECT_TRUE(contains(range, path_ + ":5: perturbation.effectiveness_delta.roll: must be in"))
      << range;
  EXPECT_TRUE(contains(range, "(in run 'r2')")) << range;
}

TEST_F(CampaignTest, BadValueInDefaultsNamesTheFirstRun) {
  const std::string message = load_error(
      "campaign: x\n"
      "defaults:\n"
      "  bench.settle_time_s: 30\n"
      "runs:\n"
      "  - name: r1\n");
  EXPECT_TRUE(contains(message, path_ + ":3: bench.settle_time_s: must be shorter")) << message;
  EXPECT_TRUE(contains(message, "(in run 'r1')")) << message;
}

TEST_F(CampaignTest, BadCommandLineAssignmentIsReportedAtLoad) {
  const std::string message =
      load_error("campaign: x\nruns:\n  - name: r1\n", {"controller.rate_hz=abc"});
  EXPECT_TRUE(contains(message, "--set controller.rate_hz=abc: controller.rate_hz:")) << message;
  EXPECT_TRUE(contains(message, "(in run 'r1')")) << message;
}

TEST_F(CampaignTest, MissingFileAndSyntaxError) {
  const std::string missing = (dir_ / "nope.yaml").string();
  try {
    (void)load_campaign(missing, base_, {});
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), missing)) << e.what();
  }
  const std::string message = load_error(
      "campaign: x\n"
      "runs:\n"
      "  - name: a\n"
      "    set: {controller.rate_hz: 500\n");
  EXPECT_EQ(message.rfind(path_ + ":", 0), 0u) << message;
  EXPECT_TRUE(contains(message, "YAML syntax error")) << message;
}

}  // namespace
}  // namespace hilbench::server
