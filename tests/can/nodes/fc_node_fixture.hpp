#pragma once
// Test fixture: one FlightControllerNode on an in-process bus with a probe that hears what it
// sends, and helpers that play the vehicle's side (level IMU samples, RC frames, the pilot's
// arming flick). Shared by the flight controller's tests.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>

#include "bus_probe.hpp"
#include "hilbench/can/nodes/rc_sticks.hpp"
#include "hilbench/dsdl/dronecan/sensors/rc/RCInput.hpp"
#include "hilbench/dsdl/uavcan/equipment/ahrs/RawIMU.hpp"
#include "hilbench/dsdl/uavcan/equipment/esc/RawCommand.hpp"
#include "hilbench/fc_node/flight_controller_node.hpp"

namespace hilbench::fc_node::testing {

inline constexpr std::int64_t kMs = 1'000'000;
/// Sticks centred, half throttle; the arm switch high or low.
inline constexpr std::array<std::uint16_t, 8> kArmedSticks = {1500, 1500, 1500, 1500,
                                                              2000, 1500, 1500, 1500};
inline constexpr std::array<std::uint16_t, 8> kDisarmedSticks = {1500, 1500, 1500, 1500,
                                                                 1000, 1500, 1500, 1500};

inline controller::FlightControlConfig stack_config() {
  controller::FlightControlConfig c;
  c.mixer = controller::hex_x_geometry(0.25);
  return c;
}

class FcNodeTest : public ::testing::Test {
 protected:
  FcNodeTest() : stack_(stack_config()) { start(FlightControllerNodeConfig{}); }

  /// (Re)starts the node with this configuration (a fresh node: nothing seen yet).
  void start(const FlightControllerNodeConfig& config) {
    fc_.reset();  // (it sends through link_)
    link_.reset();
    link_ = bus_.attach("inproc:fc");
    fc_ = std::make_unique<FlightControllerNode>(config, stack_, *link_, false);
    link_->start([this](const can::CanFrame& f) {
      fc_->accept(f, bench_clock_ ? fc_->bench_clock_ns() : f.timestamp_ns);
    });
  }
  void send_rc(std::array<std::uint16_t, 8> ch, std::int64_t t_ns, bool receiver_failsafe = false) {
    using dsdl::dronecan::sensors::rc::RCInput;
    RCInput rc;
    rc.status = receiver_failsafe ? RCInput::STATUS_FAILSAFE : RCInput::STATUS_QUALITY_VALID;
    for (auto v : ch) rc.rcin.push_back(v);
    bus_.set_time_ns(t_ns);
    can::testing::send_message(probe_.link(), rc, 40, tid_++ & 31);
    bus_.deliver_pending();
  }
  void send_level_imu(std::int64_t t_ns) {
    dsdl::uavcan::equipment::ahrs::RawIMU imu;
    imu.integration_interval = 0.001f;
    imu.accelerometer_latest = {0.0f, 0.0f, -9.80665f};
    bus_.set_time_ns(t_ns);
    can::testing::send_message(probe_.link(), imu, 30, imu_tid_++ & 31, 8);
    bus_.deliver_pending();
  }
  /// What a pilot does to arm: the switch low, then high (with the IMU talking).
  void arm(std::int64_t t_ns) {
    send_level_imu(t_ns);
    send_rc(kDisarmedSticks, t_ns);
    send_rc(kArmedSticks, t_ns);
  }
  /// The vehicle's side from from_ns to to_ns in 1 ms ticks: an IMU sample every tick (unless
  /// imu is false), RC (armed sticks) every 20 ms (unless rc is false), poll() and step().
  void fly(std::int64_t from_ns, std::int64_t to_ns, bool imu = true, bool rc = true) {
    for (std::int64_t t = from_ns; t <= to_ns; t += kMs) {
      if (imu) send_level_imu(t);
      if (rc && t % (20 * kMs) == 0) send_rc(kArmedSticks, t);
      bus_.set_time_ns(t);
      fc_->poll(t);
      fc_->step(t);
      bus_.deliver_pending();
    }
  }
  dsdl::uavcan::equipment::esc::RawCommand last_command() {
    using dsdl::uavcan::equipment::esc::RawCommand;
    RawCommand cmd;
    const auto* t = probe_.last(RawCommand::kDefaultDataTypeId);
    EXPECT_NE(t, nullptr);
    if (t != nullptr) {
      EXPECT_EQ(decode(t->payload, cmd), can::codec::DecodeStatus::kOk);
    }
    return cmd;
  }
  bool last_command_is_zero() {
    const auto cmd = last_command();
    if (cmd.cmd.size() != 6u) return false;
    for (auto v : cmd.cmd) {
      if (v != 0) return false;
    }
    return true;
  }

  controller::FlightControlStack stack_;
  can::InProcessBus bus_{1024};
  can::testing::BusProbe probe_{bus_};
  std::unique_ptr<can::InProcessTransport> link_;
  std::unique_ptr<FlightControllerNode> fc_;
  std::uint8_t tid_ = 0;
  std::uint8_t imu_tid_ = 0;
  /// Frames are accepted at the node's bench clock (hexa-fc --lockstep), not at their arrival.
  bool bench_clock_ = false;
};

}  // namespace hilbench::fc_node::testing
