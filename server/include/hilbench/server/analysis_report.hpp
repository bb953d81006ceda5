#pragma once
// Presentation of the sampled-data stability analysis (`hilbench analyze`): a text report with a
// loud warning when the configured rate is unstable anywhere in the perturbation range, and JSON
// (per axis K, P, continuous poles, the stability table of both delay cases).
#include <nlohmann/json.hpp>
#include <string>

#include "hilbench/controller/sampled_data_analysis.hpp"

namespace hilbench::server {

nlohmann::json analysis_json(const controller::SampledDataReport& report);
std::string analysis_text(const controller::SampledDataReport& report);
/// Empty when stable everywhere, else the warning lines (also part of analysis_text).
std::string analysis_warning(const controller::SampledDataReport& report);

}  // namespace hilbench::server
