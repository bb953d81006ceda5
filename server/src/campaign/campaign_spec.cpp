#include "hilbench/server/campaign/campaign_spec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/campaign/sweep.hpp"
#include "hilbench/server/campaign/yaml_reader.hpp"

namespace hilbench::server::campaign {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kAxes[] = {"pitch", "roll", "yaw"};
constexpr double kMaxStepS = 3600.0;

struct CheckName {
  CheckKind kind;
  const char* name;
  bool needs_axis;
};
constexpr CheckName kChecks[] = {
    {CheckKind::kMaxAbsErrorDeg, "max_abs_error_deg", true},
    {CheckKind::kRmsErrorDeg, "rms_error_deg", true},
    {CheckKind::kOvershootPercent, "overshoot_percent", true},
    {CheckKind::kSettlingTimeS, "settling_time_s", true},
    {CheckKind::kSteadyStateErrorDeg, "steady_state_error_deg", true},
    {CheckKind::kSaturationFraction, "saturation_fraction", false},
    {CheckKind::kClosedLoopLatencyMs, "closed_loop_latency_ms", false},
    {CheckKind::kMaxAbsAltitudeErrorM, "max_abs_altitude_error_m", false},
    {CheckKind::kNoFailsafe, "no_failsafe", false},
    {CheckKind::kFailsafeWithinS, "failsafe_within_s", false},
    {CheckKind::kEscTimeoutWithinS, "esc_timeout_within_s", false},
    {CheckKind::kMaxTiltDeg, "max_tilt_deg", false},
};

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

int axis_index(const std::string& name) {
  for (int a = 0; a < 3; ++a) {
    if (name == kAxes[a]) return a;
  }
  return -1;
}

class SpecReader {
 public:
  SpecReader(const std::string& path, const ConfigTree& base, const std::vector<std::string>& cli)
      : y_(path), base_(base), cli_(cli) {}

  CampaignSpec read();

 private:
  RunSpec run(const YAML::Node& node, const std::string& path, const CampaignSpec& c);
  SweepSpec sweep(const YAML::Node& node, const std::string& path);
  StepSpec step(const YAML::Node& node, const std::string& path);
  ReferenceShape shape(const YAML::Node& node, const std::string& path);
  FaultSpec fault(const YAML::Node& node, const std::string& path);
  CheckSpec check(const YAML::Node& node, const std::string& path, const StepSpec& step);
  void check_against_config(const CampaignSpec& c, const RunSpec& run);

  YamlReader y_;
  const ConfigTree& base_;
  const std::vector<std::string>& cli_;
};

CampaignSpec SpecReader::read() {
  const YAML::Node root = load_yaml_file(y_.file(), "campaign file");
  if (!root.IsMap()) {
    throw ConfigError(y_.file() + ":1: a campaign file is a map with 'campaign' and 'runs'");
  }
  y_.reject_unknown(root, {"campaign", "description", "defaults", "runs"}, "");
  CampaignSpec c;
  c.file = y_.file();
  c.name = y_.text(root, "campaign", "", true);
  if (!is_safe_name(c.name)) {
    throw ConfigError(y_.key_at(root, "campaign") +
                      ": campaign: the name must be 1-64 characters of a-z 0-9 _ -");
  }
  c.description = y_.text(root, "description", "");
  c.defaults = root["defaults"] ? root["defaults"] : YAML::Node(YAML::NodeType::Map);
  if (!c.defaults.IsMap()) {
    throw ConfigError(y_.key_at(root, "defaults") + ": defaults: expected a map of key: value");
  }
  const YAML::Node runs = root["runs"];
  if (!runs || !runs.IsSequence() || runs.size() == 0) {
    throw ConfigError(y_.key_at(root, "runs") + ": runs: expected a non-empty list of runs");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    RunSpec r = run(runs[i], index_path("runs", i), c);
    if (!names.insert(r.name).second) {
      y_.fail(runs[i], index_path("runs", i) + ".name", "run '" + r.name + "' appears twice");
    }
    c.runs.push_back(std::move(r));
  }
  for (const RunSpec& r : c.runs) check_against_config(c, r);
  return c;
}

RunSpec SpecReader::run(const YAML::Node& node, const std::string& path, const CampaignSpec&) {
  y_.require_map(node, path, "a map with a name");
  y_.reject_unknown(node, {"name", "description", "figure", "set", "seed", "sweep", "steps"}, path);
  RunSpec r;
  r.place = {y_.file(), y_.line_of(node)};
  r.name = y_.text(node, "name", path, true);
  if (!is_safe_name(r.name)) {
    y_.fail(node["name"], path + ".name",
            "'" + r.name + "' must be 1-64 characters of a-z 0-9 _ - (it names the run folder)");
  }
  r.description = y_.text(node, "description", path);
  r.figure = y_.text(node, "figure", path);
  r.set = node["set"] ? node["set"] : YAML::Node(YAML::NodeType::Map);
  if (!r.set.IsMap()) {
    throw ConfigError(y_.key_at(node, "set") + ": " + path + ".set: expected a map of key: value");
  }
  if (const auto seed = y_.number(node, "seed", path, 0, 9.0e15)) {
    if (*seed != std::floor(*seed))
      y_.fail(node["seed"], path + ".seed", "expected a whole number");
    r.seed = static_cast<std::uint64_t>(*seed);
  }
  if (node["sweep"]) r.sweep = sweep(node["sweep"], path + ".sweep");
  if (const YAML::Node steps = node["steps"]) {
    if (!steps.IsSequence() || steps.size() == 0) {
      y_.fail(steps, path + ".steps", "expected a non-empty list of steps");
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      StepSpec s = step(steps[i], index_path(path + ".steps", i));
      if (!names.insert(s.name).second) {
        y_.fail(steps[i], index_path(path + ".steps", i) + ".name",
                "step '" + s.name + "' appears twice in this run");
      }
      r.steps.push_back(std::move(s));
    }
  }
  return r;
}

SweepSpec SpecReader::sweep(const YAML::Node& node, const std::string& path) {
  y_.require_map(node, path, "a map with grid or monte_carlo");
  y_.reject_unknown(node, {"grid", "monte_carlo"}, path);
  if (node.size() != 1) y_.fail(node, path, "give exactly one of grid and monte_carlo");
  SweepSpec s;
  if (const YAML::Node grid = node["grid"]) {
    s.kind = SweepSpec::Kind::kGrid;
    y_.require_map(grid, path + ".grid", "a map of config key: [values]");
    for (const auto& item : grid) {
      const std::string where = path + ".grid." + item.first.Scalar();
      if (!item.second.IsSequence() || item.second.size() == 0) {
        y_.fail(item.second, where, "expected a non-empty list of numbers");
      }
      SweepParameter p;
      p.key = item.first.Scalar();
      for (std::size_t i = 0; i < item.second.size(); ++i) {
        p.values.push_back(y_.number_node(item.second[i], index_path(where, i), -kInf, kInf));
      }
      s.parameters.push_back(std::move(p));
    }
    if (s.parameters.empty()) y_.fail(grid, path + ".grid", "names no parameter");
  } else {
    const YAML::Node mc = node["monte_carlo"];
    const std::string where = path + ".monte_carlo";
    s.kind = SweepSpec::Kind::kMonteCarlo;
    y_.require_map(mc, where, "a map with samples, seed and parameters");
    y_.reject_unknown(mc, {"samples", "seed", "parameters"}, where);
    const double samples = *y_.number(mc, "samples", where, 1, kMaxSweepRuns, true);
    if (samples != std::floor(samples))
      y_.fail(mc["samples"], where + ".samples", "expected a whole number");
    s.samples = static_cast<int>(samples);
    const double seed = *y_.number(mc, "seed", where, 0, 9.0e15, true);
    if (seed != std::floor(seed)) y_.fail(mc["seed"], where + ".seed", "expected a whole number");
    s.seed = static_cast<std::uint64_t>(seed);
    const YAML::Node params = mc["parameters"];
    if (!params || !params.IsMap() || params.size() == 0) {
      throw ConfigError(y_.key_at(mc, "parameters") + ": " + where +
                        ".parameters: expected a map of config key: {uniform: [low, high]}");
    }
    for (const auto& item : params) {
      const std::string pw = where + ".parameters." + item.first.Scalar();
      y_.require_map(item.second, pw, "{uniform: [low, high]}");
      y_.reject_unknown(item.second, {"uniform"}, pw);
      const YAML::Node u = item.second["uniform"];
      if (!u || !u.IsSequence() || u.size() != 2)
        y_.fail(item.second, pw, "expected uniform: [low, high]");
      SweepParameter p;
      p.key = item.first.Scalar();
      p.low = y_.number_node(u[0], pw + ".uniform[0]", -kInf, kInf);
      p.high = y_.number_node(u[1], pw + ".uniform[1]", -kInf, kInf);
      if (!(p.low <= p.high)) y_.fail(u, pw + ".uniform", "low must not exceed high");
      s.parameters.push_back(std::move(p));
    }
  }
  if (sweep_size(s) > kMaxSweepRuns) {
    y_.fail(node, path,
            std::to_string(sweep_size(s)) + " combinations; at most " +
                std::to_string(kMaxSweepRuns) + " runs per sweep");
  }
  return s;
}

StepSpec SpecReader::step(const YAML::Node& node, const std::string& path) {
  y_.require_map(node, path, "a map with name and duration_s");
  y_.reject_unknown(
      node, {"name", "duration_s", "reference", "disturbance", "perturbation", "faults", "checks"},
      path);
  StepSpec s;
  s.place = {y_.file(), y_.line_of(node)};
  s.name = y_.text(node, "name", path, true);
  if (!is_safe_name(s.name))
    y_.fail(node["name"], path + ".name", "must be 1-64 characters of a-z 0-9 _ -");
  s.duration_s = *y_.number(node, "duration_s", path, 0.001, kMaxStepS, true);
  s.reference.altitude_m = -1.0;
  if (const YAML::Node ref = node["reference"]) {
    const std::string where = path + ".reference";
    y_.require_map(ref, where, "a map of pitch, roll, yaw, altitude_m");
    y_.reject_unknown(ref, {"pitch", "roll", "yaw", "altitude_m"}, where);
    s.has_reference = true;
    for (int a = 0; a < 3; ++a) {
      if (const YAML::Node axis = ref[kAxes[a]])
        s.reference.axes[a] = shape(axis, where + "." + kAxes[a]);
    }
    if (const auto alt = y_.number(ref, "altitude_m", where, 0, 500)) s.reference.altitude_m = *alt;
  }
  if (const YAML::Node dist = node["disturbance"]) {
    const std::string where = path + ".disturbance";
    y_.require_map(dist, where, "a map of pitch, roll, yaw");
    y_.reject_unknown(dist, {"pitch", "roll", "yaw"}, where);
    for (int a = 0; a < 3; ++a) {
      const YAML::Node d = dist[kAxes[a]];
      if (!d) continue;
      const std::string w = where + "." + kAxes[a];
      y_.require_map(d, w, "{amplitude_rad_s2, frequency_rad_s, phase_rad}");
      y_.reject_unknown(d, {"amplitude_rad_s2", "frequency_rad_s", "phase_rad"}, w);
      SineDisturbanceSpec sd;
      sd.amplitude_rad_s2 = *y_.number(d, "amplitude_rad_s2", w, -1e4, 1e4, true);
      sd.frequency_rad_s = y_.number(d, "frequency_rad_s", w, 0, 1e4).value_or(0.0);
      sd.phase_rad = y_.number(d, "phase_rad", w, -100, 100).value_or(0.0);
      s.disturbance[a] = sd;
    }
  }
  if (const YAML::Node pert = node["perturbation"]) {
    const std::string where = path + ".perturbation";
    y_.require_map(pert, where, "a map of key under perturbation.: value");
    for (const auto& item : pert) {
      const std::string key = item.first.Scalar();
      if (s.perturbation.count(key) != 0) y_.fail(item.first, where + "." + key, "appears twice");
      s.perturbation[key] = y_.number_node(item.second, where + "." + key, -kInf, kInf);
    }
  }
  if (const YAML::Node faults = node["faults"]) {
    if (!faults.IsSequence()) y_.fail(faults, path + ".faults", "expected a list of faults");
    for (std::size_t i = 0; i < faults.size(); ++i) {
      FaultSpec f = fault(faults[i], index_path(path + ".faults", i));
      if (f.at_s >= s.duration_s) {
        y_.fail(faults[i], index_path(path + ".faults", i) + ".at_s",
                "is not before the step's end (duration_s " + std::to_string(s.duration_s) + ")");
      }
      s.faults.push_back(std::move(f));
    }
  }
  if (const YAML::Node checks = node["checks"]) {
    if (!checks.IsSequence()) y_.fail(checks, path + ".checks", "expected a list of checks");
    std::set<std::string> names;
    for (std::size_t i = 0; i < checks.size(); ++i) {
      CheckSpec c = check(checks[i], index_path(path + ".checks", i), s);
      if (!names.insert(c.name).second) {
        y_.fail(checks[i], index_path(path + ".checks", i),
                "a check named '" + c.name + "' is already in this step (give it a name)");
      }
      s.checks.push_back(std::move(c));
    }
  }
  return s;
}

ReferenceShape SpecReader::shape(const YAML::Node& node, const std::string& path) {
  ReferenceShape s;
  if (node.IsScalar()) {  // a bare number: hold that angle
    s.offset_deg = y_.number_node(node, path, -180, 180);
    return s;
  }
  y_.require_map(node, path,
                 "a number (hold) or one of {hold|step|ramp|sine|square|chirp|script: ...}");
  if (node.size() != 1) y_.fail(node, path, "give exactly one shape");
  const std::string kind = node.begin()->first.Scalar();
  const YAML::Node p = node.begin()->second;
  const std::string where = path + "." + kind;
  if (kind == "script") {
    s.kind = ShapeKind::kScript;
    if (!p.IsSequence() || p.size() == 0 || p.size() > kMaxScriptPoints) {
      y_.fail(p, where,
              "expected 1.." + std::to_string(kMaxScriptPoints) + " points [time_s, deg]");
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::string pw = index_path(where, i);
      if (!p[i].IsSequence() || p[i].size() != 2) y_.fail(p[i], pw, "expected [time_s, deg]");
      s.script_time_s[i] = y_.number_node(p[i][0], pw + "[0]", 0, kMaxStepS);
      s.script_deg[i] = y_.number_node(p[i][1], pw + "[1]", -180, 180);
      if (i > 0 && s.script_time_s[i] <= s.script_time_s[i - 1])
        y_.fail(p[i], pw, "times must increase");
    }
    s.script_points = p.size();
    return s;
  }
  struct Kind {
    const char* name;
    ShapeKind kind;
  };
  constexpr Kind kinds[] = {{"hold", ShapeKind::kHold},     {"step", ShapeKind::kStep},
                            {"ramp", ShapeKind::kRamp},     {"sine", ShapeKind::kSine},
                            {"square", ShapeKind::kSquare}, {"chirp", ShapeKind::kChirp}};
  bool known = false;
  for (const Kind& k : kinds) {
    if (kind == k.name) {
      s.kind = k.kind;
      known = true;
    }
  }
  if (!known)
    y_.fail(node, where, "unknown reference shape (hold, step, ramp, sine, square, chirp, script)");
  y_.require_map(p, where, "a map of the shape's parameters");
  switch (s.kind) {
    case ShapeKind::kHold:
      y_.reject_unknown(p, {"offset_deg"}, where);
      break;
    case ShapeKind::kStep:
      y_.reject_unknown(p, {"offset_deg", "amplitude_deg", "at_s"}, where);
      break;
    case ShapeKind::kRamp:
      y_.reject_unknown(p, {"offset_deg", "amplitude_deg", "at_s", "ramp_time_s"}, where);
      break;
    case ShapeKind::kSine:
    case ShapeKind::kSquare:
      y_.reject_unknown(p, {"offset_deg", "amplitude_deg", "frequency_hz", "phase_rad"}, where);
      break;
    default:
      y_.reject_unknown(
          p, {"offset_deg", "amplitude_deg", "frequency_hz", "frequency_end_hz", "sweep_time_s"},
          where);
  }
  const bool periodic =
      s.kind == ShapeKind::kSine || s.kind == ShapeKind::kSquare || s.kind == ShapeKind::kChirp;
  s.offset_deg = y_.number(p, "offset_deg", where, -180, 180).value_or(0.0);
  if (s.kind != ShapeKind::kHold)
    s.amplitude_deg = *y_.number(p, "amplitude_deg", where, -180, 180, true);
  s.at_s = y_.number(p, "at_s", where, 0, kMaxStepS).value_or(0.0);
  s.ramp_time_s =
      y_.number(p, "ramp_time_s", where, 1e-3, kMaxStepS, s.kind == ShapeKind::kRamp).value_or(1.0);
  if (periodic) s.frequency_hz = *y_.number(p, "frequency_hz", where, 0, 100, true);
  s.phase_rad = y_.number(p, "phase_rad", where, -100, 100).value_or(0.0);
  if (s.kind == ShapeKind::kChirp) {
    s.frequency_end_hz = *y_.number(p, "frequency_end_hz", where, 0, 100, true);
    s.sweep_time_s = *y_.number(p, "sweep_time_s", where, 1e-3, kMaxStepS, true);
  }
  return s;
}

FaultSpec SpecReader::fault(const YAML::Node& node, const std::string& path) {
  y_.require_map(node, path, "a map with fault, at_s and the fault's parameters");
  FaultSpec f;
  f.place = {y_.file(), y_.line_of(node)};
  const std::string name = y_.text(node, "fault", path, true);
  const std::optional<FaultKind> kind = fault_kind_from_name(name);
  if (!kind) {
    std::string list;
    for (const FaultInfo& i : fault_catalog())
      list += (list.empty() ? "" : ", ") + std::string(i.name);
    y_.fail(node["fault"], path + ".fault", "unknown fault '" + name + "' (known: " + list + ")");
  }
  f.kind = *kind;
  const FaultInfo& info = fault_info(f.kind);
  std::set<std::string> allowed = {"fault", "at_s", "duration_s"};
  if (info.takes_target) allowed.insert("target");
  for (const FaultParameter& p : info.parameters) allowed.insert(std::string(p.name));
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (allowed.count(key) == 0) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      y_.fail(item.first, path + "." + key,
              "not a field of fault " + name + " (expected one of " + list + ")");
    }
  }
  f.at_s = y_.number(node, "at_s", path, 0, kMaxStepS).value_or(0.0);
  f.duration_s = y_.number(node, "duration_s", path, 0.001, kMaxStepS);
  for (std::size_t i = 0; i < info.parameters.size(); ++i) {
    const FaultParameter& p = info.parameters[i];
    const std::string key(p.name);
    const bool required = std::isnan(p.default_value);
    f.values[i] =
        y_.number(node, key.c_str(), path, p.min, p.max, required).value_or(p.default_value);
    if (p.integer && f.values[i] != std::floor(f.values[i])) {
      y_.fail(node[key], path + "." + key, "expected a whole number");
    }
  }
  if (info.takes_target) {
    f.target = y_.text(node, "target", path);
    if (f.target.empty()) f.target = "all";
    const std::string why = check_fault_target(f.target);
    if (!why.empty()) y_.fail(node["target"] ? node["target"] : node, path + ".target", why);
  }
  return f;
}

CheckSpec SpecReader::check(const YAML::Node& node, const std::string& path, const StepSpec& step) {
  y_.require_map(node, path, "a map with check and limit");
  CheckSpec c;
  c.place = {y_.file(), y_.line_of(node)};
  const std::string kind = y_.text(node, "check", path, true);
  const CheckName* info = nullptr;
  for (const CheckName& k : kChecks) {
    if (kind == k.name) info = &k;
  }
  if (info == nullptr) {
    std::string list;
    for (const CheckName& k : kChecks) list += (list.empty() ? "" : ", ") + std::string(k.name);
    y_.fail(node["check"], path + ".check", "unknown check '" + kind + "' (known: " + list + ")");
  }
  c.kind = info->kind;
  std::vector<const char*> allowed = {"check", "name", "window_s", "record_only"};
  if (info->needs_axis) allowed.push_back("axis");
  if (c.kind != CheckKind::kNoFailsafe) allowed.push_back("limit");
  if (c.kind == CheckKind::kSettlingTimeS) allowed.push_back("band_deg");
  if (c.kind == CheckKind::kSteadyStateErrorDeg) allowed.push_back("last_s");
  if (c.kind == CheckKind::kEscTimeoutWithinS) allowed.push_back("motor");
  const bool angle_check = info->needs_axis || c.kind == CheckKind::kMaxTiltDeg;
  if (angle_check) allowed.push_back("source");
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
        allowed.end()) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      y_.fail(item.first, path + "." + key,
              "not a field of check " + kind + " (expected one of " + list + ")");
    }
  }
  std::string name = kind;
  if (info->needs_axis) {
    const std::string axis = y_.text(node, "axis", path, true);
    c.axis = axis_index(axis);
    if (c.axis < 0)
      y_.fail(node["axis"], path + ".axis", "'" + axis + "' is not pitch, roll or yaw");
    name += "." + axis;
  }
  if (c.kind == CheckKind::kEscTimeoutWithinS) {
    const double m = *y_.number(node, "motor", path, 1, 6, true);
    if (m != std::floor(m)) y_.fail(node["motor"], path + ".motor", "expected a whole number");
    c.motor = static_cast<int>(m);
    name += ".motor" + std::to_string(c.motor);
  }
  if (c.kind != CheckKind::kNoFailsafe) c.limit = *y_.number(node, "limit", path, 0, 1e9, true);
  if (c.kind == CheckKind::kSaturationFraction && c.limit > 1.0) {
    y_.fail(node["limit"], path + ".limit", "a fraction is at most 1");
  }
  c.window_to_s = step.duration_s;
  if (const YAML::Node w = node["window_s"]) {
    if (!w.IsSequence() || w.size() != 2) y_.fail(w, path + ".window_s", "expected [from_s, to_s]");
    c.window_from_s = y_.number_node(w[0], path + ".window_s[0]", 0, step.duration_s);
    c.window_to_s = y_.number_node(w[1], path + ".window_s[1]", 0, step.duration_s);
    if (!(c.window_from_s < c.window_to_s))
      y_.fail(w, path + ".window_s", "from_s must be before to_s");
  }
  c.band_deg = y_.number(node, "band_deg", path, 1e-6, 180, c.kind == CheckKind::kSettlingTimeS)
                   .value_or(0.0);
  c.last_s = y_.number(node, "last_s", path, 1e-3, kMaxStepS).value_or(1.0);
  c.record_only = y_.boolean(node, "record_only", path, false);
  const std::string source = y_.text(node, "source", path);
  if (source == "controller") {
    c.source = CheckSpec::Source::kController;
  } else if (!source.empty() && source != "truth") {
    y_.fail(node["source"], path + ".source", "'" + source + "' is not truth or controller");
  }
  const bool needs_step =
      c.kind == CheckKind::kOvershootPercent || c.kind == CheckKind::kSettlingTimeS;
  if (needs_step &&
      step.reference.axes[static_cast<std::size_t>(c.axis)].kind != ShapeKind::kStep) {
    y_.fail(node, path, kind + " needs a step reference on " + kAxes[c.axis] + " in this step");
  }
  const bool needs_fault =
      c.kind == CheckKind::kFailsafeWithinS || c.kind == CheckKind::kEscTimeoutWithinS;
  if (needs_fault && step.faults.empty()) {
    y_.fail(node, path, kind + " counts from the step's first fault; this step injects none");
  }
  c.name = y_.text(node, "name", path);
  if (c.name.empty()) c.name = name;
  return c;
}

// Every run's configuration, each of its sweep's corners, its step perturbations and its
// references against the schema and the stick range.
void SpecReader::check_against_config(const CampaignSpec& c, const RunSpec& run) {
  const std::string where = "run '" + run.name + "' (" + run.place.describe() + ")";
  ConfigTree tree = base_;
  tree.merge_node(c.defaults, c.file);
  tree.merge_node(run.set, c.file);
  BenchConfig config;
  try {
    ConfigTree t = tree;
    for (const std::string& a : cli_) t.apply_assignment(a);
    config = build_bench_config(t);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) + " (in " + where + ")");
  }
  for (const SweepParameter& p : run.sweep.parameters) {
    std::vector<double> corners = p.values;
    if (run.sweep.kind == SweepSpec::Kind::kMonteCarlo) corners = {p.low, p.high};
    for (double v : corners) {
      try {
        ConfigTree t = tree;
        std::ostringstream a;
        a.precision(17);
        a << p.key << "=" << v;
        t.apply_assignment(a.str(), where + " sweep");
        for (const std::string& cl : cli_) t.apply_assignment(cl);
        (void)build_bench_config(t);
      } catch (const ConfigError& e) {
        throw ConfigError(std::string(e.what()) + " (sweep of " + where + ")");
      }
    }
  }
  const double limits[] = {config.can.rc_max_tilt_deg, config.can.rc_max_tilt_deg,
                           config.can.rc_max_yaw_deg};
  for (const StepSpec& s : run.steps) {
    for (const auto& [key, value] : s.perturbation) {
      try {
        ConfigTree t = tree;
        std::ostringstream a;
        a.precision(17);
        a << "perturbation." << key << "=" << value;
        t.apply_assignment(a.str(), s.place.describe() + " step '" + s.name + "'");
        (void)build_bench_config(t);
      } catch (const ConfigError& e) {
        throw ConfigError(std::string(e.what()) + " (in " + where + ")");
      }
    }
    for (int a = 0; a < 3; ++a) {
      const ReferenceShape& sh = s.reference.axes[static_cast<std::size_t>(a)];
      double peak = std::abs(sh.offset_deg) + std::abs(sh.amplitude_deg);
      for (std::size_t i = 0; i < sh.script_points; ++i)
        peak = std::max(peak, std::abs(sh.script_deg[i]));
      if (peak > limits[a]) {
        throw ConfigError(s.place.describe() + ": " + run.name + "." + s.name + ".reference." +
                          kAxes[a] + ": reaches " + std::to_string(peak) +
                          " deg, beyond the stick range +/-" + std::to_string(limits[a]) +
                          " deg (can.rc_max_" + (a == 2 ? "yaw" : "tilt") + "_deg)");
      }
    }
    if (s.has_reference && encode_step_reference(s.reference).empty()) {
      throw ConfigError(s.place.describe() + ": " + run.name + "." + s.name +
                        ".reference: too long to send in one command (fewer script points)");
    }
  }
}

}  // namespace

double RunSpec::duration_s() const {
  double d = 0.0;
  for (const StepSpec& s : steps) d += s.duration_s;
  return d;
}

const char* check_kind_name(CheckKind kind) {
  for (const CheckName& k : kChecks) {
    if (k.kind == kind) return k.name;
  }
  return "?";
}

CampaignSpec load_campaign_spec(const std::string& path, const ConfigTree& base,
                                const std::vector<std::string>& cli_assignments) {
  return SpecReader(path, base, cli_assignments).read();
}

}  // namespace hilbench::server::campaign
