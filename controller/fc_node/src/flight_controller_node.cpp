#include "hilbench/fc_node/flight_controller_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hilbench/can/nodes/acceptance_filters.hpp"
#include "hilbench/can/nodes/attitude_estimate.hpp"
#include "hilbench/can/nodes/periodic.hpp"
#include "hilbench/can/nodes/rc_sticks.hpp"
#include "hilbench/controller/axes.hpp"
#include "hilbench/controller/euler.hpp"
#include "hilbench/dsdl/ardupilot/indication/SafetyState.hpp"
#include "hilbench/dsdl/dronecan/sensors/rc/RCInput.hpp"
#include "hilbench/dsdl/hilbench/debug/AttitudeEstimate.hpp"
#include "hilbench/dsdl/hilbench/debug/BenchClock.hpp"
#include "hilbench/dsdl/hilbench/debug/InjectOverrun.hpp"
#include "hilbench/dsdl/hilbench/debug/LatencyTag.hpp"
#include "hilbench/dsdl/uavcan/equipment/ahrs/MagneticFieldStrength2.hpp"
#include "hilbench/dsdl/uavcan/equipment/ahrs/RawIMU.hpp"
#include "hilbench/dsdl/uavcan/equipment/ahrs/Solution.hpp"
#include "hilbench/dsdl/uavcan/equipment/esc/RawCommand.hpp"
#include "hilbench/dsdl/uavcan/equipment/safety/ArmingStatus.hpp"
#include "hilbench/dsdl/uavcan/protocol/GetNodeInfo.hpp"
#include "hilbench/dsdl/uavcan/protocol/NodeStatus.hpp"
#include "hilbench/dsdl/uavcan/protocol/RestartNode.hpp"

namespace hilbench::fc_node {
namespace {

namespace ahrs = dsdl::uavcan::equipment::ahrs;
using can::TransferKind;
using dsdl::ardupilot::indication::SafetyState;
using dsdl::dronecan::sensors::rc::RCInput;
using dsdl::hilbench::debug::BenchClock;
using dsdl::hilbench::debug::InjectOverrun;
using dsdl::uavcan::equipment::esc::RawCommand;
using dsdl::uavcan::equipment::safety::ArmingStatus;
using dsdl::uavcan::protocol::GetNodeInfo;
using dsdl::uavcan::protocol::NodeStatus;
using dsdl::uavcan::protocol::RestartNode;

constexpr double kRadPerDeg = M_PI / 180.0;

constexpr can::Subscription kSubscriptions[] = {
    {TransferKind::kMessage, ahrs::RawIMU::kDefaultDataTypeId, ahrs::RawIMU::kSignature},
    {TransferKind::kMessage, ahrs::MagneticFieldStrength2::kDefaultDataTypeId,
     ahrs::MagneticFieldStrength2::kSignature},
    {TransferKind::kMessage, RCInput::kDefaultDataTypeId, RCInput::kSignature},
    {TransferKind::kMessage, ahrs::Solution::kDefaultDataTypeId, ahrs::Solution::kSignature},
    {TransferKind::kMessage, NodeStatus::kDefaultDataTypeId, NodeStatus::kSignature},
    {TransferKind::kMessage, InjectOverrun::kDefaultDataTypeId, InjectOverrun::kSignature},
    {TransferKind::kMessage, BenchClock::kDefaultDataTypeId, BenchClock::kSignature},
    {TransferKind::kServiceRequest, RestartNode::kDefaultDataTypeId, RestartNode::kSignature},
};

constexpr double kDiscoveryRateHz = 10.0;  // one GetNodeInfo request per 100 ms
constexpr double kMaxImuInterval_s = 0.1;

can::NodeIdentity fc_identity(const FlightControllerNodeConfig& config) {
  can::NodeIdentity id;
  id.node_id = config.node_id;
  id.name = "org.hilbench.fc.robust_lqr";
  id.unique_id = can::derive_unique_id(config.instance, id.name, config.node_id);
  id.node_status_priority = can::priority::kLowest;
  return id;
}

template <typename A>
bool all_finite(const A& a) {
  for (const auto& x : a) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

template <typename A>
Eigen::Vector3d vec3(const A& a) {
  return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}

}  // namespace

FlightControllerNode::FlightControllerNode(const FlightControllerNodeConfig& config,
                                           const controller::FlightControlStack& stack,
                                           can::Transport& transport, bool can_fd)
    : config_(config),
      stack_(stack),
      core_(fc_identity(config), transport, can_fd, kSubscriptions),
      arming_(config.failsafe) {}

void FlightControllerNode::accept(const can::CanFrame& frame, std::int64_t now_ns) {
  const can::ReceivedTransfer* t = core_.accept(frame, now_ns);
  if (t == nullptr) return;
  const std::uint16_t dtid = t->header.data_type_id;
  if (dtid == ahrs::RawIMU::kDefaultDataTypeId) {
    on_raw_imu(*t, now_ns);
  } else if (dtid == ahrs::MagneticFieldStrength2::kDefaultDataTypeId) {
    on_mag(*t);
  } else if (dtid == RCInput::kDefaultDataTypeId) {
    on_rc(*t, now_ns);
  } else if (dtid == ahrs::Solution::kDefaultDataTypeId) {
    on_solution(*t);
  } else if (t->header.kind == TransferKind::kMessage && dtid == NodeStatus::kDefaultDataTypeId) {
    on_node_status(*t);
  } else if (t->header.kind == TransferKind::kServiceResponse &&
             dtid == GetNodeInfo::kDefaultDataTypeId) {
    on_node_info(*t);
  } else if (t->header.kind == TransferKind::kServiceRequest &&
             dtid == RestartNode::kDefaultDataTypeId) {
    on_restart_request(*t, now_ns);
  } else if (t->header.kind == TransferKind::kMessage &&
             dtid == InjectOverrun::kDefaultDataTypeId) {
    on_inject_overrun(*t);
  } else if (t->header.kind == TransferKind::kMessage && dtid == BenchClock::kDefaultDataTypeId) {
    on_bench_clock(*t);
  }
}

std::vector<can::CanFilter> FlightControllerNode::acceptance_filters() const {
  std::vector<can::CanFilter> filters;
  for (const can::Subscription& s : kSubscriptions) {
    if (s.kind == TransferKind::kMessage) filters.push_back(can::message_filter(s.data_type_id));
  }
  filters.push_back(can::service_filter(config_.node_id));
  return filters;
}

void FlightControllerNode::on_raw_imu(const can::ReceivedTransfer& t, std::int64_t now_ns) {
  ahrs::RawIMU msg;
  if (!can::decode_transfer(t, msg)) {
    core_.count_decode_error();
    return;
  }
  // NaN means "unknown" in DroneCAN; an unknown rate or acceleration cannot update the
  // estimator (one NaN would poison its state for good): drop the sample, count it.
  if (!all_finite(msg.rate_gyro_latest) || !all_finite(msg.accelerometer_latest) ||
      !std::isfinite(msg.integration_interval)) {
    ++counters_.rejected_samples;
    return;
  }
  // DSDL: body frame, rad/s and m/s^2; integration_interval <= 0 means "integrals invalid"
  // (the first sample of a stream): then the nominal period. Bounded, so that a corrupt but
  // finite interval cannot throw the estimator's integration far off.
  const double dt_s = msg.integration_interval > 0.0f
                          ? std::min<double>(msg.integration_interval, kMaxImuInterval_s)
                          : config_.nominal_imu_period_s;
  stack_.on_imu_sample(state_, vec3(msg.rate_gyro_latest), vec3(msg.accelerometer_latest), dt_s);
  ++counters_.imu_samples;
  last_imu_timestamp_usec_ = msg.timestamp.usec;
  imu_received_ = true;
  arming_.on_imu_sample(now_ns);  // only a usable sample counts against IMU silence
}

void FlightControllerNode::on_mag(const can::ReceivedTransfer& t) {
  ahrs::MagneticFieldStrength2 msg;
  if (!can::decode_transfer(t, msg)) {
    core_.count_decode_error();
    return;
  }
  if (!all_finite(msg.magnetic_field_ga)) {
    ++counters_.rejected_samples;
    return;
  }
  stack_.on_mag_sample(state_, vec3(msg.magnetic_field_ga));
  ++counters_.mag_samples;
}

void FlightControllerNode::on_rc(const can::ReceivedTransfer& t, std::int64_t now_ns) {
  RCInput msg;
  if (!can::decode_transfer(t, msg)) {
    core_.count_decode_error();
    return;
  }
  ++counters_.rc_frames;
  rc_failsafe_ = (msg.status & RCInput::STATUS_FAILSAFE) != 0;
  arming_.on_rc_frame(now_ns, rc_failsafe_);  // armed: the failsafe flag is a failsafe trigger
  if (rc_failsafe_ || msg.rcin.size() <= can::rc::kYawChannel) return;  // hold the last sticks
  auto channel = [&msg](int i) { return static_cast<std::uint16_t>(msg.rcin[i]); };
  using controller::kPitch;
  using controller::kRoll;
  using controller::kYaw;
  const double tilt = config_.rc_max_tilt_deg * kRadPerDeg;
  stick_angle_rad_[kRoll] = can::rc::centred_value(channel(can::rc::kRollChannel), tilt);
  stick_angle_rad_[kPitch] = can::rc::centred_value(channel(can::rc::kPitchChannel), tilt);
  stick_angle_rad_[kYaw] =
      can::rc::centred_value(channel(can::rc::kYawChannel), config_.rc_max_yaw_deg * kRadPerDeg);
  throttle_fraction_ = can::rc::throttle_fraction(channel(can::rc::kThrottleChannel));
  stick_rate_rad_s_.setZero();
  if (msg.rcin.size() > can::rc::kYawRateChannel) {
    const double rate = config_.rc_max_rate_deg_s * kRadPerDeg;
    stick_rate_rad_s_[kRoll] = can::rc::centred_value(channel(can::rc::kRollRateChannel), rate);
    stick_rate_rad_s_[kPitch] = can::rc::centred_value(channel(can::rc::kPitchRateChannel), rate);
    stick_rate_rad_s_[kYaw] = can::rc::centred_value(channel(can::rc::kYawRateChannel), rate);
  }
  stick_time_ns_ = now_ns;
  if (msg.rcin.size() > can::rc::kArmChannel) {
    arming_.on_arm_switch(now_ns, channel(can::rc::kArmChannel));
  }
}

void FlightControllerNode::on_solution(const can::ReceivedTransfer& t) {
  ahrs::Solution msg;
  if (!can::decode_transfer(t, msg)) {
    core_.count_decode_error();
    return;
  }
  const auto& q = msg.orientation_xyzw;
  if (!all_finite(q) || !all_finite(msg.angular_velocity) ||
      !(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 0.5f)) {
    ++counters_.rejected_samples;  // unknown or not a rotation
    return;
  }
  Eigen::Quaterniond q_world_from_body(q[3], q[0], q[1], q[2]);
  q_world_from_body.normalize();
  solution_.angle_rad = controller::euler_paper_from_quaternion(q_world_from_body);
  solution_.rate_rad_s =
      controller::euler_rates_paper(solution_.angle_rad, vec3(msg.angular_velocity));
  has_solution_ = true;
  ++counters_.ahrs_solutions;
}

void FlightControllerNode::on_node_status(const can::ReceivedTransfer& t) {
  const std::uint8_t id = t.header.source_node_id;
  for (std::size_t i = 0; i < discovered_count_; ++i) {
    if (discovered_[i].node_id == id) return;
  }
  if (discovered_count_ < discovered_.size()) discovered_[discovered_count_++].node_id = id;
}

void FlightControllerNode::on_node_info(const can::ReceivedTransfer& t) {
  GetNodeInfo::Response info;
  if (!can::decode_transfer(t, info)) {
    core_.count_decode_error();
    return;
  }
  for (std::size_t i = 0; i < discovered_count_; ++i) {
    DiscoveredNode& n = discovered_[i];
    if (n.node_id != t.header.source_node_id) continue;
    n.info_received = true;
    n.unique_id = info.hardware_version.unique_id;
    n.name_length = std::min(info.name.size(), n.name_chars.size());
    for (std::size_t c = 0; c < n.name_length; ++c)
      n.name_chars[c] = static_cast<char>(info.name[c]);
    ++counters_.node_info_responses;
    return;
  }
}

void FlightControllerNode::on_restart_request(const can::ReceivedTransfer& t, std::int64_t now_ns) {
  RestartNode::Request request;
  if (!can::decode_transfer(t, request)) {
    core_.count_decode_error();
    return;
  }
  RestartNode::Response response;
  response.ok = request.magic_number == RestartNode::Request::MAGIC_NUMBER;
  // Answered before the restart, as a node does before it reboots.
  core_.respond(t, response, now_ns);
  if (!response.ok) {
    ++counters_.restarts_refused;
    return;
  }
  ++counters_.restarts;
  restart_control(now_ns);
}

void FlightControllerNode::restart_control(std::int64_t now_ns) {
  state_ = {};
  output_ = {};
  reference_ = {};
  solution_ = {};
  has_solution_ = false;
  stick_angle_rad_.setZero();
  stick_rate_rad_s_.setZero();
  stick_time_ns_ = 0;
  last_imu_timestamp_usec_ = 0;
  imu_received_ = false;
  throttle_fraction_ = 0.0;
  thrust_n_ = 0.0;
  arming_.restart();
  rc_failsafe_ = false;
  descending_ = false;
  descend_yaw_rad_ = 0.0;
  pending_stall_ns_ = 0;
  // armed_at_last_poll_ is kept: a restart while armed is a disarm, announced at once.
  core_.restart_uptime(now_ns);
  announce_status(now_ns);
}

void FlightControllerNode::on_inject_overrun(const can::ReceivedTransfer& t) {
  InjectOverrun msg;
  if (!can::decode_transfer(t, msg)) {
    core_.count_decode_error();
    return;
  }
  pending_stall_ns_ = std::int64_t{std::min(msg.stall_ms, kMaxStallMs)} * 1'000'000;
}

void FlightControllerNode::on_bench_clock(const can::ReceivedTransfer& t) {
  BenchClock msg;
  if (!can::decode_transfer(t, msg)) {
    core_.count_decode_error();
    return;
  }
  ++counters_.bench_clocks;
  // 56 bits of microseconds fit an int64 of nanoseconds for 292 years.
  const auto ns = static_cast<std::int64_t>(msg.bench_time_usec) * 1000;
  bench_clock_ns_ = ns;  // the latest: a bench started again starts its time again
}

void FlightControllerNode::announce_status(std::int64_t now_ns) {
  const AnnouncedStatus now{health(), can::NodeMode::kOperational,
                            vendor_status_code(arming_.failsafe())};
  core_.set_status(now.health, now.mode, now.vendor);
  if (now == announced_) return;
  if (core_.publish_status_now(now_ns)) {
    announced_ = now;
    ++counters_.status_on_change;
  }
}

const controller::FlightControlOutput& FlightControllerNode::step(std::int64_t now_ns) {
  using SteadyClock = std::chrono::steady_clock;
  const SteadyClock::time_point began = SteadyClock::now();
  if (pending_stall_ns_ > 0) {
    // Busy, not asleep: an overrun is the loop's own computation running long, so the thread
    // keeps its CPU as it would.
    const SteadyClock::time_point until = began + std::chrono::nanoseconds(pending_stall_ns_);
    pending_stall_ns_ = 0;
    while (SteadyClock::now() < until) {
    }
    ++counters_.overruns_injected;
  }
  ++counters_.steps;
  arming_.check(now_ns);  // a step right after a silence must not fly on it
  controller::ThrustDemand thrust;
  const bool descend = arming_.descending();
  if (descend) {
    // Level and descend: roll = pitch = 0 and the yaw reference of the last step before the
    // failsafe, all rates 0; an open-loop descent at a fraction of the hover thrust m g (no
    // altitude sensor on the bus; level, so no tilt compensation is needed).
    if (!descending_) descend_yaw_rad_ = reference_.angle_rad[controller::kYaw];
    reference_.angle_rad = Eigen::Vector3d::Zero();
    reference_.angle_rad[controller::kYaw] = descend_yaw_rad_;
    reference_.rate_rad_s.setZero();
    const controller::AltitudeHoldParams& vehicle = stack_.config().altitude;
    thrust.collective_thrust_n =
        arming_.config().descend_thrust_fraction * vehicle.mass_kg * vehicle.gravity_m_s2;
  } else {
    const double since_sticks_s = std::clamp(static_cast<double>(now_ns - stick_time_ns_) * 1e-9,
                                             0.0, config_.max_extrapolation_s);
    reference_.angle_rad = stick_angle_rad_ + stick_rate_rad_s_ * since_sticks_s;
    reference_.rate_rad_s = stick_rate_rad_s_;
    thrust.collective_thrust_n = throttle_fraction_ * stack_.config().altitude.max_thrust_n;
  }
  descending_ = descend;
  const bool true_state = config_.use_ahrs_solution && has_solution_;
  output_ = stack_.control(state_, reference_, thrust, true_state ? &solution_ : nullptr);
  thrust_n_ = output_.thrust_demand_n;

  RawCommand cmd;
  const bool armed = arming_.armed();
  for (int k = 0; k < controller::kMixerRotorCount; ++k) {
    cmd.cmd.push_back(static_cast<std::int16_t>(armed ? output_.applied.esc_command[k] : 0));
  }
  if (core_.publish(cmd, can::priority::kEscCommand, now_ns)) {
    ++counters_.commands_sent;
    if (config_.send_latency_tag && imu_received_) {
      // Right behind the command and one priority level below it, so that a bus arbitrating
      // by priority never puts the tag before its command.
      dsdl::hilbench::debug::LatencyTag tag;
      tag.imu_timestamp_usec = last_imu_timestamp_usec_ & ((std::uint64_t{1} << 48) - 1);
      tag.command_transfer_id = core_.last_transfer_id();
      if (core_.publish(tag, can::priority::kLatencyTag, now_ns)) ++counters_.latency_tags_sent;
    }
  } else {
    ++counters_.commands_rejected;
  }
  if (config_.send_attitude_estimate) {
    // Behind the command and its tag (one more priority level down): what this step's
    // controller saw, for the bench's tracking error as the controller sees it.
    dsdl::hilbench::debug::AttitudeEstimate estimate;
    for (std::size_t i = 0; i < 3; ++i) {
      estimate.euler_100urad[i] = can::attitude_estimate::to_units(
          output_.measurement.angle_rad[static_cast<Eigen::Index>(i)]);
    }
    if (core_.publish(estimate, can::priority::kAttitudeEstimate, now_ns)) {
      ++counters_.attitude_estimates_sent;
    }
  }
  announce_status(now_ns);
  counters_.max_step_ns = std::max<std::int64_t>(
      counters_.max_step_ns,
      std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - began).count());
  return output_;
}

can::NodeHealth FlightControllerNode::health() const {
  if (!arming_.in_failsafe()) return can::NodeHealth::kOk;
  return arming_.failsafe_reaction() == FailsafeReaction::kMotorsOff ? can::NodeHealth::kError
                                                                     : can::NodeHealth::kWarning;
}

void FlightControllerNode::poll(std::int64_t now_ns) {
  arming_.check(now_ns);
  announce_status(now_ns);  // before the regular schedule, which then waits its 2 ms
  core_.poll(now_ns);
  if (can::due(now_ns, next_discovery_ns_, kDiscoveryRateHz)) {
    constexpr std::int64_t kRetryAfterNs = 1'000'000'000;
    constexpr std::uint8_t kMaxRequests = 3;
    for (std::size_t i = 0; i < discovered_count_; ++i) {
      DiscoveredNode& n = discovered_[i];
      if (n.info_received || n.requests >= kMaxRequests) continue;
      if (n.requests > 0 && now_ns - n.last_request_ns < kRetryAfterNs) continue;
      if (core_.request_node_info(n.node_id, now_ns)) {
        n.info_requested = true;
        ++n.requests;
        n.last_request_ns = now_ns;
        ++counters_.node_info_requests;
      }
      break;  // one request per period
    }
  }
  // At its rate, and at once after a disarm: ESCs gated on ArmingStatus stop without waiting for
  // the next period (the schedule itself stays as it was).
  const bool armed = arming_.armed();
  const bool scheduled = can::due(now_ns, next_arming_ns_, config_.arming_status_rate_hz);
  const bool disarmed_since = armed_at_last_poll_ && !armed;
  armed_at_last_poll_ = armed;
  if (scheduled || disarmed_since) {
    ArmingStatus arming;
    arming.status = armed ? ArmingStatus::STATUS_FULLY_ARMED : ArmingStatus::STATUS_DISARMED;
    core_.publish(arming, can::priority::kLow, now_ns);
    SafetyState safety;
    safety.status = SafetyState::STATUS_SAFETY_OFF;  // no safety switch on this vehicle
    core_.publish(safety, can::priority::kLow, now_ns);
  }
}

}  // namespace hilbench::fc_node
