#include "hilbench/server/reference_shape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace hilbench::server {
namespace {

constexpr double kTwoPi = 6.283185307179586;

struct KindName {
  ShapeKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {{ShapeKind::kHold, "hold"},     {ShapeKind::kStep, "step"},
                                   {ShapeKind::kRamp, "ramp"},     {ShapeKind::kSine, "sine"},
                                   {ShapeKind::kSquare, "square"}, {ShapeKind::kChirp, "chirp"},
                                   {ShapeKind::kScript, "script"}};

// The fields each kind carries in the text form, in order.
std::vector<double*> fields(ReferenceShape& s) {
  switch (s.kind) {
    case ShapeKind::kHold:
      return {&s.offset_deg};
    case ShapeKind::kStep:
      return {&s.offset_deg, &s.amplitude_deg, &s.at_s};
    case ShapeKind::kRamp:
      return {&s.offset_deg, &s.amplitude_deg, &s.at_s, &s.ramp_time_s};
    case ShapeKind::kSine:
    case ShapeKind::kSquare:
      return {&s.offset_deg, &s.amplitude_deg, &s.frequency_hz, &s.phase_rad};
    case ShapeKind::kChirp:
      return {&s.offset_deg, &s.amplitude_deg, &s.frequency_hz, &s.frequency_end_hz,
              &s.sweep_time_s};
    case ShapeKind::kScript:
      return {};
  }
  return {};
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

double parse_number(std::string_view text, std::string_view where) {
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(where) + ": '" + s + "' is not a number");
  }
  return v;
}

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? text.npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

}  // namespace

const char* shape_kind_name(ShapeKind kind) {
  for (const KindName& k : kKindNames) {
    if (k.kind == kind) return k.name;
  }
  return "?";
}

ShapeValue evaluate(const ReferenceShape& s, double t) {
  ShapeValue out;
  switch (s.kind) {
    case ShapeKind::kHold:
      out.value_deg = s.offset_deg;
      break;
    case ShapeKind::kStep:
      out.value_deg = s.offset_deg + (t >= s.at_s ? s.amplitude_deg : 0.0);
      break;
    case ShapeKind::kRamp: {
      const double x = (t - s.at_s) / s.ramp_time_s;
      out.value_deg = s.offset_deg + s.amplitude_deg * std::clamp(x, 0.0, 1.0);
      out.rate_deg_s = x > 0.0 && x < 1.0 ? s.amplitude_deg / s.ramp_time_s : 0.0;
      break;
    }
    case ShapeKind::kSine: {
      const double w = kTwoPi * s.frequency_hz;
      out.value_deg = s.offset_deg + s.amplitude_deg * std::sin(w * t + s.phase_rad);
      out.rate_deg_s = s.amplitude_deg * w * std::cos(w * t + s.phase_rad);
      break;
    }
    case ShapeKind::kSquare: {
      const double v = std::sin(kTwoPi * s.frequency_hz * t + s.phase_rad);
      out.value_deg = s.offset_deg + (v >= 0.0 ? s.amplitude_deg : -s.amplitude_deg);
      break;
    }
    case ShapeKind::kChirp: {
      const double T = s.sweep_time_s;
      const double k = (s.frequency_end_hz - s.frequency_hz) / T;  // Hz per second
      double phase = 0.0, frequency = 0.0;
      if (t <= T) {
        phase = kTwoPi * (s.frequency_hz * t + 0.5 * k * t * t);
        frequency = s.frequency_hz + k * t;
      } else {
        phase = kTwoPi * (s.frequency_hz * T + 0.5 * k * T * T + s.frequency_end_hz * (t - T));
        frequency = s.frequency_end_hz;
      }
      out.value_deg = s.offset_deg + s.amplitude_deg * std::sin(phase);
      out.rate_deg_s = s.amplitude_deg * kTwoPi * frequency * std::cos(phase);
      break;
    }
    case ShapeKind::kScript: {
      if (s.script_points == 0) break;
      out.value_deg = s.script_deg[0];
      for (std::size_t i = 0; i < s.script_points && s.script_time_s[i] <= t; ++i) {
        out.value_deg = s.script_deg[i];
      }
      break;
    }
  }
  return out;
}

std::string encode_step_reference(const StepReference& reference, std::size_t max_chars) {
  std::string text;
  for (std::size_t a = 0; a < 3; ++a) {
    ReferenceShape s = reference.axes[a];
    text += shape_kind_name(s.kind);
    text += ':';
    if (s.kind == ShapeKind::kScript) {
      for (std::size_t i = 0; i < s.script_points; ++i) {
        if (i > 0) text += ',';
        text += number(s.script_time_s[i]);
        text += ',';
        text += number(s.script_deg[i]);
      }
    } else {
      const std::vector<double*> f = fields(s);
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (i > 0) text += ',';
        text += number(*f[i]);
      }
    }
    text += ';';
  }
  text += "alt=";
  text += number(reference.altitude_m);
  return text.size() <= max_chars ? text : std::string();
}

StepReference decode_step_reference(std::string_view text) {
  static const char* kAxes[] = {"pitch", "roll", "yaw"};
  const std::vector<std::string_view> parts = split(text, ';');
  if (parts.size() != 4) {
    throw std::invalid_argument("reference text: expected 'pitch;roll;yaw;alt=M', got " +
                                std::to_string(parts.size()) + " parts");
  }
  StepReference r;
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string where = std::string("reference ") + kAxes[a];
    const std::size_t colon = parts[a].find(':');
    if (colon == std::string_view::npos)
      throw std::invalid_argument(where + ": expected kind:values");
    const std::string_view kind = parts[a].substr(0, colon);
    ReferenceShape s;
    bool known = false;
    for (const KindName& k : kKindNames) {
      if (kind == k.name) {
        s.kind = k.kind;
        known = true;
      }
    }
    if (!known) throw std::invalid_argument(where + ": unknown shape '" + std::string(kind) + "'");
    const std::string_view values = parts[a].substr(colon + 1);
    const std::vector<std::string_view> numbers =
        values.empty() ? std::vector<std::string_view>{} : split(values, ',');
    if (s.kind == ShapeKind::kScript) {
      if (numbers.size() % 2 != 0 || numbers.empty() || numbers.size() / 2 > kMaxScriptPoints) {
        throw std::invalid_argument(where + ": a script is 1.." + std::to_string(kMaxScriptPoints) +
                                    " pairs time,deg");
      }
      s.script_points = numbers.size() / 2;
      for (std::size_t i = 0; i < s.script_points; ++i) {
        s.script_time_s[i] = parse_number(numbers[2 * i], where);
        s.script_deg[i] = parse_number(numbers[2 * i + 1], where);
        if (i > 0 && s.script_time_s[i] <= s.script_time_s[i - 1]) {
          throw std::invalid_argument(where + ": script times must increase");
        }
      }
    } else {
      const std::vector<double*> f = fields(s);
      if (numbers.size() != f.size()) {
        throw std::invalid_argument(where + ": " + std::string(kind) + " takes " +
                                    std::to_string(f.size()) + " values, got " +
                                    std::to_string(numbers.size()));
      }
      for (std::size_t i = 0; i < f.size(); ++i) *f[i] = parse_number(numbers[i], where);
      if (s.kind == ShapeKind::kRamp && !(s.ramp_time_s > 0.0))
        throw std::invalid_argument(where + ": ramp_time_s must be > 0");
      if (s.kind == ShapeKind::kChirp && !(s.sweep_time_s > 0.0))
        throw std::invalid_argument(where + ": sweep_time_s must be > 0");
    }
    r.axes[a] = s;
  }
  if (!parts[3].starts_with("alt="))
    throw std::invalid_argument("reference text: expected alt=M last");
  r.altitude_m = parse_number(parts[3].substr(4), "reference altitude");
  return r;
}

}  // namespace hilbench::server
