#pragma once
// Campaign files: a named list of runs, each a set of configuration overrides on top of the
// config directory. Format (see config/campaigns/paper.yaml):
//
//   campaign: paper                 # name, [a-z0-9_-]
//   description: free text
//   defaults:                       # optional, applied to every run first
//     bench.duration_s: 20
//   runs:
//     - name: a_nominal_lqr         # unique, [a-z0-9_-]; also the output folder name
//       description: free text      # optional
//       figure: Fig. 4              # optional, what it reproduces
//       set:                        # dotted keys of `hilbench config --keys`
//         controller.mode: lqr
//
// Precedence, lowest first: config files, campaign defaults, the run's set, --set flags.
#include <string>
#include <vector>

#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/config_tree.hpp"

namespace hilbench::server {

struct CampaignRun {
  std::string name;
  std::string description;
  std::string figure;
  YAML::Node set;  ///< map, possibly empty
};

struct Campaign {
  std::string file;
  std::string name;
  std::string description;
  YAML::Node defaults;
  std::vector<CampaignRun> runs;
};

/// Parses and checks the structure (unknown fields, names, duplicate runs); throws ConfigError
/// naming file and line. Each run's overrides are also validated against the schema here, so a
/// typo in run 9 fails before run 1 starts.
Campaign load_campaign(const std::string& path, const ConfigTree& base,
                       const std::vector<std::string>& cli_assignments);

/// The merged tree of one run (base + defaults + set + CLI).
ConfigTree run_tree(const ConfigTree& base, const Campaign& campaign, const CampaignRun& run,
                    const std::vector<std::string>& cli_assignments);

}  // namespace hilbench::server
