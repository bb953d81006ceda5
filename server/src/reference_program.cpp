#include "hilbench/server/reference_program.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hilbench/server/reference_signal.hpp"
#include "run_recorder.hpp"

namespace hilbench::server {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

}  // namespace

void Mission::add(double time_s, std::array<double, 3> angle_deg, double altitude_m, bool armed,
                  std::string_view phase) {
  if (count == points.size()) {
    throw std::invalid_argument("a mission holds at most " + std::to_string(points.size()) +
                                " waypoints");
  }
  if (!std::isfinite(time_s) || (count > 0 && time_s <= points[count - 1].time_s) ||
      (count == 0 && time_s != 0.0)) {
    throw std::invalid_argument("mission waypoint " + std::to_string(count) + " at " +
                                std::to_string(time_s) + " s: times must start at 0 and increase");
  }
  MissionWaypoint& w = points[count++];
  w.time_s = time_s;
  w.angle_deg = angle_deg;
  w.altitude_m = altitude_m;
  w.armed = armed;
  const std::size_t n = std::min(phase.size(), w.phase.size() - 1);
  std::copy_n(phase.begin(), n, w.phase.begin());
  w.phase[n] = '\0';
}

Mission default_mission(double hover_altitude_m, double step_deg) {
  constexpr double kClimb_m_s = 0.5;
  constexpr double kDescent_m_s = 0.4;
  const double climb_s = hover_altitude_m / kClimb_m_s;
  const double descent_s = hover_altitude_m / kDescent_m_s;
  const double h = hover_altitude_m;
  Mission m;
  double t = 0.0;
  m.add(t, {0, 0, 0}, 0.0, true, "spin-up");
  m.add(t += 1.0, {0, 0, 0}, 0.0, true, "takeoff");
  m.add(t += climb_s, {0, 0, 0}, h, true, "hover");
  m.add(t += 4.0, {step_deg, 0, 0}, h, true, "pitch-step");
  m.add(t += 2.0, {0, 0, 0}, h, true, "pitch-back");
  m.add(t += 3.0, {0, step_deg, 0}, h, true, "roll-step");
  m.add(t += 2.0, {0, 0, 0}, h, true, "roll-back");
  m.add(t += 3.0, {0, 0, step_deg}, h, true, "yaw-step");
  m.add(t += 2.0, {0, 0, 0}, h, true, "yaw-back");
  m.add(t += 3.0, {0, 0, 0}, h, true, "land");
  m.add(t += descent_s, {0, 0, 0}, 0.0, true, "landed");
  m.add(t += 2.0, {0, 0, 0}, 0.0, false, "disarmed");
  return m;
}

ReferenceProgram ReferenceProgram::hold(std::array<double, 3> angle_deg, double altitude_m) {
  ReferenceProgram p;
  p.mode_ = ReferenceMode::kHold;
  p.hold_deg_ = angle_deg;
  p.hold_altitude_m_ = altitude_m;
  return p;
}

ReferenceProgram ReferenceProgram::mission(const Mission& mission, double start_time_s) {
  if (mission.count == 0) throw std::invalid_argument("the mission has no waypoints");
  ReferenceProgram p;
  p.mode_ = ReferenceMode::kMission;
  p.mission_ = mission;
  p.start_s_ = start_time_s;
  return p;
}

ReferenceProgram ReferenceProgram::step_program(const StepReference& reference, double start_time_s,
                                                double previous_altitude_m) {
  ReferenceProgram p;
  p.mode_ = ReferenceMode::kStepProgram;
  p.step_ = reference;
  p.start_s_ = start_time_s;
  p.hold_altitude_m_ = reference.altitude_m >= 0.0 ? reference.altitude_m : previous_altitude_m;
  return p;
}

PilotSetpoint ReferenceProgram::at(const BenchConfig& config, double time_s) const {
  PilotSetpoint s;
  s.armed = armed_;
  switch (mode_) {
    case ReferenceMode::kConfigSignals:
      s.attitude = attitude_reference(config.reference, time_s);
      s.altitude_m = altitude_reference_m(config, time_s, s.climb_rate_m_s);
      break;
    case ReferenceMode::kHold:
      for (int i = 0; i < 3; ++i) s.attitude.angle_rad[i] = kRadPerDeg * hold_deg_[i];
      s.altitude_m = hold_altitude_m_;
      break;
    case ReferenceMode::kStepProgram: {
      const double t = std::max(0.0, time_s - start_s_);
      for (int i = 0; i < 3; ++i) {
        const ShapeValue v = evaluate(step_.axes[static_cast<std::size_t>(i)], t);
        s.attitude.angle_rad[i] = kRadPerDeg * v.value_deg;
        s.attitude.rate_rad_s[i] = kRadPerDeg * v.rate_deg_s;
      }
      s.altitude_m = hold_altitude_m_;
      break;
    }
    case ReferenceMode::kMission: {
      const double t = std::max(0.0, time_s - start_s_);
      std::size_t k = 0;
      while (k + 1 < mission_.count && mission_.points[k + 1].time_s <= t) ++k;
      const MissionWaypoint& w = mission_.points[k];
      for (int i = 0; i < 3; ++i) s.attitude.angle_rad[i] = kRadPerDeg * w.angle_deg[i];
      s.altitude_m = w.altitude_m;
      if (k + 1 < mission_.count) {
        const MissionWaypoint& next = mission_.points[k + 1];
        const double slope = (next.altitude_m - w.altitude_m) / (next.time_s - w.time_s);
        s.altitude_m += slope * (t - w.time_s);
        s.climb_rate_m_s = slope;
      }
      s.armed = armed_ && w.armed;
      s.phase = static_cast<int>(k);
      break;
    }
  }
  return s;
}

}  // namespace hilbench::server
