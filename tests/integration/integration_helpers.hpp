#pragma once
// Shared by the integration tests: the shipped configuration and the paper campaign.
#include <string>
#include <vector>

#include "hilbench/server/campaign.hpp"
#include "hilbench/server/lockstep_run.hpp"

namespace hilbench::server::testing {

inline const std::string kConfigDir = HILBENCH_SOURCE_DIR "/config";
inline const std::string kPaperCampaign = HILBENCH_SOURCE_DIR "/config/campaigns/paper.yaml";

/// The BenchConfig of one paper-campaign run, with extra key=value overrides.
inline BenchConfig paper_run_config(const std::string& run_name,
                                    const std::vector<std::string>& overrides = {}) {
  const ConfigTree base = load_config_dir(kConfigDir);
  const Campaign campaign = load_campaign(kPaperCampaign, base, overrides);
  for (const CampaignRun& run : campaign.runs) {
    if (run.name == run_name) return build_bench_config(run_tree(base, campaign, run, overrides));
  }
  throw std::runtime_error("no run " + run_name + " in " + kPaperCampaign);
}

inline std::vector<std::string> paper_run_names() {
  const ConfigTree base = load_config_dir(kConfigDir);
  std::vector<std::string> names;
  for (const CampaignRun& run : load_campaign(kPaperCampaign, base, {}).runs)
    names.push_back(run.name);
  return names;
}

}  // namespace hilbench::server::testing
