// The paper's claims, checked on the summary.json of the lockstep paper campaign
// (`hilbench sim --campaign config/campaigns/paper.yaml`, run by the CTest fixture
// paper.campaign into <build>/paper_campaign).
//
//   (d) vs (b): with f_l = 1000, f_s = 200 at 1 kHz the max |e1| after settling is at least 5x
//               smaller than with LQR alone, on every axis, for delta = +0.8 and -0.8;
//   (e):        in the hover experiment |e1| < 0.1 deg on all three axes after settling.
//
// A check that fails prints a line starting "CLAIM NOT MET" with the measured figures. Where the
// analysis (claim_analysis_test.cpp, docs/paper-reproduction.md) shows a claim to be unreachable,
// CTest expects that line instead of success (tests/CMakeLists.txt), so the check itself is never
// weakened and turns red the day the claim is met.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace {

const nlohmann::json& summary() {
  static const nlohmann::json parsed = [] {
    const char* env = std::getenv("HILBENCH_PAPER_SUMMARY");
    const std::string path =
        env != nullptr ? env : HILBENCH_BINARY_DIR "/paper_campaign/summary.json";
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": missing; run the paper.campaign CTest fixture");
    return nlohmann::json::parse(in);
  }();
  return parsed;
}

const nlohmann::json& run(const std::string& name) {
  for (const auto& r : summary().at("runs")) {
    if (r.at("name") == name) return r;
  }
  throw std::runtime_error("summary.json has no run " + name);
}

double max_error_deg(const std::string& run_name, const std::string& axis) {
  return run(run_name).at("axes").at(axis).at("max_abs_error_deg").get<double>();
}

struct ClaimCase {
  std::string axis;
  std::string sign;  // "plus" | "minus"
};

void PrintTo(const ClaimCase& c, std::ostream* os) { *os << c.axis << "_" << c.sign; }

class CompensatorVersusLqr : public ::testing::TestWithParam<ClaimCase> {};

TEST_P(CompensatorVersusLqr, MaxErrorAtLeastFiveTimesSmaller) {
  const ClaimCase c = GetParam();
  const double lqr = max_error_deg("b_lqr_delta_" + c.sign, c.axis);
  const double robust = max_error_deg("d_rc_large_delta_" + c.sign, c.axis);
  ASSERT_FALSE(run("d_rc_large_delta_" + c.sign).at("diverged").get<bool>() && robust == 0.0);
  const double ratio = lqr / robust;
  std::printf("d vs b, %s, delta %s0.8: LQR %.4f deg, LQR+RC %.4f deg, ratio %.2f\n",
              c.axis.c_str(), c.sign == "plus" ? "+" : "-", lqr, robust, ratio);
  if (ratio < 5.0) {
    std::printf("CLAIM NOT MET: d vs b %s delta %s0.8: ratio %.2f < 5\n", c.axis.c_str(),
                c.sign == "plus" ? "+" : "-", ratio);
    ADD_FAILURE() << "ratio " << ratio << " < 5";
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, CompensatorVersusLqr,
                         ::testing::Values(ClaimCase{"pitch", "plus"}, ClaimCase{"roll", "plus"},
                                           ClaimCase{"yaw", "plus"}, ClaimCase{"pitch", "minus"},
                                           ClaimCase{"roll", "minus"}, ClaimCase{"yaw", "minus"}),
                         [](const auto& info) { return info.param.axis + "_" + info.param.sign; });

// The claims analysed as unreachable must stay where the analysis puts them, so that a regression
// there fails (the "CLAIM NOT MET" tests above only prove the check ran):
// - roll, delta -0.8: the linear model allows 3.49x at 10 rad/s; the simulation measured 4.5x;
// - yaw, delta -0.8: authority-bound, so the mixer saturates nearly all the time.
TEST(UnreachableClaims, StayWhereTheAnalysisPutsThem) {
  const double roll_ratio =
      max_error_deg("b_lqr_delta_minus", "roll") / max_error_deg("d_rc_large_delta_minus", "roll");
  EXPECT_GE(roll_ratio, 3.0);
  EXPECT_LT(roll_ratio, 5.0);
  EXPECT_GT(run("d_rc_large_delta_minus").at("saturation_fraction").get<double>(), 0.9);
  EXPECT_GT(run("b_lqr_delta_minus").at("axes").at("yaw").at("max_abs_error_deg").get<double>(),
            10.0);
}

// What the paper could measure in its experiment: the attitude error seen by the onboard
// estimator (the controller's e1).
TEST(HoverExperiment, EstimatedErrorBelowATenthOfADegree) {
  const auto& axes = run("e_hover_experiment").at("axes");
  for (const char* axis : {"pitch", "roll", "yaw"}) {
    const double e = axes.at(axis).at("max_abs_estimated_error_deg").get<double>();
    std::printf("hover, %s: max |e1| seen by the estimator %.4f deg\n", axis, e);
    if (e >= 0.1) {
      std::printf("CLAIM NOT MET: hover estimated %s %.4f deg >= 0.1\n", axis, e);
      ADD_FAILURE() << axis;
    }
  }
}

// What only a simulator can measure: the true attitude error.
TEST(HoverExperiment, TrueErrorBelowATenthOfADegree) {
  const auto& axes = run("e_hover_experiment").at("axes");
  bool met = true;
  for (const char* axis : {"pitch", "roll", "yaw"}) {
    const double e = axes.at(axis).at("max_abs_error_deg").get<double>();
    std::printf("hover, %s: true max |e1| %.4f deg\n", axis, e);
    met = met && e < 0.1;
  }
  if (!met) {
    std::printf("CLAIM NOT MET: hover true attitude error >= 0.1 deg on some axis\n");
    ADD_FAILURE();
  }
}

// Not a paper claim: a guard on what the estimator-in-the-loop bench achieves, so that a
// regression in the estimator or the sensor models shows (seed 1 measured 0.064 / 0.064 / 0.182
// deg with drag aiding and the period-mean rate; seeds 2, 3 worst axis 0.180, 0.186).
TEST(HoverExperiment, TrueErrorStaysBelowHalfADegree) {
  const auto& axes = run("e_hover_experiment").at("axes");
  for (const char* axis : {"pitch", "roll", "yaw"}) {
    EXPECT_LT(axes.at(axis).at("max_abs_error_deg").get<double>(), 0.5) << axis;
  }
}

}  // namespace
