#include "hilbench/server/campaign/sweep.hpp"

#include <charconv>
#include <random>

namespace hilbench::server::campaign {
namespace {

/// The shortest text that reads back as exactly v (so -0.3 stays "-0.3").
std::string exact(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

void set_value(RunPlan& plan, const std::string& key, double v) {
  plan.assignments.push_back(key + "=" + exact(v));
  plan.parameters[key] = exact(v);
}

}  // namespace

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::size_t sweep_size(const SweepSpec& sweep) {
  switch (sweep.kind) {
    case SweepSpec::Kind::kNone:
      return 1;
    case SweepSpec::Kind::kMonteCarlo:
      return static_cast<std::size_t>(sweep.samples);
    case SweepSpec::Kind::kGrid: {
      std::size_t n = 1;
      for (const SweepParameter& p : sweep.parameters) {
        n *= p.values.size();
        if (n > kMaxSweepRuns) return kMaxSweepRuns + 1;
      }
      return n;
    }
  }
  return 1;
}

std::vector<RunPlan> expand_runs(const CampaignSpec& campaign) {
  std::vector<RunPlan> plans;
  for (const RunSpec& run : campaign.runs) {
    const std::uint64_t base_seed =
        run.seed ? *run.seed : fnv1a64(campaign.name + "/" + run.name) >> 11;
    const SweepSpec& sweep = run.sweep;
    const std::size_t n = sweep_size(sweep);
    std::mt19937_64 draw(sweep.seed);
    for (std::size_t i = 0; i < n; ++i) {
      RunPlan plan;
      plan.spec = &run;
      if (sweep.kind == SweepSpec::Kind::kNone) {
        plan.run_id = run.name;
        plan.seed = base_seed;
      } else {
        plan.run_id = run.name + "/" + std::to_string(i);
        plan.sweep_index = static_cast<int>(i);
        plan.seed = base_seed + i;
      }
      if (sweep.kind == SweepSpec::Kind::kGrid) {
        // Mixed-radix digits of i, the last parameter varying fastest.
        std::size_t rest = i;
        std::vector<double> values(sweep.parameters.size());
        for (std::size_t k = sweep.parameters.size(); k-- > 0;) {
          const std::size_t radix = sweep.parameters[k].values.size();
          values[k] = sweep.parameters[k].values[rest % radix];
          rest /= radix;
        }
        for (std::size_t k = 0; k < values.size(); ++k) {
          set_value(plan, sweep.parameters[k].key, values[k]);
        }
      } else if (sweep.kind == SweepSpec::Kind::kMonteCarlo) {
        for (const SweepParameter& p : sweep.parameters) {
          const double u = static_cast<double>(draw() >> 11) * 0x1.0p-53;
          set_value(plan, p.key, p.low + (p.high - p.low) * u);
        }
      }
      plans.push_back(std::move(plan));
    }
  }
  return plans;
}

}  // namespace hilbench::server::campaign
