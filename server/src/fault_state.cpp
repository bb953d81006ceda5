#include "hilbench/server/fault_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hilbench::server {
namespace {

// Distinct streams from the bench's seed, so that the plant's own sensor noise (seeded from the
// same seed) and the two fault sources never share a sequence.
constexpr std::uint64_t kSensorStream = 0x6661756C74494D55ULL;  // "faultIMU"
constexpr std::uint64_t kCanStream = 0x6661756C7443414EULL;     // "faultCAN"

int motor_index(const FaultCommand& c) { return static_cast<int>(c.values[0]) - 1; }

}  // namespace

FaultState::FaultState(std::uint64_t seed)
    : sensor_random_(plant::seed_random(seed ^ kSensorStream)),
      can_random_(plant::seed_random(seed ^ kCanStream)) {}

bool FaultState::any_active() const {
  return std::any_of(active_.begin(), active_.end(), [](bool a) { return a; });
}

void FaultState::inject(const FaultCommand& c, std::int64_t now_ns) {
  const std::size_t i = index(c.kind);
  active_[i] = true;
  commands_[i] = c;
  const int k = motor_index(c);
  const bool motor_ok = k >= 0 && k < kFaultMotorCount;
  const auto m = static_cast<std::size_t>(motor_ok ? k : 0);
  switch (c.kind) {
    case FaultKind::kMotorLoss:
      if (motor_ok) thrust_fraction_[m] = std::clamp(c.values[1], 0.0, 1.0);
      break;
    case FaultKind::kMotorStuck:
      if (motor_ok) stuck_[m] = true;
      break;
    case FaultKind::kEscError:
      if (motor_ok) errors_[m] = true;
      break;
    case FaultKind::kEscSilent:
      if (motor_ok) silent_[m] = true;
      break;
    case FaultKind::kImuFrozen:
      frozen_ = last_sent_;
      break;
    case FaultKind::kBusOff:
      bus_off_until_ns_ = now_ns + std::llround(c.values[0] * 1e9);
      break;
    case FaultKind::kFcRestart:
    case FaultKind::kFcOverrun:
      active_[i] = false;  // one-shot: the bench sends its request in this tick, and that is all
      break;
    default:
      break;
  }
}

std::uint8_t FaultState::babbling_priority() const {
  const double p = commands_[index(FaultKind::kBabblingNode)].values[1];
  return static_cast<std::uint8_t>(std::clamp(std::lround(p), 0L, 31L));
}

bool FaultState::clear(FaultKind kind) {
  const std::size_t i = index(kind);
  const bool was = active_[i];
  active_[i] = false;
  switch (kind) {
    case FaultKind::kMotorLoss:
      thrust_fraction_.fill(1.0);
      break;
    case FaultKind::kMotorStuck:
      stuck_.fill(false);
      break;
    case FaultKind::kEscError:
      errors_.fill(false);
      break;
    case FaultKind::kEscSilent:
      silent_.fill(false);
      break;
    default:
      break;
  }
  return was;
}

bool FaultState::clear_all() {
  bool any = false;
  for (std::size_t i = 0; i < kKinds; ++i) any = clear(static_cast<FaultKind>(i)) || any;
  return any;
}

bool FaultState::advance(std::int64_t now_ns) {
  now_ns_ = now_ns;
  if (active(FaultKind::kBusOff) && now_ns >= bus_off_until_ns_) {
    active_[index(FaultKind::kBusOff)] = false;
    return true;
  }
  return false;
}

EscFaultFlags FaultState::esc_flags(int k) const {
  const auto m = static_cast<std::size_t>(k);
  return {silent_[m], stuck_[m], errors_[m]};
}

bool FaultState::apply_imu(plant::ImuSample& s) {
  const double dt = s.integration_interval_s > 0.0 ? s.integration_interval_s : 0.0;
  if (active(FaultKind::kImuBias)) {
    const FaultCommand& c = commands_[index(FaultKind::kImuBias)];
    const Eigen::Vector3d gyro(c.values[0], c.values[1], c.values[2]);
    const Eigen::Vector3d accel(c.values[3], c.values[4], c.values[5]);
    s.gyro_rad_s += gyro;
    s.delta_angle_rad += gyro * dt;
    s.accel_m_s2 += accel;
    s.delta_velocity_m_s += accel * dt;
  }
  if (active(FaultKind::kImuNoise)) {
    const FaultCommand& c = commands_[index(FaultKind::kImuNoise)];
    for (int a = 0; a < 3; ++a) {
      const double g = c.values[0] * plant::standard_normal(sensor_random_);
      const double f = c.values[1] * plant::standard_normal(sensor_random_);
      s.gyro_rad_s[a] += g;
      s.delta_angle_rad[a] += g * dt;
      s.accel_m_s2[a] += f;
      s.delta_velocity_m_s[a] += f * dt;
    }
  }
  if (active(FaultKind::kGyroSaturation)) {
    const double limit = commands_[index(FaultKind::kGyroSaturation)].values[0];
    for (int a = 0; a < 3; ++a) {
      s.gyro_rad_s[a] = std::clamp(s.gyro_rad_s[a], -limit, limit);
      s.delta_angle_rad[a] = std::clamp(s.delta_angle_rad[a], -limit * dt, limit * dt);
    }
  }
  if (active(FaultKind::kImuFrozen)) {
    const double t = s.time_s;
    s = frozen_;
    s.time_s = t;
  }
  if (active(FaultKind::kImuSilent)) return false;
  last_sent_ = s;
  return true;
}

void FaultState::apply_mag(Eigen::Vector3d& field) const {
  if (!active(FaultKind::kMagDisturbance)) return;
  const FaultCommand& c = commands_[index(FaultKind::kMagDisturbance)];
  field += Eigen::Vector3d(c.values[0], c.values[1], c.values[2]);
}

bool FaultState::draw(FaultKind kind) {
  if (!active(kind)) return false;
  const FaultCommand& c = commands_[index(kind)];
  // Every rate is the catalogue's "rate" parameter: values[0], or values[1] for can_delay.
  const double rate = kind == FaultKind::kCanDelay ? c.values[1] : c.values[0];
  return plant::uniform01(can_random_) < rate;
}

FrameFaultDecision FaultState::decide(const can::CanFrame& frame) {
  FrameFaultDecision d;
  auto matches = [&](FaultKind kind) {
    return active(kind) && fault_target_matches(commands_[index(kind)].target, frame);
  };
  if (matches(FaultKind::kCanDrop) && draw(FaultKind::kCanDrop)) {
    d.drop = true;
    return d;
  }
  if (matches(FaultKind::kCanCorrupt) && frame.length > 1 && draw(FaultKind::kCanCorrupt)) {
    const std::uint64_t bits = (frame.length - 1u) * 8u;  // the tail byte is left alone
    d.flip_bit = static_cast<int>(plant::next_u64(can_random_) % bits);
  }
  if (matches(FaultKind::kCanDelay) && draw(FaultKind::kCanDelay)) {
    d.delay = true;
    d.delay_ns = std::llround(commands_[index(FaultKind::kCanDelay)].values[0] * 1e6);
  }
  if (matches(FaultKind::kCanDuplicate) && draw(FaultKind::kCanDuplicate)) d.duplicate = true;
  return d;
}

void FaultState::flip_payload_bit(can::CanFrame& frame, int bit) {
  if (bit < 0) return;
  frame.data[static_cast<std::size_t>(bit / 8)] ^= static_cast<std::uint8_t>(1u << (bit % 8));
}

void FaultState::describe(const FaultCommand& c, char* out, std::size_t size) {
  const FaultInfo& info = fault_info(c.kind);
  int n = std::snprintf(out, size, "%.*s", static_cast<int>(info.name.size()), info.name.data());
  for (std::size_t i = 0;
       i < info.parameters.size() && n >= 0 && static_cast<std::size_t>(n) < size; ++i) {
    const std::string_view p = info.parameters[i].name;
    n += std::snprintf(out + n, size - static_cast<std::size_t>(n), " %.*s=%g",
                       static_cast<int>(p.size()), p.data(), c.values[i]);
  }
  if (!info.takes_target || n < 0 || static_cast<std::size_t>(n) >= size) return;
  const std::size_t rest = size - static_cast<std::size_t>(n);
  switch (c.target.kind) {
    case FaultTarget::Kind::kAll:
      std::snprintf(out + n, rest, " target=all");
      break;
    case FaultTarget::Kind::kCanId:
      std::snprintf(out + n, rest, " target=id:0x%08X", static_cast<unsigned>(c.target.can_id));
      break;
    case FaultTarget::Kind::kDataType:
      std::snprintf(out + n, rest, " target=%s %u", c.target.service ? "service" : "message",
                    static_cast<unsigned>(c.target.data_type_id));
      break;
  }
}

}  // namespace hilbench::server
