#include "hilbench/server/campaign/junit_xml.hpp"

#include <cstdio>
#include <sstream>

#include "hilbench/server/campaign/atomic_file.hpp"
#include "hilbench/server/campaign/text_escape.hpp"

namespace hilbench::server::campaign {
namespace {

struct Counts {
  int tests = 0;
  int failures = 0;
  int errors = 0;
  int skipped = 0;
};

Counts count(const RunResult& run) {
  Counts c;
  for (const CheckVerdict& check : run.checks) {
    ++c.tests;
    if (!check.passed) ++c.failures;
  }
  if (run.status == RunStatus::kError || run.status == RunStatus::kRunning) {
    ++c.tests;
    ++c.errors;
  } else if (run.status == RunStatus::kPending) {
    ++c.tests;
    ++c.skipped;
  }
  return c;
}

/// Seconds with millisecond resolution, as JUnit readers expect; a NaN duration reads as 0.
std::string seconds(double s) {
  if (!(s >= 0.0)) s = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", s);
  return buffer;
}

std::string attribute(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + xml_escape(value) + "\"";
}

std::string counts_attributes(const Counts& c) {
  return attribute("tests", std::to_string(c.tests)) +
         attribute("failures", std::to_string(c.failures)) +
         attribute("errors", std::to_string(c.errors)) +
         attribute("skipped", std::to_string(c.skipped));
}

void property(std::ostringstream& out, const std::string& name, const std::string& value) {
  out << "      <property" << attribute("name", name) << attribute("value", value) << "/>\n";
}

std::string check_details(const CheckVerdict& check) {
  std::string text = check.metric;
  if (!check.comparison.empty()) {
    text += ": " + format_number(check.value) + " " + check.comparison + " " +
            format_number(check.limit);
  }
  return text;
}

void write_run(std::ostringstream& out, const std::string& campaign, const RunResult& run) {
  const Counts c = count(run);
  out << "  <testsuite" << attribute("name", run.run_id) << counts_attributes(c)
      << attribute("time", seconds(run.duration_wall_s)) << ">\n";
  out << "    <properties>\n";
  property(out, "bench", run.bench_id);
  property(out, "mode", run.mode);
  property(out, "seed", std::to_string(run.seed));
  property(out, "status", run_status_name(run.status));
  for (const auto& [key, value] : run.parameters) property(out, "parameter." + key, value);
  out << "    </properties>\n";
  const std::string classname = campaign + "." + run.run_id;
  for (const CheckVerdict& check : run.checks) {
    out << "    <testcase" << attribute("classname", classname)
        << attribute("name", check.step + "." + check.name);
    if (check.passed) {
      out << "/>\n";
      continue;
    }
    out << ">\n      <failure" << attribute("message", check.message) << ">"
        << xml_escape(check_details(check)) << "</failure>\n    </testcase>\n";
  }
  if (run.status == RunStatus::kError || run.status == RunStatus::kRunning) {
    const std::string message =
        run.status == RunStatus::kError
            ? run.error
            : "interrupted: the run was still marked running when the results were last written";
    out << "    <testcase" << attribute("classname", classname) << attribute("name", "run")
        << ">\n      <error" << attribute("message", message) << "/>\n    </testcase>\n";
  } else if (run.status == RunStatus::kPending) {
    out << "    <testcase" << attribute("classname", classname) << attribute("name", "run")
        << ">\n      <skipped" << attribute("message", "not run") << "/>\n    </testcase>\n";
  }
  out << "  </testsuite>\n";
}

}  // namespace

std::string junit_xml(const CampaignResult& result) {
  Counts total;
  double time_s = 0.0;
  for (const RunResult& run : result.runs) {
    const Counts c = count(run);
    total.tests += c.tests;
    total.failures += c.failures;
    total.errors += c.errors;
    total.skipped += c.skipped;
    if (run.duration_wall_s >= 0.0) time_s += run.duration_wall_s;
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites" << attribute("name", result.campaign) << counts_attributes(total)
      << attribute("time", seconds(time_s)) << ">\n";
  for (const RunResult& run : result.runs) write_run(out, result.campaign, run);
  out << "</testsuites>\n";
  return out.str();
}

void write_junit_xml(const std::string& path, const CampaignResult& result) {
  write_file_atomically(path, junit_xml(result));
}

}  // namespace hilbench::server::campaign
