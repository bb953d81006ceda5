#include "hilbench/server/campaign/checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hilbench::server::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kAxes[] = {"pitch", "roll", "yaw"};
constexpr int kFullRaw = 8191;

std::string show(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

struct Window {
  double from = 0.0, to = 0.0;
  bool contains(double t) const { return t >= from && t <= to; }
};

struct Measured {
  double value = kNaN;
  std::string missing;  ///< non-empty: why there is no value
  std::string note;     ///< appended to the message
  bool force_fail = false;
};

Measured over_attitude(const std::vector<AttitudeSample>& series, const Window& w,
                       const auto& reduce_init, const auto& reduce_step, const auto& finish) {
  auto acc = reduce_init;
  std::size_t n = 0;
  for (const AttitudeSample& s : series) {
    if (!w.contains(s.t_s)) continue;
    reduce_step(acc, s);
    ++n;
  }
  Measured m;
  if (n == 0) {
    m.missing = "no vehicle_state samples in the window";
    return m;
  }
  m.value = finish(acc, n);
  return m;
}

double first_fault(const StepTiming& timing) {
  return timing.fault_at_s.empty() ? -1.0 : timing.fault_at_s.front();
}

/// The series as the flight controller sees it: only samples with its estimate, the angle
/// replaced by reference - its error (so every formula reads the same), altitude kept.
RunTelemetry controller_view(const RunTelemetry& t) {
  RunTelemetry v = t;
  v.attitude.clear();
  for (AttitudeSample s : t.attitude) {
    if (!s.has_controller_error) continue;
    for (std::size_t a = 0; a < 3; ++a) {
      s.angle_deg[a] = s.reference_deg[a] - s.controller_error_deg[a];
    }
    v.attitude.push_back(s);
  }
  return v;
}

Measured measure(const CheckSpec& c, const StepSpec& step, const StepTiming& timing,
                 const RunTelemetry& truth, const Window& w) {
  const int axis = c.axis;
  const bool seen = c.source == CheckSpec::Source::kController;
  const RunTelemetry view = seen ? controller_view(truth) : RunTelemetry{};
  const RunTelemetry& t = seen ? view : truth;
  if (seen && t.attitude.empty()) {
    Measured m;
    m.missing =
        "the flight controller reported no attitude estimate (controller_state "
        "error_from_controller) in the run";
    return m;
  }
  switch (c.kind) {
    case CheckKind::kMaxAbsErrorDeg:
      return over_attitude(
          t.attitude, w, 0.0,
          [&](double& a, const AttitudeSample& s) {
            a = std::max(a, std::abs(tracking_error_deg(s, axis)));
          },
          [](double a, std::size_t) { return a; });
    case CheckKind::kRmsErrorDeg:
      return over_attitude(
          t.attitude, w, 0.0,
          [&](double& a, const AttitudeSample& s) {
            const double e = tracking_error_deg(s, axis);
            a += e * e;
          },
          [](double a, std::size_t n) { return std::sqrt(a / static_cast<double>(n)); });
    case CheckKind::kMaxAbsAltitudeErrorM:
      return over_attitude(
          t.attitude, w, 0.0,
          [](double& a, const AttitudeSample& s) {
            a = std::max(a, std::abs(s.altitude_reference_m - s.altitude_m));
          },
          [](double a, std::size_t) { return a; });
    case CheckKind::kMaxTiltDeg:
      return over_attitude(
          t.attitude, w, 0.0,
          [](double& a, const AttitudeSample& s) {
            a = std::max({a, std::abs(s.angle_deg[0]), std::abs(s.angle_deg[1])});
          },
          [](double a, std::size_t) { return a; });
    case CheckKind::kSteadyStateErrorDeg: {
      const Window last{std::max(w.from, w.to - c.last_s), w.to};
      return over_attitude(
          t.attitude, last, 0.0,
          [&](double& a, const AttitudeSample& s) { a += std::abs(tracking_error_deg(s, axis)); },
          [](double a, std::size_t n) { return a / static_cast<double>(n); });
    }
    case CheckKind::kOvershootPercent:
    case CheckKind::kSettlingTimeS: {
      const ReferenceShape& sh = step.reference.axes[static_cast<std::size_t>(axis)];
      const double t0 = timing.start_s + sh.at_s;
      const double size = std::abs(sh.amplitude_deg);
      const double sign = sh.amplitude_deg >= 0.0 ? 1.0 : -1.0;
      Measured m;
      std::size_t n = 0;
      double peak = -std::numeric_limits<double>::infinity();
      double last_outside = -1.0;
      bool outside_at_end = false;
      for (const AttitudeSample& s : t.attitude) {
        if (!w.contains(s.t_s) || s.t_s < t0) continue;
        ++n;
        double from_base = s.angle_deg[static_cast<std::size_t>(axis)] - sh.offset_deg;
        if (axis == 2) from_base = std::remainder(from_base, 360.0);
        peak = std::max(peak, from_base * sign);
        const bool outside = std::abs(tracking_error_deg(s, axis)) > c.band_deg;
        if (outside) last_outside = s.t_s;
        outside_at_end = outside;
      }
      if (n == 0) {
        m.missing = "no vehicle_state samples after the step in the window";
        return m;
      }
      if (c.kind == CheckKind::kOvershootPercent) {
        m.value = size > 0.0 ? std::max(0.0, 100.0 * (peak - size) / size) : 0.0;
      } else {
        m.value = last_outside < 0.0 ? 0.0 : last_outside - t0;
        if (outside_at_end) {
          m.force_fail = true;
          m.note = "; not settled within +/-" + show(c.band_deg) + " deg by the window's end";
        }
      }
      return m;
    }
    case CheckKind::kSaturationFraction: {
      Measured m;
      std::size_t n = 0, saturated = 0;
      for (const EscSample& s : t.esc) {
        if (!w.contains(s.t_s)) continue;
        ++n;
        bool any = false;
        for (int raw : s.command_raw) any = any || raw <= 0 || raw >= kFullRaw;
        if (any) ++saturated;
      }
      if (n == 0) {
        m.missing = "no esc_status samples in the window";
        return m;
      }
      m.value = static_cast<double>(saturated) / static_cast<double>(n);
      return m;
    }
    case CheckKind::kClosedLoopLatencyMs: {
      Measured m;
      double worst = -1.0;
      for (const LatencySample& s : t.latency) {
        if (w.contains(s.t_s)) worst = std::max(worst, s.p99_ms);
      }
      if (worst < 0.0) {
        m.missing = "no closed-loop latency window of timing_statistics in the window";
        return m;
      }
      m.value = worst;
      return m;
    }
    case CheckKind::kNoFailsafe: {
      Measured m;
      std::size_t n = 0;
      double first = -1.0;
      for (const AttitudeSample& s : t.attitude) {
        if (!w.contains(s.t_s)) continue;
        ++n;
        if (s.failsafe != 0 && first < 0.0) first = s.t_s;
      }
      if (n == 0) {
        m.missing = "no controller_state samples in the window";
        return m;
      }
      m.value = first < 0.0 ? 0.0 : 1.0;
      if (first >= 0.0)
        m.note = "; failsafe at " + show(first - timing.start_s) + " s into the step";
      return m;
    }
    case CheckKind::kFailsafeWithinS:
    case CheckKind::kEscTimeoutWithinS: {
      Measured m;
      const double tf = first_fault(timing);
      if (tf < 0.0) {
        m.missing = "the fault's fault_injected event was not received";
        return m;
      }
      double hit = -1.0;
      if (c.kind == CheckKind::kFailsafeWithinS) {
        for (const AttitudeSample& s : t.attitude) {
          if (s.t_s >= tf && s.t_s <= w.to && s.failsafe != 0) {
            hit = s.t_s;
            break;
          }
        }
      } else {
        for (const EscSample& s : t.esc) {
          if (s.t_s >= tf && s.t_s <= w.to && s.timed_out[static_cast<std::size_t>(c.motor - 1)]) {
            hit = s.t_s;
            break;
          }
        }
      }
      if (hit < 0.0) {
        m.value = w.to - tf;
        m.force_fail = true;
        m.note = c.kind == CheckKind::kFailsafeWithinS
                     ? "; no failsafe by the window's end"
                     : "; motor " + std::to_string(c.motor) + " never timed out in the window";
        return m;
      }
      m.value = hit - tf;
      return m;
    }
  }
  return {};
}

std::string metric_words(const CheckSpec& c) {
  const std::string axis = std::string(c.axis >= 0 ? std::string(" ") + kAxes[c.axis] : "") +
                           (c.source == CheckSpec::Source::kController ? " (controller's)" : "");
  switch (c.kind) {
    case CheckKind::kMaxAbsErrorDeg:
      return "max |e|" + axis + " [deg]";
    case CheckKind::kRmsErrorDeg:
      return "RMS e" + axis + " [deg]";
    case CheckKind::kOvershootPercent:
      return "overshoot" + axis + " [%]";
    case CheckKind::kSettlingTimeS:
      return "settling time" + axis + " [s]";
    case CheckKind::kSteadyStateErrorDeg:
      return "steady-state |e|" + axis + " [deg]";
    case CheckKind::kSaturationFraction:
      return "saturated ESC samples [fraction]";
    case CheckKind::kClosedLoopLatencyMs:
      return "closed-loop latency p99 [ms]";
    case CheckKind::kMaxAbsAltitudeErrorM:
      return "max |altitude error| [m]";
    case CheckKind::kNoFailsafe:
      return "failsafe seen [0/1]";
    case CheckKind::kFailsafeWithinS:
      return "fault to failsafe [s]";
    case CheckKind::kEscTimeoutWithinS:
      return "fault to ESC " + std::to_string(c.motor) + " timeout [s]";
    case CheckKind::kMaxTiltDeg:
      return "max tilt [deg]";
  }
  return "?";
}

}  // namespace

StepResult evaluate_step(const StepSpec& step, const StepTiming& timing,
                         const RunTelemetry& telemetry, std::vector<CheckVerdict>& verdicts) {
  StepResult r;
  r.name = step.name;
  r.start_s = timing.start_s;
  r.end_s = timing.start_s + step.duration_s;
  const Window whole{r.start_s, r.end_s};
  for (int a = 0; a < 3; ++a) {
    double worst = -1.0;
    for (const AttitudeSample& s : telemetry.attitude) {
      if (whole.contains(s.t_s)) worst = std::max(worst, std::abs(tracking_error_deg(s, a)));
    }
    r.metrics[std::string("max_abs_error_deg.") + kAxes[a]] = worst < 0.0 ? kNaN : worst;
    double seen = -1.0;  // as the flight controller sees it, where it reported its estimate
    for (const AttitudeSample& s : telemetry.attitude) {
      if (whole.contains(s.t_s) && s.has_controller_error) {
        seen = std::max(seen, std::abs(s.controller_error_deg[static_cast<std::size_t>(a)]));
      }
    }
    if (seen >= 0.0) r.metrics[std::string("max_abs_error_deg.") + kAxes[a] + ".controller"] = seen;
  }
  for (const CheckSpec& c : step.checks) {
    const Window w{timing.start_s + c.window_from_s, timing.start_s + c.window_to_s};
    const Measured m = measure(c, step, timing, telemetry, w);
    CheckVerdict v;
    v.step = step.name;
    v.name = c.name;
    v.metric = metric_words(c);
    v.value = m.value;
    v.limit = c.kind == CheckKind::kNoFailsafe ? 0.0 : c.limit;
    v.comparison = c.kind == CheckKind::kNoFailsafe ? "==" : "<=";
    if (!m.missing.empty()) {
      v.passed = false;
      v.message = "no data: " + m.missing;
    } else {
      v.passed =
          !m.force_fail && (c.kind == CheckKind::kNoFailsafe ? m.value == 0.0 : m.value <= c.limit);
      if (c.kind == CheckKind::kNoFailsafe) {
        v.message = m.value == 0.0 ? "no failsafe" : "failsafe" + m.note;
      } else {
        v.message =
            v.metric + " " + show(m.value) + (v.passed ? " <= " : " > ") + show(c.limit) + m.note;
        if (m.force_fail && m.value <= c.limit) {
          v.message = v.metric + " " + show(m.value) + m.note;
        }
      }
    }
    if (c.record_only) {
      // Recorded, not judged: the outcome (e.g. whether a hexarotor stayed controlled after a
      // rotor loss) is in the value and the message; the verdict cannot fail the run.
      v.message = std::string("recorded, not judged: ") + (v.passed ? "within" : "beyond") +
                  " the limit: " + v.message;
      v.comparison = "record";
      v.passed = true;
    }
    r.metrics[c.name] = m.value;
    verdicts.push_back(std::move(v));
  }
  return r;
}

}  // namespace hilbench::server::campaign
