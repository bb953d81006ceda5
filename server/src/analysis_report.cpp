#include "hilbench/server/analysis_report.hpp"

#include <cstdio>
#include <sstream>

#include "hilbench/controller/axes.hpp"

namespace hilbench::server {
namespace {

nlohmann::json complex_json(const std::complex<double>& z) { return {z.real(), z.imag()}; }

nlohmann::json delay_case_json(const controller::DelayCaseStability& d) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : d.points) {
    nlohmann::json eig = nlohmann::json::array();
    for (const auto& z : p.eigenvalues) eig.push_back(complex_json(z));
    points.push_back({{"delta", p.delta},
                      {"spectral_radius", p.spectral_radius},
                      {"stable", p.stable},
                      {"eigenvalues", eig}});
  }
  auto rate_or_null = [](double hz) {
    return hz > 0 ? nlohmann::json(hz) : nlohmann::json(nullptr);
  };
  return {{"one_sample_delay", d.one_sample_delay},
          {"stable_over_range", d.stable_over_range},
          {"worst_spectral_radius", d.worst_spectral_radius},
          {"worst_delta", d.worst_delta},
          {"lowest_stable_rate_hz", rate_or_null(d.lowest_stable_rate_hz)},
          {"stable_at_and_above_hz", rate_or_null(d.stable_at_and_above_hz)},
          {"unstable_rates_hz", d.unstable_rates_hz},
          {"points", points}};
}

std::string rate_text(double hz) {
  if (hz <= 0) return "none of the rates searched";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f Hz", hz);
  return buf;
}

}  // namespace

nlohmann::json analysis_json(const controller::SampledDataReport& report) {
  const auto& c = report.config;
  nlohmann::json axes = nlohmann::json::object();
  for (const auto& a : report.axes) {
    const auto& d = a.design;
    nlohmann::json poles = nlohmann::json::array();
    for (const auto& z : d.closed_loop_poles) poles.push_back(complex_json(z));
    nlohmann::json p = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) p.push_back({d.P(r, 0), d.P(r, 1), d.P(r, 2)});
    axes[std::string(controller::kAxisNames[a.axis])] = {
        {"a_nominal", d.a_nominal},
        {"q_diag", {d.Q(0, 0), d.Q(1, 1), d.Q(2, 2)}},
        {"pi", d.pi},
        {"K", {d.K[0], d.K[1], d.K[2]}},
        {"P", p},
        {"riccati_relative_residual", d.riccati_relative_residual},
        {"continuous_closed_loop_poles", poles},
        {"f_l_rad_s", c.f_l_rad_s[a.axis]},
        {"f_s_rad_s", c.f_s_rad_s[a.axis]},
        {"no_delay", delay_case_json(a.no_delay)},
        {"one_sample_delay", delay_case_json(a.one_sample_delay)},
    };
  }
  return {{"mode", c.mode == controller::ControlMode::kLqr ? "lqr" : "lqr_rc"},
          {"rate_hz", c.rate_hz},
          {"discretization", std::string(controller::to_string(c.discretization))},
          {"delta_range", {report.options.delta_min, report.options.delta_max}},
          {"delta_steps", report.options.delta_steps},
          {"actuator_time_constant_s", report.options.actuator_time_constant_s},
          {"rate_search_hz",
           {report.options.rate_search_min_hz, report.options.rate_search_max_hz,
            report.options.rate_search_step_hz}},
          {"stable_everywhere", report.stable_everywhere()},
          {"warning", analysis_warning(report)},
          {"axes", axes}};
}

std::string analysis_warning(const controller::SampledDataReport& report) {
  std::ostringstream w;
  for (const auto& a : report.axes) {
    for (const auto* d : {&a.no_delay, &a.one_sample_delay}) {
      if (d->stable_over_range) continue;
      char line[320];
      std::snprintf(line, sizeof line,
                    "WARNING: %s axis is UNSTABLE at %.0f Hz (%s) %s: spectral radius %.4f at "
                    "delta = %+.2f; lowest stable rate: %s\n",
                    std::string(controller::kAxisNames[a.axis]).c_str(), report.config.rate_hz,
                    std::string(controller::to_string(report.config.discretization)).c_str(),
                    d->one_sample_delay ? "with a one-sample delay" : "without delay",
                    d->worst_spectral_radius, d->worst_delta,
                    rate_text(d->lowest_stable_rate_hz).c_str());
      w << line;
    }
  }
  return w.str();
}

std::string analysis_text(const controller::SampledDataReport& report) {
  std::ostringstream out;
  const auto& c = report.config;
  char line[320];
  std::snprintf(
      line, sizeof line,
      "Sampled-data stability: mode %s, %.0f Hz, %s, delta in [%+.2f, %+.2f] (%d points), "
      "actuator lag %.4f s\n",
      c.mode == controller::ControlMode::kLqr ? "lqr" : "lqr_rc", c.rate_hz,
      std::string(controller::to_string(c.discretization)).c_str(), report.options.delta_min,
      report.options.delta_max, report.options.delta_steps,
      report.options.actuator_time_constant_s);
  out << line;
  for (const auto& a : report.axes) {
    const auto& d = a.design;
    std::snprintf(line, sizeof line, "\n%s: aN %.4f  K = [%.6g, %.6g, %.6g]  poles:",
                  std::string(controller::kAxisNames[a.axis]).c_str(), d.a_nominal, d.K[0], d.K[1],
                  d.K[2]);
    out << line;
    for (const auto& z : d.closed_loop_poles) {
      std::snprintf(line, sizeof line, " %.5g%+.5gj", z.real(), z.imag());
      out << line;
    }
    out << '\n';
    for (const auto* dc : {&a.no_delay, &a.one_sample_delay}) {
      std::snprintf(line, sizeof line,
                    "  %-22s %-8s worst |z| %.5f at delta %+.2f; lowest stable rate %s; stable at "
                    "and above %s\n",
                    dc->one_sample_delay ? "one-sample delay:" : "no delay:",
                    dc->stable_over_range ? "stable" : "UNSTABLE", dc->worst_spectral_radius,
                    dc->worst_delta, rate_text(dc->lowest_stable_rate_hz).c_str(),
                    rate_text(dc->stable_at_and_above_hz).c_str());
      out << line;
    }
  }
  const std::string warning = analysis_warning(report);
  out << '\n' << (warning.empty() ? "OK: stable over the whole perturbation range.\n" : warning);
  return out.str();
}

}  // namespace hilbench::server
