#pragma once
// Expanding a campaign's runs into the concrete runs a runner carries out.
//
//   no sweep     one run, run_id = the run's name
//   grid         the Cartesian product of the listed values, the first parameter varying
//                slowest (file order); run_id "<name>/<index>", index from 0
//   monte_carlo  `samples` runs; sample i draws every parameter, in file order, as
//                low + (high - low) u with u = (x >> 11) 2^-53 and x the next output of
//                std::mt19937_64 seeded with the sweep's seed (both fully specified by the
//                C++ standard, so a seed gives the same values with any compiler)
//
// Seeds: a run's seed is its `seed:` or, without one, the top 53 bits of FNV-1a-64 of
// "<campaign>/<run>" (53 bits: exact in a double, in JSON and in bench.seed); sweep member i
// gets seed + i. The seed becomes the run's bench.seed (every random process of the
// plant) unless the run sets bench.seed itself.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hilbench/server/campaign/campaign_spec.hpp"

namespace hilbench::server::campaign {

inline constexpr std::size_t kMaxSweepRuns = 10000;

/// The number of runs a sweep expands to (1 without a sweep); saturates at kMaxSweepRuns + 1.
std::size_t sweep_size(const SweepSpec& sweep);

struct RunPlan {
  std::string run_id;
  const RunSpec* spec = nullptr;  ///< into the CampaignSpec, which must outlive the plan
  int sweep_index = -1;
  std::uint64_t seed = 0;
  /// The swept values as "key=value" assignments (the shortest text that reads back as the
  /// exact value), in parameter order.
  std::vector<std::string> assignments;
  std::map<std::string, std::string> parameters;  ///< key -> value, for the results
};

std::vector<RunPlan> expand_runs(const CampaignSpec& campaign);

std::uint64_t fnv1a64(const std::string& text);

}  // namespace hilbench::server::campaign
