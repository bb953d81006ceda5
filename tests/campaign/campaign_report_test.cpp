// markdown_report / html_report (campaign_report.hpp): the totals and one verdict row per run,
// failed checks before passed ones, notes, links to exactly the PNG files that exist in a run's
// folder, HTML-escaped text; the write functions replace the file whole.
#include "hilbench/server/campaign/campaign_report.hpp"

#include <gtest/gtest.h>

#include <string>

#include "campaign/campaign_test_support.hpp"

namespace hilbench::server::campaign {
namespace {

using namespace hilbench::server::campaign::testing;

class CampaignReportTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    fs::create_directories(dir_ / "sweep_0");
    for (const char* name : {"error.png", "attitude.png", "telemetry.csv", "attitude.png.txt"}) {
      write_file((dir_ / "sweep_0" / name).string(), "x");
    }
    fs::create_directories(dir_ / "sweep_0" / "dir.png");  // a folder, not a plot
    fs::create_directories(dir_ / "hover");                // no plots at all
    options_.out_dir = dir_.string();
  }
  ReportOptions options_;
};

TEST_F(CampaignReportTest, ListsOnlyPngFilesThatExistSorted) {
  const CampaignResult c = sample_campaign();
  EXPECT_EQ(run_plots(options_, c.runs[0]),
            (std::vector<std::string>{"sweep_0/attitude.png", "sweep_0/error.png"}));
  EXPECT_TRUE(run_plots(options_, c.runs[1]).empty());
  EXPECT_TRUE(run_plots(options_, c.runs[2]).empty());  // folder missing
  RunResult no_folder = c.runs[0];
  no_folder.run_folder.clear();
  EXPECT_TRUE(run_plots(options_, no_folder).empty());
}

TEST_F(CampaignReportTest, MarkdownHasTotalsVerdictsChecksNotesAndPlots) {
  const CampaignResult c = sample_campaign();
  const std::string md = markdown_report(c, options_);
  EXPECT_TRUE(contains(md, "# Campaign gain\\_sweep")) << md;
  EXPECT_TRUE(contains(md, std::string(64, 'a')));
  EXPECT_TRUE(contains(md, "config/campaigns/gain\\_sweep.yaml"));
  EXPECT_TRUE(contains(md, "3 runs: 1 passed, 1 failed, 1 error")) << md;
  EXPECT_TRUE(
      contains(md, "| sweep/0 | b1 | lockstep | gain.pitch=1.5, wind\\_mps=3 | 2/2 | PASSED |"))
      << md;
  EXPECT_TRUE(contains(md, "| hover | b2 | realtime | - | 0/2 | FAILED |")) << md;
  EXPECT_TRUE(contains(md, "| lost | b1 | realtime | - | 0/0 | ERROR |")) << md;
  EXPECT_TRUE(contains(md, "telemetry lost for 2 s"));
  EXPECT_TRUE(contains(md, "re-queued: bench b1 disappeared at 3.2 s"));
  EXPECT_TRUE(contains(md, "failsafe \"battery\" at 3.2 s \\<&'\\>")) << md;
  EXPECT_TRUE(contains(md, "| takeoff | 0 - 5 | max\\_abs\\_error\\_deg.pitch | 0.042 |")) << md;
  EXPECT_TRUE(contains(md, "(sweep_0/attitude.png)"));
  EXPECT_TRUE(contains(md, "(sweep_0/error.png)"));
  EXPECT_EQ(occurrences(md, ".png)"), 4u) << md;  // two plots, image and link each
  EXPECT_FALSE(contains(md, "dir.png"));
  EXPECT_FALSE(contains(md, "hover/"));
}

TEST_F(CampaignReportTest, FailedChecksComeFirst) {
  CampaignResult c = sample_campaign();
  c.runs[0].checks[1].passed = false;
  c.runs[0].checks[1].message = "overshoot too large";
  c.runs[0].status = RunStatus::kFailed;
  for (const std::string& report : {markdown_report(c, options_), html_report(c, options_)}) {
    const auto section = report.find("Run sweep/0");
    ASSERT_NE(section, std::string::npos);
    const auto failed = report.find("overshoot too large", section);
    const auto passed = report.find("0.042 deg", section);
    ASSERT_NE(failed, std::string::npos);
    ASSERT_NE(passed, std::string::npos);
    EXPECT_LT(failed, passed);
  }
}

TEST_F(CampaignReportTest, HtmlEscapesTextAndLinksPlots) {
  CampaignResult c = sample_campaign();
  c.runs[2].error = "<script>alert('x')</script>";
  c.runs[0].notes = {"a & b"};
  const std::string html = html_report(c, options_);
  EXPECT_FALSE(contains(html, "<script>"));
  EXPECT_TRUE(contains(html, "&lt;script&gt;alert(&apos;x&apos;)&lt;/script&gt;"));
  EXPECT_TRUE(contains(html, "a &amp; b"));
  EXPECT_TRUE(contains(html,
                       "sweep/0</a></td><td>b1</td><td>lockstep</td>"
                       "<td>gain.pitch=1.5, wind_mps=3</td><td>2/2</td>"
                       "<td class=\"passed\">PASSED</td>"))
      << html;
  EXPECT_TRUE(contains(html, "<td>0/2</td><td class=\"failed\">FAILED</td>"));
  EXPECT_TRUE(contains(html, "<td>0/0</td><td class=\"error\">ERROR</td>"));
  EXPECT_TRUE(contains(html, "<img src=\"sweep_0/attitude.png\""));
  EXPECT_TRUE(contains(html, "<img src=\"sweep_0/error.png\""));
  EXPECT_EQ(occurrences(html, "<img "), 2u);
  EXPECT_TRUE(contains(html, "3 runs: 1 passed, 1 failed, 1 error"));
}

TEST_F(CampaignReportTest, InterruptedRunIsReportedSo) {
  CampaignResult c = sample_campaign();
  c.runs[1].status = RunStatus::kRunning;
  const std::string md = markdown_report(c, options_);
  EXPECT_TRUE(contains(md, "| hover | b2 | realtime | - | 0/2 | INTERRUPTED |")) << md;
  EXPECT_TRUE(contains(md, "1 interrupted"));
}

TEST_F(CampaignReportTest, WritesBothFilesWhole) {
  const CampaignResult c = sample_campaign();
  const std::string md = path("report.md");
  const std::string html = path("report.html");
  write_markdown_report(md, c, options_);
  write_html_report(html, c, options_);
  EXPECT_EQ(read_file(md), markdown_report(c, options_));
  EXPECT_EQ(read_file(html), html_report(c, options_));
  EXPECT_FALSE(fs::exists(md + ".tmp"));
  EXPECT_FALSE(fs::exists(html + ".tmp"));
}

}  // namespace
}  // namespace hilbench::server::campaign
