#pragma once
// A campaign's results as JUnit XML, for CI systems that show test reports (GitLab, Jenkins,
// GitHub actions that read JUnit):
//   <testsuites name=CAMPAIGN>           totals over all runs
//     <testsuite name=RUN_ID>            one per run; time = duration_wall_s; <properties> bench,
//                                        mode, seed, status and each parameter as
//                                        "parameter.<key>"
//       <testcase classname="CAMPAIGN.RUN_ID" name="STEP.CHECK">   one per check;
//         <failure message=...>          when the check failed
//       <testcase name="run">            only for a run that did not finish: <error> for kError
//                                        (its error) and kRunning (interrupted), <skipped> for
//                                        kPending
// All text is escaped (xml_escape in text_escape.hpp), so the document is well-formed whatever
// a message holds.
#include <string>

#include "hilbench/server/campaign/campaign_results.hpp"

namespace hilbench::server::campaign {

std::string junit_xml(const CampaignResult& result);
/// Writes junit_xml(result) to path through path + ".tmp" and a rename (atomic_file.hpp), so a
/// reader never sees half a file; throws std::runtime_error naming the path.
void write_junit_xml(const std::string& path, const CampaignResult& result);

}  // namespace hilbench::server::campaign
