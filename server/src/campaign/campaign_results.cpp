#include "hilbench/server/campaign/campaign_results.hpp"

#include <algorithm>

namespace hilbench::server::campaign {

const char* run_status_name(RunStatus s) {
  switch (s) {
    case RunStatus::kPending:
      return "pending";
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kPassed:
      return "passed";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kError:
      return "error";
  }
  return "unknown";
}

bool CampaignResult::all_passed() const {
  // An empty campaign proved nothing, so it does not count as passed.
  return !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const RunResult& r) {
    return r.status == RunStatus::kPassed;
  });
}

}  // namespace hilbench::server::campaign
