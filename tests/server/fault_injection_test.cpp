// Fault injection (fault_state.hpp) through the bench's command path: INJECT_FAULT / CLEAR_FAULT
// validated by CommandHandler, applied by a real RealtimeBench on the in-process bus (with
// hexa-fc's flight controller node where the fault needs a flying vehicle), and observed where a
// flight controller would see it: frames on the bus, decoded by a probe node, and the plant.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

#include "hilbench/can/nodes/node_core.hpp"
#include "hilbench/can/transfer/can_id.hpp"
#include "hilbench/can/transport/clock.hpp"
#include "hilbench/dsdl/uavcan/equipment/ahrs/MagneticFieldStrength2.hpp"
#include "hilbench/dsdl/uavcan/equipment/ahrs/RawIMU.hpp"
#include "hilbench/dsdl/uavcan/equipment/esc/RawCommand.hpp"
#include "hilbench/dsdl/uavcan/equipment/esc/Status.hpp"
#include "hilbench/server/bus_statistics.hpp"
#include "hilbench/server/command_handler.hpp"
#include "hilbench/server/fault_state.hpp"
#include "realtime_bench_harness.hpp"
#include "server_test_support.hpp"

namespace hilbench::server {
namespace {

using namespace hilbench::server::testing;
namespace ahrs = dsdl::uavcan::equipment::ahrs;
namespace esc = dsdl::uavcan::equipment::esc;

constexpr can::Subscription kProbeSubscriptions[] = {
    {can::TransferKind::kMessage, ahrs::RawIMU::kDefaultDataTypeId, ahrs::RawIMU::kSignature},
    {can::TransferKind::kMessage, esc::Status::kDefaultDataTypeId, esc::Status::kSignature},
    {can::TransferKind::kMessage, ahrs::MagneticFieldStrength2::kDefaultDataTypeId,
     ahrs::MagneticFieldStrength2::kSignature},
};

struct SeenFrame {
  can::CanFrame frame;
  std::uint16_t data_type_id = 0;
  std::uint8_t source = 0;
  std::int64_t wall_ns = 0;  ///< steady clock at arrival (the in-process bus stamps bus time)
};
struct SeenImu {
  std::int64_t arrival_ns = 0;
  std::int64_t stamp_ns = 0;
  ahrs::RawIMU msg;
};
struct SeenStatus {
  std::int64_t arrival_ns = 0;
  std::uint8_t source = 0;
  esc::Status msg;
};

/// A listener on the bench's bus: every frame, and the RawIMU, esc.Status and magnetometer
/// transfers decoded.
class Probe {
 public:
  explicit Probe(can::InProcessBus& bus) : link_(bus.attach("inproc:probe")) {
    can::NodeIdentity id;
    id.node_id = 100;
    id.name = "org.hilbench.test.probe";
    core_ = std::make_unique<can::NodeCore>(id, *link_, false, kProbeSubscriptions);
    link_->start([this](const can::CanFrame& f) { on_frame(f); });
  }
  std::vector<SeenFrame> frames;
  std::vector<SeenImu> imu;
  std::vector<SeenStatus> status;
  std::vector<ahrs::MagneticFieldStrength2> mag;
  void clear() {
    frames.clear();
    imu.clear();
    status.clear();
    mag.clear();
  }
  std::size_t count(std::uint16_t data_type_id, int source = -1) const {
    std::size_t n = 0;
    for (const SeenFrame& f : frames) {
      n += f.data_type_id == data_type_id && (source < 0 || f.source == source);
    }
    return n;
  }

 private:
  void on_frame(const can::CanFrame& f) {
    can::TransferHeader h;
    SeenFrame s{f, 0, 0, can::monotonic_ns()};
    if (can::decode_can_id(f.id, h) == can::TransferError::kOk) {
      s.data_type_id = h.data_type_id;
      s.source = h.source_node_id;
    }
    frames.push_back(s);
    const can::ReceivedTransfer* t = core_->accept(f, f.timestamp_ns);
    if (t == nullptr) return;
    if (t->header.data_type_id == ahrs::RawIMU::kDefaultDataTypeId) {
      SeenImu i;
      i.arrival_ns = f.timestamp_ns;
      if (can::decode_transfer(*t, i.msg)) {
        i.stamp_ns = static_cast<std::int64_t>(i.msg.timestamp.usec) * 1000;
        imu.push_back(i);
      }
    } else if (t->header.data_type_id == esc::Status::kDefaultDataTypeId) {
      SeenStatus st;
      st.arrival_ns = f.timestamp_ns;
      st.source = t->header.source_node_id;
      if (can::decode_transfer(*t, st.msg)) status.push_back(st);
    } else {
      ahrs::MagneticFieldStrength2 m;
      if (can::decode_transfer(*t, m)) mag.push_back(m);
    }
  }
  std::unique_ptr<can::InProcessTransport> link_;
  std::unique_ptr<can::NodeCore> core_;
};

class FaultTest : public TempDirTest {
 protected:
  void make(bool with_fc, std::initializer_list<std::string> sets = {}) {
    tree_ = load_config_dir(kConfigDir);
    for (const std::string& s : sets) tree_.apply_assignment(s, "test");
    config_ = build_bench_config(tree_);
    harness_ = std::make_unique<InprocBench>(config_, RealtimeBenchOptions{}, with_fc);
    probe_ = std::make_unique<Probe>(harness_->bus());
    pump_ = std::make_unique<BenchPump>(bench(), 1.0, 0.5);
    RecordingSettings recording;
    recording.enabled = false;
    recording.base_dir = (dir_ / "runs").string();
    handler_ = std::make_unique<CommandHandler>(tree_, config_, bench(), *pump_, recording);
  }
  RealtimeBench& bench() { return harness_->bench(); }
  CommandReply send(CommandKindCode kind, const std::string& name,
                    std::array<double, 6> values = {}, const std::string& text = "") {
    CommandRequest r;
    r.id = ++last_id_;
    r.kind = static_cast<int>(kind);
    r.name = name;
    r.values = values;
    r.text = text;
    return handler_->handle(r);
  }
  /// Injects and ticks once (the tick that applies it); returns that tick's bench time [ns].
  std::int64_t inject(const std::string& name, std::array<double, 6> values = {},
                      const std::string& text = "") {
    const CommandReply r = send(CommandKindCode::kInjectFault, name, values, text);
    EXPECT_TRUE(r.pending) << r.message;
    const std::int64_t at = harness_->now_ns();
    harness_->tick();
    const CommandOutcome* o = harness_->outcome_of(last_id_);
    EXPECT_TRUE(o != nullptr && o->done);
    return at;
  }
  void clear(const std::string& name) {
    EXPECT_TRUE(send(CommandKindCode::kClearFault, name).pending);
    harness_->tick();
  }
  void ticks_s(double s) {
    harness_->ticks(static_cast<std::uint64_t>(std::llround(s * config_.physics_rate_hz)));
  }
  bool fly_off_the_stand() {
    for (int i = 0; i < 3 * static_cast<int>(config_.physics_rate_hz); ++i) {
      harness_->tick();
      if (harness_->have_telemetry() && !harness_->telemetry().on_test_stand) return true;
    }
    return false;
  }
  /// The first event with this code from index `from` on; nullptr when none.
  const BenchEvent* find_event(std::string_view code, std::size_t from = 0) const {
    for (std::size_t i = from; i < harness_->event_count(); ++i) {
      if (text_of(harness_->event(i).code) == code) return &harness_->event(i);
    }
    return nullptr;
  }
  std::int64_t period_ns() const { return std::llround(1e9 / config_.physics_rate_hz); }

  ConfigTree tree_;
  BenchConfig config_;
  std::unique_ptr<InprocBench> harness_;
  std::unique_ptr<Probe> probe_;
  std::unique_ptr<BenchPump> pump_;
  std::unique_ptr<CommandHandler> handler_;
  std::uint32_t last_id_ = 0;
};

constexpr std::uint16_t kRawImu = ahrs::RawIMU::kDefaultDataTypeId;
constexpr std::uint16_t kEscStatus = esc::Status::kDefaultDataTypeId;

// --- validation ---------------------------------------------------------------------------------

TEST_F(FaultTest, InvalidFaultCommandsNameWhatIsWrong) {
  make(false);
  auto expect = [](const CommandReply& r, CommandResultCode code, const std::string& part) {
    EXPECT_FALSE(r.pending);
    EXPECT_EQ(r.result, code) << r.message;
    EXPECT_NE(r.message.find(part), std::string::npos) << "'" << part << "' not in " << r.message;
  };
  const auto I = CommandKindCode::kInjectFault;
  expect(send(I, "motor_loss", {7, 0.5}), CommandResultCode::kInvalid,
         "motor_loss: motor = 7 is outside [1, 6]");
  expect(send(I, "motor_loss", {2.5, 0.5}), CommandResultCode::kInvalid, "not a whole number");
  expect(send(I, "can_drop", {1.5}, "all"), CommandResultCode::kInvalid,
         "can_drop: rate = 1.5 is outside [0, 1]");
  expect(send(I, "motor_melt", {1}), CommandResultCode::kInvalid, "no fault named 'motor_melt'");
  expect(send(I, "can_drop", {1}, "uavcan.equipment.Nothing"), CommandResultCode::kInvalid,
         "target 'uavcan.equipment.Nothing'");
  expect(send(I, "can_drop", {1}, "id:0x40000000"), CommandResultCode::kInvalid, "29-bit");
  expect(send(I, "can_drop", {1}, ""), CommandResultCode::kInvalid, "target ''");
  expect(send(CommandKindCode::kClearFault, "bogus"), CommandResultCode::kInvalid,
         "name 'bogus' is not \"all\" nor a fault");
  BenchCommand c;
  EXPECT_FALSE(bench().commands().try_pop(c)) << "an invalid command was queued";
  EXPECT_STREQ(command_kind_name(static_cast<int>(CommandKindCode::kInjectFault)), "INJECT_FAULT");
  EXPECT_STREQ(command_kind_name(static_cast<int>(CommandKindCode::kClearFault)), "CLEAR_FAULT");
}

TEST_F(FaultTest, ValidInjectIsQueuedWithItsParsedTarget) {
  make(false);
  ASSERT_TRUE(
      send(CommandKindCode::kInjectFault, "can_delay", {20, 0.5}, "uavcan.equipment.ahrs.RawIMU")
          .pending);
  BenchCommand c;
  ASSERT_TRUE(bench().commands().try_pop(c));
  EXPECT_EQ(c.kind, BenchCommandKind::kInjectFault);
  EXPECT_EQ(c.fault.kind, FaultKind::kCanDelay);
  EXPECT_EQ(c.fault.values[0], 20);
  EXPECT_EQ(c.fault.values[1], 0.5);
  EXPECT_EQ(c.fault.target.kind, FaultTarget::Kind::kDataType);
  EXPECT_EQ(c.fault.target.data_type_id, kRawImu);
  EXPECT_FALSE(c.fault.target.service);
  ASSERT_TRUE(send(CommandKindCode::kInjectFault, "can_drop", {1}, "id:0x1234").pending);
  ASSERT_TRUE(bench().commands().try_pop(c));
  EXPECT_EQ(c.fault.target.kind, FaultTarget::Kind::kCanId);
  EXPECT_EQ(c.fault.target.can_id, 0x1234u);
}

// --- motor / ESC --------------------------------------------------------------------------------

TEST_F(FaultTest, MotorLossZeroesThatRotorsThrustInThePlantFromTheNextTick) {
  make(true);
  ASSERT_TRUE(fly_off_the_stand());
  const std::int64_t at = inject("motor_loss", {2, 0.0});
  const plant::ActuatorInput& a = bench().loop_state().actuators;
  EXPECT_EQ(a.rotor_health[1], 0.0);
  for (std::size_t k : {0u, 2u, 3u, 4u, 5u}) EXPECT_EQ(a.rotor_health[k], 1.0);
  const BenchEvent* e = find_event("fault_injected");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->sim_ns, at);
  EXPECT_NE(text_of(e->message).find("motor_loss motor=2 thrust_fraction=0"), std::string::npos)
      << text_of(e->message);
  // The ESC still drives the rotor: it spins, but the plant takes no thrust from it.
  ticks_s(0.2);
  EXPECT_GT(bench().loop_state().plant.rotor_speed_rad_s[1], 10.0);
  EXPECT_EQ(bench().loop_state().actuators.rotor_health[1], 0.0);
  clear("motor_loss");
  EXPECT_EQ(bench().loop_state().actuators.rotor_health[1], 1.0);
}

TEST_F(FaultTest, SilentEscSendsNoStatusIgnoresCommandsAndTimesOut) {
  make(true);
  ASSERT_TRUE(fly_off_the_stand());
  ticks_s(0.5);
  const int esc_node = config_.can.esc_first_node_id + 2;
  const double rpm_before = bench().loop_state().plant.rotor_speed_rad_s[2];
  ASSERT_GT(rpm_before, 100.0);
  const std::size_t events_before = harness_->event_count();
  inject("esc_silent", {3});
  probe_->clear();
  ticks_s(config_.can.esc_command_timeout_s + 0.3);
  EXPECT_EQ(probe_->count(kEscStatus, esc_node), 0u);
  std::size_t from_node = 0;
  for (const SeenFrame& f : probe_->frames) from_node += f.source == esc_node;
  EXPECT_EQ(from_node, 0u) << "a silent ESC sends nothing, not even NodeStatus";
  EXPECT_GT(probe_->count(kEscStatus, esc_node + 1), 0u) << "the other ESCs still report";
  const BenchEvent* timeout = find_event("esc_timeout", events_before);
  ASSERT_NE(timeout, nullptr) << "the silent ESC's command timeout stops its motor";
  EXPECT_TRUE(bench().bus_side().esc_timed_out(2));
  EXPECT_LT(bench().loop_state().plant.rotor_speed_rad_s[2], 0.05 * rpm_before);
  clear("esc_silent");
  probe_->clear();
  ticks_s(0.2);
  EXPECT_GT(probe_->count(kEscStatus, esc_node), 0u);
  EXPECT_FALSE(bench().bus_side().esc_timed_out(2)) << "commands are taken again";
}

TEST_F(FaultTest, EscErrorCountGrowsAtEveryStatusOfThatEscOnly) {
  make(false);
  ticks_s(0.2);
  inject("esc_error", {1});
  probe_->clear();
  ticks_s(0.5);
  const int node = config_.can.esc_first_node_id;
  std::vector<std::uint32_t> counts;
  for (const SeenStatus& s : probe_->status) {
    if (s.source == node) counts.push_back(s.msg.error_count);
    if (s.source == node + 1) {
      EXPECT_EQ(s.msg.error_count, 0u);
    }
  }
  ASSERT_GE(counts.size(), 10u);
  for (std::size_t i = 1; i < counts.size(); ++i) EXPECT_EQ(counts[i], counts[i - 1] + 1);
  EXPECT_GE(counts.front(), 1u);
}

TEST_F(FaultTest, StuckMotorHoldsItsCommandWhenTheFlightControllerStops) {
  make(true);
  ASSERT_TRUE(fly_off_the_stand());
  ticks_s(0.3);
  inject("motor_stuck", {4});
  const int held = bench().loop_state().actuators.esc_command[3];  // what it applied then
  ASSERT_GT(held, 0);
  ASSERT_TRUE(send(CommandKindCode::kDisarm, "").pending);
  ticks_s(0.6);  // disarmed: the flight controller sends zeros
  const auto& cmd = bench().loop_state().actuators.esc_command;
  EXPECT_EQ(cmd[0], 0);
  EXPECT_EQ(cmd[3], held);
  clear("motor_stuck");
  harness_->tick();
  EXPECT_EQ(bench().loop_state().actuators.esc_command[3], 0);
}

// --- sensors ------------------------------------------------------------------------------------

TEST_F(FaultTest, ImuSilentStopsRawImuUntilClearedAndResetClearsToo) {
  make(false);
  ticks_s(0.1);
  ASSERT_GT(probe_->count(kRawImu), 0u);
  const std::int64_t at = inject("imu_silent");
  probe_->clear();
  ticks_s(0.3);
  EXPECT_EQ(probe_->count(kRawImu), 0u);
  const BenchEvent* e = find_event("fault_injected");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->sim_ns, at);
  EXPECT_EQ(text_of(e->message), "imu_silent");
  clear("imu_silent");
  probe_->clear();
  ticks_s(0.1);
  EXPECT_GT(probe_->count(kRawImu), 0u);
  ASSERT_NE(find_event("fault_cleared"), nullptr);

  inject("imu_silent");
  ASSERT_TRUE(send(CommandKindCode::kReset, "").pending);
  const std::size_t n = harness_->event_count();
  probe_->clear();
  ticks_s(0.1);
  EXPECT_GT(probe_->count(kRawImu), 0u) << "RESET clears every fault";
  const BenchEvent* cleared = find_event("fault_cleared", n);
  ASSERT_NE(cleared, nullptr);
  EXPECT_EQ(text_of(cleared->message), "all faults cleared by RESET");
}

TEST_F(FaultTest, ImuFrozenRepeatsTheLastSample) {
  make(false);
  ticks_s(0.1);
  inject("imu_frozen");
  probe_->clear();
  ticks_s(0.1);
  ASSERT_GE(probe_->imu.size(), 50u);
  for (const SeenImu& s : probe_->imu) {
    EXPECT_EQ(s.msg.rate_gyro_latest, probe_->imu.front().msg.rate_gyro_latest);
    EXPECT_EQ(s.msg.accelerometer_latest, probe_->imu.front().msg.accelerometer_latest);
  }
  EXPECT_GT(probe_->imu.back().stamp_ns, probe_->imu.front().stamp_ns) << "time goes on";
}

TEST_F(FaultTest, ImuBiasNoiseAndSaturationShowInTheRawImuFrames) {
  make(false);
  ticks_s(0.1);
  inject("imu_bias", {0.5, 0, 0, 0, 0, 2.0});
  probe_->clear();
  ticks_s(0.2);
  ASSERT_GE(probe_->imu.size(), 100u);
  double gx = 0.0, az = 0.0;
  for (const SeenImu& s : probe_->imu) {
    gx += s.msg.rate_gyro_latest[0];
    az += s.msg.accelerometer_latest[2];
  }
  gx /= static_cast<double>(probe_->imu.size());
  az /= static_cast<double>(probe_->imu.size());
  EXPECT_NEAR(gx, 0.5, 0.02);
  EXPECT_NEAR(az, -config_.vehicle.gravity_m_s2 + 2.0, 0.1);  // on the stand: -g, biased

  inject("gyro_saturation", {0.25});
  probe_->clear();
  ticks_s(0.1);
  for (const SeenImu& s : probe_->imu) EXPECT_FLOAT_EQ(s.msg.rate_gyro_latest[0], 0.25f);

  clear("all");
  inject("imu_noise", {0.3, 0.0});
  probe_->clear();
  ticks_s(1.0);
  double sum = 0.0, sum2 = 0.0;
  for (const SeenImu& s : probe_->imu) {
    sum += s.msg.rate_gyro_latest[1];
    sum2 += s.msg.rate_gyro_latest[1] * s.msg.rate_gyro_latest[1];
  }
  const double n = static_cast<double>(probe_->imu.size());
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, 0.3, 0.03);
}

TEST_F(FaultTest, MagDisturbanceOffsetsTheField) {
  make(false);
  ticks_s(0.1);
  probe_->clear();
  ticks_s(0.1);
  ASSERT_FALSE(probe_->mag.empty());
  const float before = probe_->mag.back().magnetic_field_ga[1];
  inject("mag_disturbance", {0, 0.4, 0});
  probe_->clear();
  ticks_s(0.1);
  ASSERT_FALSE(probe_->mag.empty());
  EXPECT_NEAR(probe_->mag.back().magnetic_field_ga[1] - before, 0.4, 0.02);
}

// --- CAN frames ---------------------------------------------------------------------------------

TEST_F(FaultTest, CanDropRemovesTheTargetAtRateOneAndAboutHalfAtRateHalf) {
  make(false);
  ticks_s(0.2);
  probe_->clear();
  ticks_s(1.0);
  const std::size_t normal = probe_->count(kRawImu);
  const std::size_t others = probe_->frames.size() - normal;
  inject("can_drop", {1.0}, "uavcan.equipment.ahrs.RawIMU");
  probe_->clear();
  ticks_s(1.0);
  EXPECT_EQ(probe_->count(kRawImu), 0u);
  EXPECT_NEAR(static_cast<double>(probe_->frames.size()), static_cast<double>(others),
              0.02 * static_cast<double>(others));
  inject("can_drop", {0.5}, "uavcan.equipment.ahrs.RawIMU");
  probe_->clear();
  ticks_s(1.0);
  const double fraction = static_cast<double>(probe_->count(kRawImu)) / static_cast<double>(normal);
  EXPECT_NEAR(fraction, 0.5, 0.03) << normal << " frames a second normally";
}

TEST_F(FaultTest, CanDropOfReceivedRawCommandTimesTheEscsOut) {
  make(true);
  ASSERT_TRUE(fly_off_the_stand());
  const std::size_t n = harness_->event_count();
  inject("can_drop", {1.0}, "uavcan.equipment.esc.RawCommand");
  ticks_s(config_.can.esc_command_timeout_s + 0.1);
  EXPECT_NE(find_event("esc_timeout", n), nullptr);
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(bench().bus_side().esc_timed_out(k)) << k;
}

TEST_F(FaultTest, CanDelayDeliversTheTargetDelayMsLaterInBenchTime) {
  make(false);
  ticks_s(0.1);
  probe_->clear();
  ticks_s(0.1);
  ASSERT_FALSE(probe_->imu.empty());
  const std::int64_t normal_ns = probe_->imu.back().arrival_ns - probe_->imu.back().stamp_ns;
  inject("can_delay", {20.0, 1.0}, "uavcan.equipment.ahrs.RawIMU");
  probe_->clear();
  ticks_s(0.5);
  ASSERT_GE(probe_->imu.size(), 100u);
  for (const SeenImu& s : probe_->imu) {
    if (s.stamp_ns < harness_->now_ns() - std::llround(0.45e9)) continue;  // before the fault
    EXPECT_EQ(s.arrival_ns - s.stamp_ns, normal_ns + 20'000'000) << s.stamp_ns;
  }
  for (std::size_t i = 1; i < probe_->imu.size(); ++i) {
    EXPECT_GT(probe_->imu[i].stamp_ns, probe_->imu[i - 1].stamp_ns) << "in order, none lost";
  }
}

TEST_F(FaultTest, CanDuplicateSendsEveryTargetFrameTwice) {
  make(false);
  ticks_s(0.2);
  probe_->clear();
  ticks_s(0.5);
  const std::size_t normal = probe_->count(kRawImu);
  const std::size_t status = probe_->count(kEscStatus);
  inject("can_duplicate", {1.0}, "uavcan.equipment.ahrs.RawIMU");
  probe_->clear();
  ticks_s(0.5);
  EXPECT_NEAR(static_cast<double>(probe_->count(kRawImu)), 2.0 * static_cast<double>(normal), 16.0);
  EXPECT_NEAR(static_cast<double>(probe_->count(kEscStatus)), static_cast<double>(status), 8.0);
  for (std::size_t i = 0; i + 1 < probe_->frames.size(); ++i) {
    const SeenFrame& f = probe_->frames[i];
    if (f.data_type_id != kRawImu) continue;
    EXPECT_EQ(f.frame.data, probe_->frames[i + 1].frame.data) << "the copy follows the frame";
    ++i;
  }
}

TEST_F(FaultTest, CanCorruptFlipsExactlyOnePayloadBitOfEachTargetFrame) {
  // Two benches alone on their buses, same seed: the same frames, but for the fault.
  make(false);
  std::unique_ptr<InprocBench> twin =
      std::make_unique<InprocBench>(config_, RealtimeBenchOptions{}, false);
  Probe twin_probe(twin->bus());
  inject("can_corrupt", {1.0}, "uavcan.equipment.ahrs.RawIMU");
  twin->tick();
  probe_->clear();
  twin_probe.clear();
  ticks_s(0.2);
  twin->ticks(static_cast<std::uint64_t>(std::llround(0.2 * config_.physics_rate_hz)));
  ASSERT_EQ(probe_->frames.size(), twin_probe.frames.size());
  std::size_t corrupted = 0;
  for (std::size_t i = 0; i < probe_->frames.size(); ++i) {
    const can::CanFrame& a = probe_->frames[i].frame;
    const can::CanFrame& b = twin_probe.frames[i].frame;
    ASSERT_EQ(a.id, b.id);
    ASSERT_EQ(a.length, b.length);
    int bits = 0;
    for (std::size_t j = 0; j < a.length; ++j)
      bits += std::popcount(unsigned(a.data[j] ^ b.data[j]));
    EXPECT_EQ(a.data[a.length - 1u], b.data[b.length - 1u]) << "the tail byte is left alone";
    if (probe_->frames[i].data_type_id == kRawImu) {
      EXPECT_EQ(bits, 1) << "frame " << i;
      ++corrupted;
    } else {
      EXPECT_EQ(bits, 0) << "frame " << i;
    }
  }
  EXPECT_GT(corrupted, 100u);
  EXPECT_TRUE(probe_->imu.size() < twin_probe.imu.size()) << "CRCs catch multi-frame damage";
}

TEST_F(FaultTest, BusOffSilencesTheVehicleForItsDurationThenRecovers) {
  make(false);
  ticks_s(0.2);
  const std::int64_t at = inject("bus_off", {0.1});
  const std::size_t during_n = probe_->frames.size();
  probe_->clear();
  ticks_s(0.099);
  EXPECT_EQ(probe_->frames.size(), 0u) << during_n;
  ticks_s(0.05);
  EXPECT_GT(probe_->count(kRawImu), 0u) << "back on the bus";
  const BenchEvent* injected = find_event("fault_injected");
  const BenchEvent* recovered = find_event("fault_cleared");
  ASSERT_NE(injected, nullptr);
  ASSERT_NE(recovered, nullptr);
  EXPECT_EQ(injected->sim_ns, at);
  EXPECT_EQ(recovered->sim_ns, at + 100'000'000);
}

// --- flight controller --------------------------------------------------------------------------

constexpr std::uint16_t kRawCommand = esc::RawCommand::kDefaultDataTypeId;

TEST_F(FaultTest, ImuSilenceFailsafeReachesTheBenchWithinTheTimeoutPlusFiftyMs) {
  make(true);
  ASSERT_TRUE(fly_off_the_stand());
  ticks_s(0.5);
  ASSERT_TRUE(harness_->fc()->armed());
  ASSERT_EQ(harness_->telemetry().fc_vendor_status, 0u);
  const std::int64_t at = inject("imu_silent");
  const auto code = vendor_status_code(fc_node::FailsafeReason::kImuSilent);
  std::int64_t seen_ns = -1;
  for (int i = 0; i < 1500 && seen_ns < 0; ++i) {
    harness_->tick();
    if (harness_->telemetry().fc_vendor_status == code) seen_ns = harness_->telemetry().sim_ns;
  }
  ASSERT_GE(seen_ns, 0) << "the bench never saw the failsafe";
  const std::int64_t timeout_ns = std::llround(config_.failsafe.imu_timeout_s * 1e9);
  std::printf(
      "imu_silent at %.3f s: failsafe in the bench's telemetry %.1f ms later "
      "(imu_timeout_s %.0f ms)\n",
      at * 1e-9, (seen_ns - at) * 1e-6, timeout_ns * 1e-6);
  EXPECT_LE(seen_ns - at, timeout_ns + 50'000'000);
  const BenchEvent* e = find_event("fc_failsafe");
  ASSERT_NE(e, nullptr);
  EXPECT_LE(e->sim_ns - at, timeout_ns + 50'000'000);
  EXPECT_GE(harness_->fc()->counters().status_on_change, 1u);
  // No NodeStatus burst: never two from the flight controller within the DSDL's 2 ms.
  std::int64_t last = -1;
  for (const SeenFrame& f : probe_->frames) {
    if (f.data_type_id != 341 || f.source != config_.can.fc_node_id) continue;
    if (last >= 0) {
      EXPECT_GE(f.frame.timestamp_ns - last, 2'000'000);
    }
    last = f.frame.timestamp_ns;
  }
}

TEST_F(FaultTest, FcRestartResetsTheControllerWhichReArmsOnlyOnTheSwitch) {
  make(true);
  ASSERT_TRUE(fly_off_the_stand());
  ticks_s(0.5);
  const fc_node::FlightControllerNode& fc = *harness_->fc();
  ASSERT_TRUE(fc.armed());
  const std::uint64_t steps_before = fc.control_state().controller_steps;
  ASSERT_GT(steps_before, 100u);
  const std::int64_t at = inject("fc_restart");
  const BenchEvent* injected = find_event("fault_injected");
  ASSERT_NE(injected, nullptr);
  EXPECT_EQ(injected->sim_ns, at);
  EXPECT_EQ(text_of(injected->message), "fc_restart");
  ASSERT_GE(probe_->count(5), 1u) << "the RestartNode request is on the bus";
  harness_->tick();
  const BenchEvent* answered = find_event("fc_restart_response");
  ASSERT_NE(answered, nullptr) << "the bench saw the response";
  EXPECT_NE(text_of(answered->message).find("node 10 answered RestartNode: ok = true"),
            std::string::npos)
      << text_of(answered->message);
  EXPECT_EQ(fc.counters().restarts, 1u);
  EXPECT_LE(fc.control_state().controller_steps, 2u) << "the control state started over";
  EXPECT_FALSE(fc.armed()) << "a restart disarms";
  EXPECT_EQ(fc.failsafe(), fc_node::FailsafeReason::kNone);
  EXPECT_EQ(fc.core().uptime_s(harness_->now_ns()), 0u);
  ticks_s(0.5);
  EXPECT_FALSE(fc.armed()) << "the switch is still high: no edge, no arming";
  ASSERT_TRUE(send(CommandKindCode::kDisarm, "").pending);
  ticks_s(0.1);
  ASSERT_TRUE(send(CommandKindCode::kArm, "").pending);
  ticks_s(0.1);
  EXPECT_TRUE(fc.armed()) << "switch low, then high: armed again";
  EXPECT_FALSE(bench().faults().active(FaultKind::kFcRestart));
}

TEST_F(FaultTest, FcOverrunStallsOneControlLoopAndShowsInTheCommandGaps) {
  make(true);
  ASSERT_TRUE(fly_off_the_stand());
  ticks_s(0.3);
  constexpr double kStallMs = 30.0;
  auto max_gap_ms = [this] {
    std::int64_t last = -1, max_gap = 0;
    for (const SeenFrame& f : probe_->frames) {
      if (f.data_type_id != kRawCommand || f.source != config_.can.fc_node_id) continue;
      const bool start = (f.frame.data[f.frame.length - 1u] & 0x80) != 0;
      if (!start) continue;
      if (last >= 0) max_gap = std::max(max_gap, f.wall_ns - last);
      last = f.wall_ns;
    }
    return static_cast<double>(max_gap) * 1e-6;
  };
  probe_->clear();
  ticks_s(0.2);
  const double before_ms = max_gap_ms();
  // Not cleared: the stalled step is the inject tick's, and its gap is to the command before.
  inject("fc_overrun", {kStallMs});
  ticks_s(0.2);
  const double after_ms = max_gap_ms();
  std::printf("RawCommand gap max: %.2f ms before, %.2f ms with fc_overrun %.0f ms\n", before_ms,
              after_ms, kStallMs);
  EXPECT_GE(after_ms, kStallMs);
  EXPECT_LT(before_ms, kStallMs);
  EXPECT_EQ(harness_->fc()->counters().overruns_injected, 1u);
  EXPECT_GE(harness_->fc()->counters().max_step_ns, 30'000'000);
  EXPECT_TRUE(harness_->fc()->armed()) << "one late step at this rate is no failsafe";
}

// --- bus traffic --------------------------------------------------------------------------------

TEST_F(FaultTest, BabblingNodeSendsItsRateAtItsPriorityWithinOneFramePerTick) {
  make(false);
  ticks_s(0.1);
  constexpr double kRateHz = 2500.0;
  inject("babbling_node", {kRateHz, 3});
  const int node = bench().babbling_node_id();
  EXPECT_EQ(node, 126);
  probe_->clear();
  const double per_tick = kRateHz / config_.physics_rate_hz;
  std::size_t total = 0;
  const int n_ticks = static_cast<int>(config_.physics_rate_hz);
  for (int i = 0; i < n_ticks; ++i) {
    const std::size_t before = probe_->count(20302, node);
    harness_->tick();
    const double in_tick = static_cast<double>(probe_->count(20302, node) - before);
    EXPECT_LE(std::abs(in_tick - per_tick), 1.0) << "tick " << i;
  }
  total = probe_->count(20302, node);
  EXPECT_NEAR(static_cast<double>(total), kRateHz, 1.0);
  for (const SeenFrame& f : probe_->frames) {
    if (f.source == node) {
      EXPECT_EQ(f.frame.id >> 24, 3u) << "priority";
    }
  }
  clear("babbling_node");
  probe_->clear();
  ticks_s(0.1);
  EXPECT_EQ(probe_->count(20302, node), 0u);
}

TEST_F(FaultTest, BusLoadAddsLoadPercentToTheBusStatistics) {
  make(false);
  ticks_s(0.1);
  auto load_percent = [this](int only_node) {
    BusStatistics stats(
        {config_.can.bitrate_bps, std::max(config_.can.data_bitrate_bps, config_.can.bitrate_bps),
         config_.can.data_bitrate_bps > config_.can.bitrate_bps},
        config_.can.load_stuffing);
    for (const SeenFrame& f : probe_->frames) {
      if (only_node < 0 || f.source == only_node) stats.add(f.frame);
    }
    return stats.take(1.0).load_percent;
  };
  probe_->clear();
  ticks_s(1.0);
  const double base = load_percent(-1);
  inject("bus_load", {30.0});
  const int node = bench().bus_load_node_id();
  EXPECT_EQ(node, 125);
  probe_->clear();
  ticks_s(1.0);
  const double filler = load_percent(node);
  const double total = load_percent(-1);
  std::printf("bus load: %.2f %% before, %.2f %% with bus_load 30 (filler alone %.2f %%)\n", base,
              total, filler);
  EXPECT_NEAR(filler, 30.0, 0.2);
  EXPECT_NEAR(total - base, 30.0, 1.0);
  for (const SeenFrame& f : probe_->frames) {
    if (f.source == node) {
      EXPECT_EQ(f.frame.id >> 24, 31u) << "lowest priority";
    }
  }
}

}  // namespace
}  // namespace hilbench::server
