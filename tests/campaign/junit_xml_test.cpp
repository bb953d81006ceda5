// junit_xml (junit_xml.hpp): the document is well-formed (read back by a minimal XML reader),
// has one testsuite per run and one testcase per check, failures and errors where the runs
// had them, and escapes text so that markup and control characters in a message cannot break
// it; write_junit_xml replaces the file whole.
#include "hilbench/server/campaign/junit_xml.hpp"

#include <gtest/gtest.h>

#include <string>

#include "campaign/campaign_test_support.hpp"

namespace hilbench::server::campaign {
namespace {

using namespace hilbench::server::campaign::testing;

CampaignResult with_interrupted_and_pending() {
  CampaignResult c = sample_campaign();
  RunResult running;
  running.run_id = "monte_carlo/3";
  running.status = RunStatus::kRunning;
  RunResult pending;
  pending.run_id = "monte_carlo/4";
  pending.status = RunStatus::kPending;
  c.runs.push_back(running);
  c.runs.push_back(pending);
  return c;
}

TEST(JunitXml, OneSuitePerRunOneCasePerCheck) {
  const CampaignResult c = with_interrupted_and_pending();
  const std::string xml = junit_xml(c);
  const XmlElement root = XmlReader(xml).document();
  EXPECT_EQ(root.name, "testsuites");
  EXPECT_EQ(root.attributes.at("name"), "gain_sweep");
  // 2 + 2 checks, the error run, the interrupted run, the pending run.
  EXPECT_EQ(root.attributes.at("tests"), "7");
  EXPECT_EQ(root.attributes.at("failures"), "2");
  EXPECT_EQ(root.attributes.at("errors"), "2");
  EXPECT_EQ(root.attributes.at("skipped"), "1");
  EXPECT_EQ(occurrences(xml, "<testcase"), 7u);
  EXPECT_EQ(occurrences(xml, "<failure"), 2u);
  EXPECT_EQ(occurrences(xml, "<error"), 2u);

  const auto suites = root.all("testsuite");
  ASSERT_EQ(suites.size(), 5u);
  const XmlElement& sweep = *suites[0];
  EXPECT_EQ(sweep.attributes.at("name"), "sweep/0");
  EXPECT_EQ(sweep.attributes.at("tests"), "2");
  EXPECT_EQ(sweep.attributes.at("failures"), "0");
  EXPECT_EQ(sweep.attributes.at("time"), "31.500");
  std::map<std::string, std::string> properties;
  for (const XmlElement* p : sweep.all("property")) {
    properties[p->attributes.at("name")] = p->attributes.at("value");
  }
  EXPECT_EQ(properties.at("bench"), "b1");
  EXPECT_EQ(properties.at("mode"), "lockstep");
  EXPECT_EQ(properties.at("seed"), "18446744073709551615");
  EXPECT_EQ(properties.at("parameter.gain.pitch"), "1.5");
  EXPECT_EQ(properties.at("parameter.wind_mps"), "3");
  const auto cases = sweep.all("testcase");
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0]->attributes.at("classname"), "gain_sweep.sweep/0");
  EXPECT_EQ(cases[0]->attributes.at("name"), "takeoff.max_abs_error_deg.pitch");
  EXPECT_TRUE(cases[0]->children.empty());

  const XmlElement& hover = *suites[1];
  EXPECT_EQ(hover.attributes.at("time"), "0.000");  // NaN duration
  const auto failures = hover.all("failure");
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_EQ(failures[0]->attributes.at("message"), "0.5 deg > 0.1 deg");
  EXPECT_TRUE(contains(failures[0]->text, "0.5 <= 0.1")) << failures[0]->text;

  const auto lost = suites[2]->all("error");
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0]->attributes.at("message"), "telemetry lost for 2 s");
  EXPECT_EQ(suites[2]->all("testcase")[0]->attributes.at("name"), "run");
  const auto interrupted = suites[3]->all("error");
  ASSERT_EQ(interrupted.size(), 1u);
  EXPECT_TRUE(contains(interrupted[0]->attributes.at("message"), "interrupted"));
  EXPECT_EQ(suites[4]->all("skipped").size(), 1u);
}

TEST(JunitXml, EscapesMarkupAndControlCharacters) {
  CampaignResult c = sample_campaign();
  c.campaign = "a&b";
  c.runs[1].checks[0].message = "x <&\"'> y\x01z\ttab\nline\r";
  c.runs[1].parameters = {{"k<", "v\"&"}};
  c.runs[2].error = std::string("bad\x1b[0m byte \xff end");
  const std::string xml = junit_xml(c);
  for (const char ch : xml) {
    const auto u = static_cast<unsigned char>(ch);
    EXPECT_TRUE(u >= 0x20 || ch == '\n') << "raw control character " << int(u);
  }
  EXPECT_TRUE(contains(xml, "x &lt;&amp;&quot;&apos;&gt; y")) << xml;
  const XmlElement root = XmlReader(xml).document();
  EXPECT_EQ(root.attributes.at("name"), "a&b");
  const std::string replacement = "\xEF\xBF\xBD";
  const auto failures = root.all("failure");
  ASSERT_FALSE(failures.empty());
  EXPECT_EQ(failures[0]->attributes.at("message"),
            "x <&\"'> y" + replacement + "z\ttab\nline" + replacement);
  EXPECT_EQ(root.all("error")[0]->attributes.at("message"),
            "bad" + replacement + "[0m byte " + replacement + " end");
  bool found = false;
  for (const XmlElement* p : root.all("property")) {
    if (p->attributes.at("name") == "parameter.k<") {
      found = true;
      EXPECT_EQ(p->attributes.at("value"), "v\"&");
    }
  }
  EXPECT_TRUE(found);
}

using JunitXmlFileTest = TempDirTest;

TEST_F(JunitXmlFileTest, WritesTheWholeFileAndNoTemporary) {
  const std::string path = this->path("junit.xml");
  write_file(path, "old contents");
  const CampaignResult c = sample_campaign();
  write_junit_xml(path, c);
  EXPECT_EQ(read_file(path), junit_xml(c));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const std::string error =
      error_of([&] { write_junit_xml(this->path("no/such/dir/junit.xml"), c); });
  EXPECT_TRUE(contains(error, "no/such/dir/junit.xml")) << error;
}

}  // namespace
}  // namespace hilbench::server::campaign
