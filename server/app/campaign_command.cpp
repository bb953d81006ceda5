// `hilbench campaign validate|list|show|run`: scripted HIL campaigns (config/campaigns/*.yaml,
// the format in config/campaigns/schema.md) on real-time benches over DDS.
//
// Exit status of run: 0 every check passed, 1 a check failed, 3 a run could not be carried out
// (no bench, a refused command, a lost bench with no other left); 2 bad input (campaign file,
// flags) for every subcommand.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "commands.hpp"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/campaign/bench_client.hpp"
#include "hilbench/server/campaign/campaign_runner.hpp"
#include "hilbench/server/campaign/campaign_spec.hpp"
#include "hilbench/server/campaign/sweep.hpp"
#include "hilbench/server/dds_security_config.hpp"
#include "hilbench/server/utc_time.hpp"

namespace hilbench::server {
namespace fs = std::filesystem;
using namespace hilbench::server::campaign;

namespace {

CampaignSpec load(const CommonOptions& common, const std::string& file) {
  const ConfigTree base = load_config(common.config_dir, common.overlays, {});
  return load_campaign_spec(file, base, common.assignments);
}

std::string describe_shape(const ReferenceShape& s) {
  char buf[160];
  switch (s.kind) {
    case ShapeKind::kHold:
      std::snprintf(buf, sizeof buf, "hold %g", s.offset_deg);
      break;
    case ShapeKind::kStep:
      std::snprintf(buf, sizeof buf, "step %+g at %g s", s.amplitude_deg, s.at_s);
      break;
    case ShapeKind::kRamp:
      std::snprintf(buf, sizeof buf, "ramp %+g over %g s from %g s", s.amplitude_deg, s.ramp_time_s,
                    s.at_s);
      break;
    case ShapeKind::kSine:
    case ShapeKind::kSquare:
      std::snprintf(buf, sizeof buf, "%s %g at %g Hz", shape_kind_name(s.kind), s.amplitude_deg,
                    s.frequency_hz);
      break;
    case ShapeKind::kChirp:
      std::snprintf(buf, sizeof buf, "chirp %g, %g..%g Hz over %g s", s.amplitude_deg,
                    s.frequency_hz, s.frequency_end_hz, s.sweep_time_s);
      break;
    case ShapeKind::kScript:
      std::snprintf(buf, sizeof buf, "script of %zu points", s.script_points);
      break;
  }
  return buf;
}

/// One terminal line redrawn: [#####.....] 3/12 runs, the latest news.
class ProgressBar {
 public:
  void update(const RunnerProgress& p) {
    std::lock_guard lock(mutex_);
    constexpr int kWidth = 24;
    const int filled =
        p.runs_total == 0 ? kWidth : static_cast<int>(kWidth * p.runs_done / p.runs_total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r\x1b[2K[%s] %zu/%zu runs  %s on %s: %s", bar.c_str(), p.runs_done,
                 p.runs_total, p.run_id.c_str(), p.bench_id.c_str(), p.what.c_str());
    // A finished run keeps its line; the next one starts below.
    if (p.what == "passed" || p.what == "failed" || p.what == "error" ||
        p.what.rfind("re-queued", 0) == 0)
      std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
};

}  // namespace

int run_campaign_validate_command(const CommonOptions& common, const CampaignOptions& options) {
  const CampaignSpec c = load(common, options.file);
  const std::vector<RunPlan> plans = expand_runs(c);
  std::printf("%s: campaign %s is valid: %zu runs", options.file.c_str(), c.name.c_str(),
              plans.size());
  double total_s = 0.0;
  for (const RunPlan& p : plans) total_s += p.spec->duration_s();
  std::printf(", %.0f s of steps\n", total_s);
  const std::vector<std::string> not_live = keys_a_bench_cannot_set(c);
  for (const std::string& line : not_live) {
    std::printf("  not runnable on a real-time bench: %s\n", line.c_str());
  }
  return 0;
}

int run_campaign_list_command(const CommonOptions& common, const CampaignOptions& options) {
  const fs::path dir =
      options.file.empty() ? fs::path(common.config_dir) / "campaigns" : fs::path(options.file);
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  if (ec) throw std::invalid_argument(dir.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());
  const ConfigTree base = load_config(common.config_dir, common.overlays, {});
  int bad = 0;
  for (const fs::path& f : files) {
    try {
      const CampaignSpec c = load_campaign_spec(f.string(), base, common.assignments);
      const std::size_t runs = expand_runs(c).size();
      std::printf("%-28s %-24s %4zu runs  %s\n", f.filename().c_str(), c.name.c_str(), runs,
                  c.description.c_str());
    } catch (const ConfigError& e) {
      ++bad;
      std::printf("%-28s INVALID: %s\n", f.filename().c_str(), e.what());
    }
  }
  return bad == 0 ? 0 : 2;
}

int run_campaign_show_command(const CommonOptions& common, const CampaignOptions& options) {
  const CampaignSpec c = load(common, options.file);
  std::printf("campaign %s: %s\n", c.name.c_str(), c.description.c_str());
  for (const RunSpec& r : c.runs) {
    std::printf("\nrun %s%s%s  (%s)\n", r.name.c_str(), r.figure.empty() ? "" : ", ",
                r.figure.c_str(), r.place.describe().c_str());
    if (!r.description.empty()) std::printf("  %s\n", r.description.c_str());
    if (r.sweep.kind == SweepSpec::Kind::kGrid) {
      std::printf("  grid sweep, %zu runs:", sweep_size(r.sweep));
      for (const SweepParameter& p : r.sweep.parameters)
        std::printf(" %s (%zu values)", p.key.c_str(), p.values.size());
      std::printf("\n");
    } else if (r.sweep.kind == SweepSpec::Kind::kMonteCarlo) {
      std::printf("  Monte Carlo, %d samples, seed %llu:", r.sweep.samples,
                  static_cast<unsigned long long>(r.sweep.seed));
      for (const SweepParameter& p : r.sweep.parameters)
        std::printf(" %s in [%g, %g]", p.key.c_str(), p.low, p.high);
      std::printf("\n");
    }
    for (const StepSpec& s : r.steps) {
      std::printf("  step %-16s %6.2f s", s.name.c_str(), s.duration_s);
      if (s.has_reference) {
        static const char* kAxes[] = {"pitch", "roll", "yaw"};
        for (int a = 0; a < 3; ++a) {
          std::printf("  %s: %s", kAxes[a], describe_shape(s.reference.axes[a]).c_str());
        }
        if (s.reference.altitude_m >= 0.0) std::printf("  altitude %g m", s.reference.altitude_m);
      }
      std::printf("\n");
      for (const FaultSpec& f : s.faults) {
        std::printf("    fault %s at %g s%s\n", std::string(fault_info(f.kind).name).c_str(),
                    f.at_s,
                    f.duration_s ? (" for " + std::to_string(*f.duration_s) + " s").c_str() : "");
      }
      for (const CheckSpec& k : s.checks) {
        std::printf(
            "    check %s%s%s\n", k.name.c_str(),
            k.kind == CheckKind::kNoFailsafe ? "" : (" <= " + std::to_string(k.limit)).c_str(),
            k.record_only ? " (recorded only)" : "");
      }
    }
  }
  return 0;
}

int run_campaign_run_command(const CommonOptions& common, const CampaignOptions& options) {
  const ConfigTree base = load_config(common.config_dir, common.overlays, {});
  const CampaignSpec c = load_campaign_spec(options.file, base, common.assignments);
  const std::vector<std::string> not_live = keys_a_bench_cannot_set(c);
  if (!not_live.empty()) throw std::invalid_argument(options.file + ": " + not_live.front());
  // The runner's own DDS settings: the configuration with the command line's --set.
  const BenchConfig config =
      build_bench_config(load_config(common.config_dir, common.overlays, common.assignments));
  fs::path profiles = config.dds.profiles_file;
  if (profiles.is_relative()) profiles = fs::path(common.config_dir) / profiles;

  const std::string out = options.out_dir.empty()
                              ? "runs/campaign-" + c.name + "-" + utc_now("%Y%m%dT%H%M%SZ")
                              : options.out_dir;
  BenchClientOptions client_options;
  client_options.domain_id = config.dds.domain_id;
  client_options.profiles_file = profiles.string();
  client_options.participant_profile = config.dds.participant_profile;
  client_options.participant_options = dds_participant_options(config.dds, common.config_dir);
  BenchClient client(client_options);

  ProgressBar bar;
  RunnerOptions ro;
  ro.bench_ids = options.bench_ids;
  ro.lockstep = options.lockstep;
  ro.out_dir = out;
  ro.bench_wait_s = options.bench_wait_s;
  ro.max_lateness_ms = options.max_lateness_ms;
  ro.realtime_reruns = options.realtime_reruns;
  ro.on_progress = [&bar](const RunnerProgress& p) { bar.update(p); };
  if (!options.no_plots) {
    ro.after_run = [](const std::string& folder) {
      const std::string command = std::string("python3 '") + HILBENCH_SCRIPTS_DIR +
                                  "/plot_campaign_run.py' '" + folder + "' > /dev/null";
      if (std::system(command.c_str()) != 0) {
        std::fprintf(stderr,
                     "\nhilbench: warning: plotting %s failed; its telemetry.csv is there\n",
                     folder.c_str());
      }
    };
  }
  CampaignRunner runner(c, client, ro);
  const CampaignResult result = runner.run();

  std::size_t passed = 0, failed = 0, errors = 0;
  for (const RunResult& r : result.runs) {
    if (r.status == RunStatus::kPassed) ++passed;
    if (r.status == RunStatus::kFailed) ++failed;
    if (r.status == RunStatus::kError) ++errors;
    for (const CheckVerdict& v : r.checks) {
      if (!v.passed) {
        std::printf("FAIL %s %s.%s: %s\n", r.run_id.c_str(), v.step.c_str(), v.name.c_str(),
                    v.message.c_str());
      }
    }
    if (r.status == RunStatus::kError) {
      std::printf("ERROR %s: %s\n", r.run_id.c_str(), r.error.c_str());
    }
  }
  std::printf("campaign %s: %zu passed, %zu failed, %zu errors of %zu runs\n", c.name.c_str(),
              passed, failed, errors, result.runs.size());
  std::printf("results: %s/campaign.sqlite, junit.xml, report.md, report.html\n", out.c_str());
  if (errors > 0) return 3;
  return failed > 0 ? 1 : 0;
}

}  // namespace hilbench::server
