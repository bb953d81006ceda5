#pragma once
// What a sim run leaves on disk: <out>/<run>/timeseries.csv, <out>/<run>/summary.json and the
// campaign-wide <out>/summary.json. Written after the run, never from the stepping loop.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/lockstep_run.hpp"

namespace hilbench::server {

struct RunRecord {
  std::string name;
  std::string description;
  std::string figure;
  BenchConfig config;
  RunResult result;
};

/// Columns: see the header row; angles in degrees, u normalized (docs/CONVENTIONS.md).
void write_timeseries_csv(const std::string& path, const std::vector<LogRow>& log);
nlohmann::json run_summary_json(const RunRecord& record);
/// Throws std::runtime_error naming the path when it cannot be written.
void write_json(const std::string& path, const nlohmann::json& value);

}  // namespace hilbench::server
