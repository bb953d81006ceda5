#pragma once
// What a campaign run produced, as the runner judged it from DDS telemetry. Plain value types
// shared by the runner (campaign_runner), the results store (results_store.hpp, SQLite), the
// JUnit XML writer and the report writer; no behaviour here.
//
// Names: a campaign has runs; a sweep expands one run into several, each with its own run_id
// ("<run>" alone, or "<run>/<index>" for sweep members) and parameter values; a run has ordered
// steps; checks belong to a step and judge a metric over a time window against a limit.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hilbench::server::campaign {

/// One check's outcome. value/limit are NaN when the check is not numeric (e.g. "no failsafe").
struct CheckVerdict {
  std::string step;    ///< the step the check belongs to
  std::string name;    ///< e.g. "max_abs_error_deg.pitch", "failsafe_within_s"
  std::string metric;  ///< what was measured, in words with its unit, e.g. "max |e| pitch [deg]"
  double value = 0.0;  ///< measured
  double limit = 0.0;  ///< the bound it was compared with
  std::string comparison = "<=";  ///< "<=", ">=", "==" or "" (not numeric)
  bool passed = false;
  std::string message;  ///< one line: why it passed or failed, e.g. "0.042 deg <= 0.1 deg"
};

/// Metrics of one step over its check window (name -> value, units in the name).
struct StepResult {
  std::string name;
  double start_s = 0.0;  ///< bench time of the step's start, from the run's start
  double end_s = 0.0;
  std::map<std::string, double> metrics;
};

enum class RunStatus {
  kPending,  ///< queued, not started
  kRunning,  ///< started; left in the store so after a crash it reads "interrupted"
  kPassed,   ///< every check passed
  kFailed,   ///< at least one check failed
  kError,    ///< the run could not be carried out (bench refused a command, telemetry lost, ...)
};
const char* run_status_name(RunStatus s);

struct RunResult {
  std::string run_id;      ///< unique in the campaign, e.g. "monte_carlo/17"
  std::string base_run;    ///< the campaign run it came from, e.g. "monte_carlo"
  int sweep_index = -1;    ///< -1: not a sweep member
  std::uint64_t seed = 0;  ///< the run's random seed (Monte Carlo draws, the plant's noise)
  std::map<std::string, std::string> parameters;  ///< swept/set key -> value as written
  std::string bench_id;           ///< the bench that ran it (the last one, after a re-queue)
  std::string mode = "realtime";  ///< "realtime" or "lockstep"
  std::string run_folder;  ///< where its telemetry/plots are, relative to the campaign's --out
  RunStatus status = RunStatus::kPending;
  std::string error;  ///< kError: what went wrong
  double started_unix_s = 0.0;
  double duration_wall_s = 0.0;
  std::vector<StepResult> steps;
  std::vector<CheckVerdict> checks;
  std::vector<std::string> notes;  ///< e.g. "re-queued: bench b2 disappeared at 3.2 s"
};

struct CampaignResult {
  std::string campaign;     ///< its name
  std::string file;         ///< the campaign file
  std::string file_sha256;  ///< of the file's bytes, so a store names what it ran
  std::string started_utc;  ///< ISO 8601
  std::vector<RunResult> runs;
  bool all_passed() const;
};

}  // namespace hilbench::server::campaign
