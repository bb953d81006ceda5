// Sweeps expand into runs: grid order, seeded Monte Carlo draws reproducible and in range,
// seeds per run.
#include "hilbench/server/campaign/sweep.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hilbench::server::campaign {
namespace {

CampaignSpec campaign_with(const SweepSpec& sweep, std::optional<std::uint64_t> seed = {}) {
  CampaignSpec c;
  c.name = "demo";
  RunSpec r;
  r.name = "swept";
  r.seed = seed;
  r.sweep = sweep;
  c.runs.push_back(r);
  return c;
}

TEST(Sweep, GridIsTheProductWithTheLastParameterFastest) {
  SweepSpec s;
  s.kind = SweepSpec::Kind::kGrid;
  s.parameters = {{"a", {1, 2}, 0, 0}, {"b", {10, 20, 30}, 0, 0}};
  const CampaignSpec c = campaign_with(s, 100);
  const std::vector<RunPlan> plans = expand_runs(c);
  ASSERT_EQ(plans.size(), 6u);
  const char* expected[][2] = {{"1", "10"}, {"1", "20"}, {"1", "30"},
                               {"2", "10"}, {"2", "20"}, {"2", "30"}};
  for (std::size_t i = 0; i < plans.size(); ++i) {
    EXPECT_EQ(plans[i].run_id, "swept/" + std::to_string(i));
    EXPECT_EQ(plans[i].sweep_index, static_cast<int>(i));
    EXPECT_EQ(plans[i].parameters.at("a"), expected[i][0]);
    EXPECT_EQ(plans[i].parameters.at("b"), expected[i][1]);
    EXPECT_EQ(plans[i].assignments[0], std::string("a=") + expected[i][0]);
    EXPECT_EQ(plans[i].seed, 100u + i);
  }
}

TEST(Sweep, MonteCarloDrawsAreReproducibleAndInRange) {
  SweepSpec s;
  s.kind = SweepSpec::Kind::kMonteCarlo;
  s.samples = 200;
  s.seed = 42;
  s.parameters = {{"x", {}, -0.8, 0.8}, {"y", {}, 5, 6}};
  const CampaignSpec c = campaign_with(s);
  const std::vector<RunPlan> a = expand_runs(c), b = expand_runs(c);
  ASSERT_EQ(a.size(), 200u);
  double low = 1, high = -1;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].assignments, b[i].assignments);
    const double x = std::stod(a[i].parameters.at("x")), y = std::stod(a[i].parameters.at("y"));
    EXPECT_GE(x, -0.8);
    EXPECT_LT(x, 0.8);
    EXPECT_GE(y, 5.0);
    EXPECT_LT(y, 6.0);
    low = std::min(low, x);
    high = std::max(high, x);
  }
  EXPECT_LT(low, -0.7);  // 200 uniform draws cover the range
  EXPECT_GT(high, 0.7);
  // The documented rule: x_0 = low + (high - low) (first output >> 11) 2^-53 of mt19937_64(seed).
  std::mt19937_64 g(42);
  const double u = static_cast<double>(g() >> 11) * 0x1.0p-53;
  EXPECT_DOUBLE_EQ(std::stod(a[0].parameters.at("x")), -0.8 + 1.6 * u);
  s.seed = 43;
  EXPECT_NE(expand_runs(campaign_with(s))[0].parameters.at("x"), a[0].parameters.at("x"));
}

TEST(Sweep, SeedsComeFromTheNamesWithoutASeed) {
  const CampaignSpec c = campaign_with(SweepSpec{});
  const std::vector<RunPlan> plans = expand_runs(c);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].run_id, "swept");
  EXPECT_EQ(plans[0].sweep_index, -1);
  EXPECT_EQ(plans[0].seed, fnv1a64("demo/swept") >> 11);
  EXPECT_LT(plans[0].seed, 1ULL << 53);
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);   // FNV-1a offset basis
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);  // published FNV-1a-64 test vector
}

TEST(Sweep, SizeSaturatesBeyondTheLimit) {
  SweepSpec s;
  s.kind = SweepSpec::Kind::kGrid;
  s.parameters = {{"a", std::vector<double>(200, 0.0), 0, 0},
                  {"b", std::vector<double>(200, 0.0), 0, 0}};
  EXPECT_EQ(sweep_size(s), kMaxSweepRuns + 1);
}

}  // namespace
}  // namespace hilbench::server::campaign
