#pragma once
// Human-readable campaign reports, in Markdown and in HTML, from the same content: the title,
// campaign file and its sha256, start time, totals (runs passed / failed / error, and
// interrupted / pending when there are any), a verdict table (run, bench, mode, parameters,
// checks passed/total, verdict), then one section per run: its details, failed checks first
// with their messages, then passed checks, step metrics, notes, and links to the PNG plots that
// exist in its run folder. All campaign text is escaped for the format (text_escape.hpp).
#include <string>
#include <vector>

#include "hilbench/server/campaign/campaign_results.hpp"

namespace hilbench::server::campaign {

struct ReportOptions {
  /// The campaign's --out directory: run folders are relative to it, and plot links are
  /// relative to it too, so the report belongs in this directory. Empty: no plot links.
  std::string out_dir;
};

/// The verdict word for a run: PASSED, FAILED, ERROR, INTERRUPTED (kRunning: a runner that
/// stopped before recording it) or PENDING.
const char* verdict_label(RunStatus status);

/// PNG files directly in out_dir/run_folder that exist now, as paths relative to out_dir,
/// sorted by name; empty when the folder is missing or run_folder is empty.
std::vector<std::string> run_plots(const ReportOptions& options, const RunResult& run);

std::string markdown_report(const CampaignResult& result, const ReportOptions& options);
std::string html_report(const CampaignResult& result, const ReportOptions& options);

/// Write the report to path through path + ".tmp" and a rename (atomic_file.hpp); throw
/// std::runtime_error naming the path.
void write_markdown_report(const std::string& path, const CampaignResult& result,
                           const ReportOptions& options);
void write_html_report(const std::string& path, const CampaignResult& result,
                       const ReportOptions& options);

}  // namespace hilbench::server::campaign
