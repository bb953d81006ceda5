#include "hilbench/server/campaign/campaign_report.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "hilbench/server/campaign/atomic_file.hpp"
#include "hilbench/server/campaign/text_escape.hpp"

namespace hilbench::server::campaign {
namespace {

namespace fs = std::filesystem;

struct Totals {
  int runs = 0;
  int passed = 0;
  int failed = 0;
  int error = 0;
  int interrupted = 0;
  int pending = 0;
};

Totals totals_of(const CampaignResult& result) {
  Totals t;
  for (const RunResult& run : result.runs) {
    ++t.runs;
    switch (run.status) {
      case RunStatus::kPassed:
        ++t.passed;
        break;
      case RunStatus::kFailed:
        ++t.failed;
        break;
      case RunStatus::kError:
        ++t.error;
        break;
      case RunStatus::kRunning:
        ++t.interrupted;
        break;
      case RunStatus::kPending:
        ++t.pending;
        break;
    }
  }
  return t;
}

std::string totals_text(const Totals& t) {
  std::string text = std::to_string(t.runs) + " runs: " + std::to_string(t.passed) + " passed, " +
                     std::to_string(t.failed) + " failed, " + std::to_string(t.error) + " error";
  if (t.interrupted > 0) text += ", " + std::to_string(t.interrupted) + " interrupted";
  if (t.pending > 0) text += ", " + std::to_string(t.pending) + " pending";
  return text;
}

std::string parameters_text(const RunResult& run) {
  std::string text;
  for (const auto& [key, value] : run.parameters) {
    if (!text.empty()) text += ", ";
    text += key + "=" + value;
  }
  return text.empty() ? "-" : text;
}

std::string checks_passed_text(const RunResult& run) {
  const auto passed = std::count_if(run.checks.begin(), run.checks.end(),
                                    [](const CheckVerdict& c) { return c.passed; });
  return std::to_string(passed) + "/" + std::to_string(run.checks.size());
}

/// Failed checks first (what a reader looks for), each group in the run's order.
std::vector<const CheckVerdict*> checks_failed_first(const RunResult& run) {
  std::vector<const CheckVerdict*> ordered;
  for (const CheckVerdict& c : run.checks) {
    if (!c.passed) ordered.push_back(&c);
  }
  for (const CheckVerdict& c : run.checks) {
    if (c.passed) ordered.push_back(&c);
  }
  return ordered;
}

std::string utc_text(double unix_s) {
  if (!(unix_s > 0.0)) return "-";
  const auto seconds = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  if (gmtime_r(&seconds, &tm) == nullptr) return "-";
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string check_label(const CheckVerdict& c) { return c.step + "." + c.name; }

std::string check_numbers(const CheckVerdict& c) {
  if (c.comparison.empty()) return c.metric;
  return c.metric + ": " + format_number(c.value) + " " + c.comparison + " " +
         format_number(c.limit);
}

/// The details every run section lists, as (label, value) in plain text.
std::vector<std::pair<std::string, std::string>> run_details(const RunResult& run) {
  std::vector<std::pair<std::string, std::string>> details = {
      {"Bench", run.bench_id.empty() ? "-" : run.bench_id},
      {"Mode", run.mode},
      {"Seed", std::to_string(run.seed)},
      {"Parameters", parameters_text(run)},
      {"Started", utc_text(run.started_unix_s)},
      {"Duration", format_number(run.duration_wall_s) + " s (wall clock)"},
      {"Run folder", run.run_folder.empty() ? "-" : run.run_folder},
  };
  if (run.status == RunStatus::kError) details.emplace_back("Error", run.error);
  if (run.status == RunStatus::kRunning) {
    details.emplace_back("Interrupted",
                         "the run was still marked running when the results were last written");
  }
  return details;
}

// ---------------------------------------------------------------------------------------------
// Markdown

std::string md_cell(const std::string& text) { return markdown_escape(text); }

void markdown_run(std::ostringstream& out, const RunResult& run, const ReportOptions& options) {
  out << "\n## Run " << md_cell(run.run_id) << ": " << verdict_label(run.status) << "\n\n";
  for (const auto& [label, value] : run_details(run)) {
    out << "- " << label << ": " << md_cell(value) << "\n";
  }
  const std::vector<const CheckVerdict*> checks = checks_failed_first(run);
  if (!checks.empty()) {
    out << "\n### Checks\n\n| Check | Result | Measured | Message |\n|---|---|---|---|\n";
    for (const CheckVerdict* c : checks) {
      out << "| " << md_cell(check_label(*c)) << " | " << (c->passed ? "passed" : "**FAILED**")
          << " | " << md_cell(check_numbers(*c)) << " | " << md_cell(c->message) << " |\n";
    }
  }
  bool any_metric = false;
  for (const StepResult& s : run.steps) any_metric = any_metric || !s.metrics.empty();
  if (any_metric) {
    out << "\n### Step metrics\n\n| Step | Window [s] | Metric | Value |\n|---|---|---|---|\n";
    for (const StepResult& s : run.steps) {
      const std::string window = format_number(s.start_s) + " - " + format_number(s.end_s);
      for (const auto& [name, value] : s.metrics) {
        out << "| " << md_cell(s.name) << " | " << window << " | " << md_cell(name) << " | "
            << format_number(value) << " |\n";
      }
    }
  }
  if (!run.notes.empty()) {
    out << "\n### Notes\n\n";
    for (const std::string& note : run.notes) out << "- " << md_cell(note) << "\n";
  }
  const std::vector<std::string> plots = run_plots(options, run);
  if (!plots.empty()) {
    out << "\n### Plots\n\n";
    for (const std::string& plot : plots) {
      out << "[![" << md_cell(fs::path(plot).filename().string()) << "](" << url_encode_path(plot)
          << ")](" << url_encode_path(plot) << ")\n";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// HTML

std::string h(const std::string& text) { return xml_escape(text); }

void html_run(std::ostringstream& out, const RunResult& run, const ReportOptions& options) {
  out << "<h2 id=\"run-" << h(run.run_id) << "\">Run " << h(run.run_id) << ": <span class=\""
      << run_status_name(run.status) << "\">" << verdict_label(run.status) << "</span></h2>\n";
  out << "<ul>\n";
  for (const auto& [label, value] : run_details(run)) {
    out << "<li>" << label << ": " << h(value) << "</li>\n";
  }
  out << "</ul>\n";
  const std::vector<const CheckVerdict*> checks = checks_failed_first(run);
  if (!checks.empty()) {
    out << "<h3>Checks</h3>\n<table>\n<tr><th>Check</th><th>Result</th><th>Measured</th>"
           "<th>Message</th></tr>\n";
    for (const CheckVerdict* c : checks) {
      out << "<tr><td>" << h(check_label(*c)) << "</td><td class=\""
          << (c->passed ? "passed\">passed" : "failed\">FAILED") << "</td><td>"
          << h(check_numbers(*c)) << "</td><td>" << h(c->message) << "</td></tr>\n";
    }
    out << "</table>\n";
  }
  bool any_metric = false;
  for (const StepResult& s : run.steps) any_metric = any_metric || !s.metrics.empty();
  if (any_metric) {
    out << "<h3>Step metrics</h3>\n<table>\n<tr><th>Step</th><th>Window [s]</th><th>Metric</th>"
           "<th>Value</th></tr>\n";
    for (const StepResult& s : run.steps) {
      for (const auto& [name, value] : s.metrics) {
        out << "<tr><td>" << h(s.name) << "</td><td>" << format_number(s.start_s) << " - "
            << format_number(s.end_s) << "</td><td>" << h(name) << "</td><td>"
            << format_number(value) << "</td></tr>\n";
      }
    }
    out << "</table>\n";
  }
  if (!run.notes.empty()) {
    out << "<h3>Notes</h3>\n<ul>\n";
    for (const std::string& note : run.notes) out << "<li>" << h(note) << "</li>\n";
    out << "</ul>\n";
  }
  const std::vector<std::string> plots = run_plots(options, run);
  if (!plots.empty()) {
    out << "<h3>Plots</h3>\n";
    for (const std::string& plot : plots) {
      const std::string url = h(url_encode_path(plot));
      out << "<a href=\"" << url << "\"><img src=\"" << url << "\" alt=\""
          << h(fs::path(plot).filename().string()) << "\" width=\"640\"></a>\n";
    }
  }
}

constexpr const char* kHtmlStyle =
    "body{font-family:sans-serif;max-width:72em;margin:1em auto;padding:0 1em}"
    "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;"
    "text-align:left}.passed{color:#060}.failed,.error,.running{color:#b00;font-weight:bold}";

}  // namespace

const char* verdict_label(RunStatus status) {
  switch (status) {
    case RunStatus::kPending:
      return "PENDING";
    case RunStatus::kRunning:
      return "INTERRUPTED";
    case RunStatus::kPassed:
      return "PASSED";
    case RunStatus::kFailed:
      return "FAILED";
    case RunStatus::kError:
      return "ERROR";
  }
  return "UNKNOWN";
}

std::vector<std::string> run_plots(const ReportOptions& options, const RunResult& run) {
  std::vector<std::string> plots;
  if (options.out_dir.empty() || run.run_folder.empty()) return plots;
  std::error_code ec;
  const fs::path folder = fs::path(options.out_dir) / run.run_folder;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->path().extension() == ".png" && it->is_regular_file(type_ec)) {
      plots.push_back((fs::path(run.run_folder) / it->path().filename()).string());
    }
  }
  std::sort(plots.begin(), plots.end());
  return plots;
}

std::string markdown_report(const CampaignResult& result, const ReportOptions& options) {
  std::ostringstream out;
  out << "# Campaign " << md_cell(result.campaign) << "\n\n";
  out << "- File: " << md_cell(result.file) << "\n";
  out << "- SHA-256: " << md_cell(result.file_sha256) << "\n";
  out << "- Started: " << md_cell(result.started_utc) << "\n";
  out << "- Totals: " << totals_text(totals_of(result)) << "\n";
  out << "\n## Verdicts\n\n| Run | Bench | Mode | Parameters | Checks passed | Verdict |\n"
         "|---|---|---|---|---|---|\n";
  for (const RunResult& run : result.runs) {
    out << "| " << md_cell(run.run_id) << " | " << md_cell(run.bench_id) << " | "
        << md_cell(run.mode) << " | " << md_cell(parameters_text(run)) << " | "
        << checks_passed_text(run) << " | " << verdict_label(run.status) << " |\n";
  }
  for (const RunResult& run : result.runs) markdown_run(out, run, options);
  return out.str();
}

std::string html_report(const CampaignResult& result, const ReportOptions& options) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Campaign "
      << h(result.campaign) << "</title>\n<style>" << kHtmlStyle << "</style>\n</head>\n<body>\n";
  out << "<h1>Campaign " << h(result.campaign) << "</h1>\n<ul>\n";
  out << "<li>File: " << h(result.file) << "</li>\n";
  out << "<li>SHA-256: <code>" << h(result.file_sha256) << "</code></li>\n";
  out << "<li>Started: " << h(result.started_utc) << "</li>\n";
  out << "<li>Totals: " << totals_text(totals_of(result)) << "</li>\n</ul>\n";
  out << "<h2>Verdicts</h2>\n<table>\n<tr><th>Run</th><th>Bench</th><th>Mode</th>"
         "<th>Parameters</th><th>Checks passed</th><th>Verdict</th></tr>\n";
  for (const RunResult& run : result.runs) {
    out << "<tr><td><a href=\"#run-" << h(run.run_id) << "\">" << h(run.run_id) << "</a></td><td>"
        << h(run.bench_id) << "</td><td>" << h(run.mode) << "</td><td>" << h(parameters_text(run))
        << "</td><td>" << checks_passed_text(run) << "</td><td class=\""
        << run_status_name(run.status) << "\">" << verdict_label(run.status) << "</td></tr>\n";
  }
  out << "</table>\n";
  for (const RunResult& run : result.runs) html_run(out, run, options);
  out << "</body>\n</html>\n";
  return out.str();
}

void write_markdown_report(const std::string& path, const CampaignResult& result,
                           const ReportOptions& options) {
  write_file_atomically(path, markdown_report(result, options));
}

void write_html_report(const std::string& path, const CampaignResult& result,
                       const ReportOptions& options) {
  write_file_atomically(path, html_report(result, options));
}

}  // namespace hilbench::server::campaign
