// CommandHandler (command_handler.hpp) in front of a real RealtimeBench on the in-process bus,
// with hexa-fc's flight controller node on the same bus: validation (each kind, ranges, non-finite
// values, profile names, configuration keys), routing (the real-time queue, model installs, the
// pump's recording), and what the real-time side does with each command once ticked.
#include "hilbench/server/command_handler.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include "hilbench/dds_types/Command.h"
#include "realtime_bench_harness.hpp"
#include "server_test_support.hpp"

namespace hilbench::server {
namespace {

using namespace hilbench::server::testing;

constexpr double kRad = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

class CommandHandlerTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    tree_ = load_config_dir(kConfigDir);
    for (const std::string& a : extra_) tree_.apply_assignment(a, "test");
    config_ = build_bench_config(tree_);
    RealtimeBenchOptions options;
    harness_ = std::make_unique<InprocBench>(config_, options, true);
    pump_ = std::make_unique<BenchPump>(bench(), 1.0, 0.5);
    RecordingSettings recording;
    recording.base_dir = (dir_ / "runs").string();
    recording.bench_id = "benchT";
    recording.bus = "inproc:vehicle";
    recording.config_lines = {"a: 1"};
    recording.meta = nlohmann::json::object();
    handler_ = std::make_unique<CommandHandler>(tree_, config_, bench(), *pump_, recording);
  }

  RealtimeBench& bench() { return harness_->bench(); }

  CommandReply send(CommandKindCode kind, std::array<double, 6> values = {},
                    const std::string& name = "", const std::string& text = "") {
    return send_kind(static_cast<int>(kind), values, name, text);
  }
  CommandReply send_kind(int kind, std::array<double, 6> values = {}, const std::string& name = "",
                         const std::string& text = "", const std::string& sender = "") {
    CommandRequest r;
    r.id = ++last_id_;
    r.kind = kind;
    r.values = values;
    r.name = name;
    r.text = text;
    r.sender = sender;
    return handler_->handle(r);
  }
  /// The next command on the real-time queue; fails when there is none.
  BenchCommand next_queued() {
    BenchCommand c;
    EXPECT_TRUE(bench().commands().try_pop(c)) << "nothing queued";
    return c;
  }
  bool queue_empty() {
    BenchCommand c;
    return !bench().commands().try_pop(c);
  }
  void expect_invalid(const CommandReply& r, std::initializer_list<std::string> parts) {
    EXPECT_FALSE(r.pending);
    EXPECT_EQ(r.result, CommandResultCode::kInvalid) << r.message;
    for (const std::string& p : parts) {
      EXPECT_TRUE(contains(r.message, p)) << "expected '" << p << "' in: " << r.message;
    }
  }
  void expect_pending(const CommandReply& r) {
    EXPECT_TRUE(r.pending) << r.message;
    EXPECT_EQ(r.result, CommandResultCode::kDone) << r.message;
  }
  /// Ticks until the vehicle is off the test stand (the flight controller armed and spins the
  /// motors); at most max_s of bench time.
  bool fly_off_the_stand(double max_s = 3.0) {
    const auto limit = static_cast<std::uint64_t>(max_s * config_.physics_rate_hz);
    for (std::uint64_t i = 0; i < limit; ++i) {
      harness_->tick();
      if (harness_->have_telemetry() && !harness_->telemetry().on_test_stand) return true;
    }
    return false;
  }
  std::uint64_t ticks_of(double s) const {
    return static_cast<std::uint64_t>(std::llround(s * config_.physics_rate_hz));
  }

  std::vector<std::string> extra_;  ///< assignments over the configuration (before SetUp)
  ConfigTree tree_;
  BenchConfig config_;
  std::unique_ptr<InprocBench> harness_;
  std::unique_ptr<BenchPump> pump_;
  std::unique_ptr<CommandHandler> handler_;
  std::uint32_t last_id_ = 0;
};

bool same_pose(const TelemetrySample& a, const TelemetrySample& b) {
  return a.position_ned_m == b.position_ned_m && a.velocity_ned_m_s == b.velocity_ned_m_s &&
         a.quaternion_wxyz == b.quaternion_wxyz && a.body_rate_rad_s == b.body_rate_rad_s;
}

// --- validation and routing --------------------------------------------------------------------

TEST_F(CommandHandlerTest, ValidRealtimeCommandsAreQueuedWithTheirId) {
  struct Case {
    CommandKindCode kind;
    BenchCommandKind queued;
  };
  for (const Case c : {Case{CommandKindCode::kReset, BenchCommandKind::kReset},
                       Case{CommandKindCode::kArm, BenchCommandKind::kArm},
                       Case{CommandKindCode::kDisarm, BenchCommandKind::kDisarm},
                       Case{CommandKindCode::kPause, BenchCommandKind::kPause},
                       Case{CommandKindCode::kResume, BenchCommandKind::kResume},
                       Case{CommandKindCode::kShutdown, BenchCommandKind::kShutdown}}) {
    const CommandReply r = send(c.kind);
    expect_pending(r);
    const BenchCommand q = next_queued();
    EXPECT_EQ(q.id, last_id_) << command_kind_name(static_cast<int>(c.kind));
    EXPECT_EQ(q.kind, c.queued) << command_kind_name(static_cast<int>(c.kind));
  }
  expect_pending(send(CommandKindCode::kSetReference, {5.0, -3.0, 10.0, 12.0}));
  BenchCommand q = next_queued();
  EXPECT_EQ(q.id, last_id_);
  EXPECT_EQ(q.kind, BenchCommandKind::kSetReference);
  EXPECT_EQ(q.values, (std::array<double, 4>{5.0, -3.0, 10.0, 12.0}));
  expect_pending(send(CommandKindCode::kSetRcProfile, {}, "", "mission"));
  q = next_queued();
  EXPECT_EQ(q.kind, BenchCommandKind::kSetRcProfile);
  EXPECT_EQ(q.profile, 1);
  expect_pending(send(CommandKindCode::kSetRcProfile, {}, "", "config"));
  q = next_queued();
  EXPECT_EQ(q.kind, BenchCommandKind::kSetRcProfile);
  EXPECT_EQ(q.profile, 0);
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, CommandKindNamesFollowCommandIdl) {
  EXPECT_STREQ(command_kind_name(0), "RESET");
  EXPECT_STREQ(command_kind_name(static_cast<int>(CommandKindCode::kSetPerturbation)),
               "SET_PERTURBATION");
  EXPECT_STREQ(command_kind_name(static_cast<int>(CommandKindCode::kShutdown)), "SHUTDOWN");
  EXPECT_EQ(static_cast<int>(CommandKindCode::kInjectFault),
            static_cast<int>(hilbench::COMMAND_INJECT_FAULT));
  EXPECT_EQ(static_cast<int>(CommandKindCode::kSetParameter),
            static_cast<int>(hilbench::COMMAND_SET_PARAMETER));
  EXPECT_STREQ(command_kind_name(static_cast<int>(hilbench::COMMAND_SET_REFERENCE_PROGRAM)),
               "SET_REFERENCE_PROGRAM");
  EXPECT_STREQ(command_kind_name(static_cast<int>(hilbench::COMMAND_SET_REFERENCE_PROGRAM) + 1),
               "ADVANCE");
  EXPECT_EQ(static_cast<int>(CommandKindCode::kAdvance),
            static_cast<int>(hilbench::COMMAND_ADVANCE));
  EXPECT_STREQ(command_kind_name(static_cast<int>(hilbench::COMMAND_ADVANCE)), "ADVANCE");
  EXPECT_STREQ(command_kind_name(static_cast<int>(hilbench::COMMAND_ADVANCE) + 1), "UNKNOWN");
  EXPECT_STREQ(command_kind_name(-1), "UNKNOWN");
}

TEST_F(CommandHandlerTest, SetReferenceAtTheLimitsIsAccepted) {
  const double tilt = config_.can.rc_max_tilt_deg;
  const double yaw = config_.can.rc_max_yaw_deg;
  expect_pending(send(CommandKindCode::kSetReference, {tilt, -tilt, yaw, 500.0}));
  expect_pending(send(CommandKindCode::kSetReference, {-tilt, tilt, -yaw, 0.0}));
  next_queued();
  next_queued();
}

TEST_F(CommandHandlerTest, SetReferenceOutOfRangeNamesTheValueAndTheLimit) {
  const double tilt = config_.can.rc_max_tilt_deg;
  const double yaw = config_.can.rc_max_yaw_deg;
  struct Case {
    std::array<double, 6> values;
    int index;
    std::string limit;
  };
  for (const Case& c :
       {Case{{tilt + 0.5, 0, 0, 1}, 0, "+/-" + text(tilt)},
        Case{{0, -(tilt + 0.5), 0, 1}, 1, "+/-" + text(tilt)},
        Case{{0, 0, yaw + 0.5, 1}, 2, "+/-" + text(yaw)},
        Case{{0, 0, -(yaw + 0.5), 1}, 2, "+/-" + text(yaw)}, Case{{0, 0, 0, 500.5}, 3, "[0, 500]"},
        Case{{0, 0, 0, -0.1}, 3, "[0, 500]"}}) {
    const CommandReply r = send(CommandKindCode::kSetReference, c.values);
    expect_invalid(r, {"values[" + std::to_string(c.index) + "]", c.limit,
                       text(c.values[static_cast<std::size_t>(c.index)])});
  }
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, SetReferenceWithNonFiniteValuesIsInvalid) {
  for (int i = 0; i < 4; ++i) {
    for (const double bad : {kNaN, kInf, -kInf}) {
      std::array<double, 6> values{0, 0, 0, 1, 0, 0};
      values[static_cast<std::size_t>(i)] = bad;
      expect_invalid(send(CommandKindCode::kSetReference, values),
                     {"values[" + std::to_string(i) + "]"});
    }
  }
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, SetRcProfileWithAnUnknownTextNamesTheAllowedOnes) {
  for (const std::string bad : {"", "Mission", "missions", "hold"}) {
    expect_invalid(send(CommandKindCode::kSetRcProfile, {}, "", bad),
                   {"'" + bad + "'", "\"config\"", "\"mission\""});
  }
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, SetPerturbationWithAnUnknownKeyOrBadValueIsInvalidNamingTheKey) {
  expect_invalid(send(CommandKindCode::kSetPerturbation, {1.0}, "no_such_key"),
                 {"perturbation.no_such_key"});
  expect_invalid(send(CommandKindCode::kSetPerturbation, {-1.0}, "mass_scale"),
                 {"perturbation.mass_scale"});
  expect_invalid(send(CommandKindCode::kSetPerturbation, {0.0}, "inertia_scale"),
                 {"perturbation.inertia_scale"});
  expect_invalid(send(CommandKindCode::kSetPerturbation, {1.5}, "effectiveness_delta.yaw"),
                 {"perturbation.effectiveness_delta.yaw"});
  expect_invalid(send(CommandKindCode::kSetPerturbation, {kNaN}, "mass_scale"),
                 {"perturbation.mass_scale"});
  expect_invalid(send(CommandKindCode::kSetPerturbation, {1.0}, ""), {"perturbation."});
  expect_invalid(send(CommandKindCode::kSetPerturbation, {1.0}, "mass_scale=2"), {"perturbation."});
  EXPECT_TRUE(queue_empty());
  // None of them installed a model: a valid one is accepted now.
  expect_pending(send(CommandKindCode::kSetPerturbation, {1.1}, "mass_scale"));
}

TEST_F(CommandHandlerTest, SetDisturbanceWithAnUnknownAxisOrBadValueIsInvalid) {
  expect_invalid(send(CommandKindCode::kSetDisturbance, {1, 1, 0}, "altitude"),
                 {"'altitude'", "pitch, roll or yaw"});
  expect_invalid(send(CommandKindCode::kSetDisturbance, {1, 1, 0}, ""), {"pitch, roll or yaw"});
  expect_invalid(send(CommandKindCode::kSetDisturbance, {kNaN, 1, 0}, "roll"),
                 {"disturbance.sine.roll.amplitude_rad_s2"});
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, AModelChangeIsInstalledAndASecondOneIsRefusedUntilAdopted) {
  const CommandReply first = send(CommandKindCode::kSetDisturbance, {1.0, 5.0, 0.5}, "pitch");
  expect_pending(first);
  const std::uint32_t first_id = last_id_;
  BenchCommand q = next_queued();
  EXPECT_EQ(q.kind, BenchCommandKind::kSetModel);
  EXPECT_EQ(q.id, first_id);

  const CommandReply second = send(CommandKindCode::kSetPerturbation, {1.1}, "mass_scale");
  EXPECT_FALSE(second.pending);
  EXPECT_EQ(second.result, CommandResultCode::kRefused) << second.message;
  EXPECT_TRUE(contains(second.message, "SET_PERTURBATION")) << second.message;
  EXPECT_TRUE(queue_empty());
  const CommandReply third = send(CommandKindCode::kSetDisturbance, {1.0, 5.0, 0.5}, "yaw");
  EXPECT_EQ(third.result, CommandResultCode::kRefused) << third.message;

  harness_->tick();  // adopts the pending model
  const CommandReply fourth = send(CommandKindCode::kSetPerturbation, {1.1}, "mass_scale");
  expect_pending(fourth);
  q = next_queued();
  EXPECT_EQ(q.kind, BenchCommandKind::kSetModel);
  EXPECT_EQ(q.id, last_id_);
  harness_->tick();
  // And a third model replaces the second (the first is freed: the sanitizer build sees leaks).
  expect_pending(send(CommandKindCode::kSetPerturbation, {0.9}, "mass_scale"));
  harness_->tick();
  expect_pending(send(CommandKindCode::kSetPerturbation, {1.0}, "mass_scale"));
}

TEST_F(CommandHandlerTest, UnknownKindsAreInvalid) {
  for (const int kind : {-1, static_cast<int>(hilbench::COMMAND_ADVANCE) + 1, 99}) {
    expect_invalid(send_kind(kind), {"unknown command kind " + std::to_string(kind)});
  }
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, StartRecordingWithATextIsInvalid) {
  expect_invalid(send(CommandKindCode::kStartRecording, {}, "", "/tmp/elsewhere"),
                 {"START_RECORDING", "text"});
  EXPECT_TRUE(pump_->recording_path().empty());
}

TEST_F(CommandHandlerTest, StopRecordingWhileNotRecordingIsRefused) {
  const CommandReply r = send(CommandKindCode::kStopRecording);
  EXPECT_FALSE(r.pending);
  EXPECT_EQ(r.result, CommandResultCode::kRefused) << r.message;
  EXPECT_TRUE(contains(r.message, "not recording")) << r.message;
}

TEST_F(CommandHandlerTest, RecordingStartsAndStopsThroughThePump) {
  const CommandReply start = send(CommandKindCode::kStartRecording);
  EXPECT_FALSE(start.pending);
  EXPECT_EQ(start.result, CommandResultCode::kDone) << start.message;
  EXPECT_TRUE(queue_empty());  // not a real-time command
  std::atomic<bool> stop{false};
  std::thread pump([&] { pump_->run(stop); });
  auto wait_for = [](const std::function<bool()>& done) {
    for (int i = 0; i < 2000 && !done(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return done();
  };
  const bool started = wait_for([&] { return !pump_->recording_path().empty(); });
  const std::string folder = pump_->recording_path();
  if (started) {
    EXPECT_EQ(fs::path(folder).parent_path(), dir_ / "runs");
    const CommandReply again = send(CommandKindCode::kStartRecording);
    EXPECT_EQ(again.result, CommandResultCode::kRefused) << again.message;
    EXPECT_TRUE(contains(again.message, folder)) << again.message;
    const CommandReply stop_reply = send(CommandKindCode::kStopRecording);
    EXPECT_EQ(stop_reply.result, CommandResultCode::kDone) << stop_reply.message;
    EXPECT_TRUE(wait_for([&] { return pump_->recording_path().empty(); }));
  }
  stop.store(true);
  pump.join();
  ASSERT_TRUE(started) << pump_->recording_error();
  EXPECT_TRUE(fs::exists(fs::path(folder) / "summary.json"));
  EXPECT_TRUE(fs::exists(fs::path(folder) / "meta.json"));
}

TEST_F(CommandHandlerTest, ArmIsRefusedWhilePaused) {
  expect_pending(send(CommandKindCode::kPause));
  const CommandReply arm = send(CommandKindCode::kArm);
  EXPECT_EQ(arm.result, CommandResultCode::kRefused) << arm.message;
  EXPECT_TRUE(contains(arm.message, "RESUME")) << arm.message;
  expect_pending(send(CommandKindCode::kResume));
  expect_pending(send(CommandKindCode::kArm));
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kPause);
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kResume);
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kArm);
  EXPECT_TRUE(queue_empty());
}

// The real-time side ends a pause at a reset (realtime_bench.cpp: kReset clears paused_); the
// handler must not go on refusing ARM as if the bench were still paused.
TEST_F(CommandHandlerTest, ResetEndsAPauseAndArmIsAcceptedAgain) {
  expect_pending(send(CommandKindCode::kPause));
  expect_pending(send(CommandKindCode::kReset));
  harness_->ticks(harness_->rc_periods(1));
  EXPECT_FALSE(harness_->telemetry().paused);
  expect_pending(send(CommandKindCode::kArm));
}

// A PAUSE the full queue refused did not pause the bench: ARM is not refused for it.
TEST_F(CommandHandlerTest, ARefusedPauseDoesNotCountAsAPause) {
  const std::size_t capacity = bench().commands().capacity();
  for (std::size_t i = 0; i < capacity; ++i) expect_pending(send(CommandKindCode::kDisarm));
  EXPECT_EQ(send(CommandKindCode::kPause).result, CommandResultCode::kRefused);
  harness_->ticks(capacity);  // the queue drains
  const CommandReply arm = send(CommandKindCode::kArm);
  EXPECT_TRUE(arm.pending) << arm.message;
}

// A model change the full queue refused must not be installed behind the refusal: it would be
// adopted at the next tick while its sender was told it was not, and it would block the retry.
TEST_F(CommandHandlerTest, AModelChangeRefusedForAFullQueueInstallsNothing) {
  const std::size_t capacity = bench().commands().capacity();
  for (std::size_t i = 0; i < capacity; ++i) expect_pending(send(CommandKindCode::kDisarm));
  const CommandReply refused = send(CommandKindCode::kSetPerturbation, {1.2}, "mass_scale");
  EXPECT_FALSE(refused.pending);
  EXPECT_EQ(refused.result, CommandResultCode::kRefused) << refused.message;
  EXPECT_TRUE(contains(refused.message, "retry")) << refused.message;
  next_queued();  // room for one again, no tick in between
  const CommandReply retry = send(CommandKindCode::kSetPerturbation, {1.2}, "mass_scale");
  EXPECT_TRUE(retry.pending) << retry.message;
}

TEST_F(CommandHandlerTest, AFullQueueRefusesAndSaysRetry) {
  const std::size_t capacity = bench().commands().capacity();
  for (std::size_t i = 0; i < capacity; ++i) expect_pending(send(CommandKindCode::kDisarm));
  const CommandReply r = send(CommandKindCode::kDisarm);
  EXPECT_EQ(r.result, CommandResultCode::kRefused) << r.message;
  EXPECT_TRUE(contains(r.message, "retry")) << r.message;
}

// --- what the real-time side does with them ----------------------------------------------------

TEST_F(CommandHandlerTest, EveryQueuedCommandGetsItsOutcomeAtMostFourPerTick) {
  struct Sent {
    std::uint32_t id;
    std::string expect;
  };
  std::vector<Sent> sent;
  auto post = [&](CommandReply r, const std::string& expect) {
    expect_pending(r);
    sent.push_back({last_id_, expect});
  };
  post(send(CommandKindCode::kDisarm), "arm switch off");
  post(send(CommandKindCode::kArm), "arm switch on");
  post(send(CommandKindCode::kSetReference, {5, -3, 10, 12}), "holding pitch 5.00");
  post(send(CommandKindCode::kSetRcProfile, {}, "", "mission"), "default mission");
  post(send(CommandKindCode::kSetRcProfile, {}, "", "config"), "configured reference");
  post(send(CommandKindCode::kPause), "paused");
  post(send(CommandKindCode::kResume), "resumed");
  post(send(CommandKindCode::kSetDisturbance, {1.0, 5.0, 0.0}, "yaw"), "new model");
  post(send(CommandKindCode::kReset), "reset");
  harness_->tick();
  EXPECT_EQ(harness_->outcome_count(), 4u);
  harness_->tick();
  EXPECT_EQ(harness_->outcome_count(), 8u);
  harness_->tick();
  ASSERT_EQ(harness_->outcome_count(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const CommandOutcome& o = harness_->outcome(i);
    EXPECT_EQ(o.id, sent[i].id) << "in order";
    EXPECT_TRUE(o.done) << sent[i].expect;
    const std::string message(text_of(o.message));
    EXPECT_TRUE(contains(message, sent[i].expect))
        << "expected '" << sent[i].expect << "' in " << message;
  }
  EXPECT_FALSE(bench().shutdown_requested());
}

TEST_F(CommandHandlerTest, SetReferenceChangesThePilotsSetpoint) {
  harness_->ticks(harness_->rc_periods(2));
  EXPECT_EQ(bench().bus_side().program().mode(), ReferenceMode::kConfigSignals);
  expect_pending(send(CommandKindCode::kSetReference, {5.0, -3.0, 10.0, 12.0}));
  harness_->ticks(harness_->rc_periods(2));
  ASSERT_NE(harness_->outcome_of(last_id_), nullptr);
  EXPECT_EQ(bench().bus_side().program().mode(), ReferenceMode::kHold);
  const PilotSetpoint& sp = bench().bus_side().setpoint();
  EXPECT_DOUBLE_EQ(sp.attitude.angle_rad[0], 5.0 * kRad);
  EXPECT_DOUBLE_EQ(sp.attitude.angle_rad[1], -3.0 * kRad);
  EXPECT_DOUBLE_EQ(sp.attitude.angle_rad[2], 10.0 * kRad);
  EXPECT_EQ(sp.altitude_m, 12.0);
  EXPECT_EQ(sp.phase, -1);
  ASSERT_TRUE(harness_->have_telemetry());
  EXPECT_NEAR(harness_->telemetry().reference_deg[0], 5.0, 1e-9);
  EXPECT_NEAR(harness_->telemetry().reference_deg[1], -3.0, 1e-9);
  EXPECT_NEAR(harness_->telemetry().reference_deg[2], 10.0, 1e-9);
  EXPECT_EQ(harness_->telemetry().altitude_reference_m, 12.0);
}

TEST_F(CommandHandlerTest, SetRcProfileSwitchesBetweenMissionAndConfigSignals) {
  harness_->ticks(harness_->rc_periods(3));
  expect_pending(send(CommandKindCode::kSetRcProfile, {}, "", "mission"));
  const double at_s = bench().time_s() + 1.0 / config_.physics_rate_hz;  // applied next tick
  harness_->ticks(harness_->rc_periods(2));
  const ReferenceProgram& p = bench().bus_side().program();
  ASSERT_EQ(p.mode(), ReferenceMode::kMission);
  EXPECT_NEAR(p.start_time_s(), at_s, 1.5 / config_.physics_rate_hz);
  EXPECT_EQ(p.mission_points().count, default_mission().count);
  EXPECT_GE(bench().bus_side().setpoint().phase, 0);
  EXPECT_EQ(harness_->telemetry().mission_phase, bench().bus_side().setpoint().phase);
  expect_pending(send(CommandKindCode::kSetRcProfile, {}, "", "config"));
  harness_->ticks(harness_->rc_periods(2));
  EXPECT_EQ(bench().bus_side().program().mode(), ReferenceMode::kConfigSignals);
  EXPECT_EQ(bench().bus_side().setpoint().phase, -1);
}

TEST_F(CommandHandlerTest, ArmAndDisarmMoveTheArmSwitch) {
  EXPECT_TRUE(bench().bus_side().program().armed_switch());
  expect_pending(send(CommandKindCode::kDisarm));
  harness_->ticks(harness_->rc_periods(2));
  EXPECT_FALSE(bench().bus_side().program().armed_switch());
  EXPECT_FALSE(bench().bus_side().setpoint().armed);
  EXPECT_FALSE(harness_->telemetry().arm_switch);
  expect_pending(send(CommandKindCode::kArm));
  harness_->ticks(harness_->rc_periods(2));
  EXPECT_TRUE(bench().bus_side().program().armed_switch());
  EXPECT_TRUE(bench().bus_side().setpoint().armed);
  // A new reference keeps the switch where it is.
  expect_pending(send(CommandKindCode::kDisarm));
  expect_pending(send(CommandKindCode::kSetReference, {1, 1, 1, 5}));
  expect_pending(send(CommandKindCode::kSetRcProfile, {}, "", "mission"));
  harness_->ticks(harness_->rc_periods(2));
  EXPECT_FALSE(bench().bus_side().program().armed_switch());
  EXPECT_FALSE(bench().bus_side().setpoint().armed);
}

TEST_F(CommandHandlerTest, TheFlightControllerArmsAndReleasesTheVehicle) {
  ASSERT_TRUE(fly_off_the_stand()) << "the flight controller never spun the motors";
  EXPECT_TRUE(harness_->fc()->armed());
  EXPECT_TRUE(harness_->telemetry().flight_controller_seen);
  EXPECT_GE(bench().metrics().flight_controller_seen_at_s, 0.0);
}

TEST_F(CommandHandlerTest, PauseHoldsThePlantAndResumeReleasesIt) {
  ASSERT_TRUE(fly_off_the_stand());
  harness_->ticks(ticks_of(0.3));
  const TelemetrySample flying = harness_->telemetry();
  harness_->ticks(ticks_of(0.1));
  ASSERT_FALSE(same_pose(flying, harness_->telemetry())) << "the vehicle does not move";

  expect_pending(send(CommandKindCode::kPause));
  harness_->ticks(ticks_of(0.02));
  ASSERT_NE(harness_->outcome_of(last_id_), nullptr);
  const TelemetrySample held = harness_->telemetry();
  EXPECT_TRUE(held.paused);
  harness_->ticks(ticks_of(0.5));
  const TelemetrySample later = harness_->telemetry();
  EXPECT_GT(later.tick, held.tick);
  EXPECT_GT(later.sim_ns, held.sim_ns);
  EXPECT_TRUE(same_pose(held, later));
  EXPECT_EQ(held.euler_deg, later.euler_deg);
  EXPECT_TRUE(later.paused);

  expect_pending(send(CommandKindCode::kResume));
  harness_->ticks(ticks_of(0.2));
  EXPECT_FALSE(harness_->telemetry().paused);
  EXPECT_FALSE(same_pose(held, harness_->telemetry()));
}

TEST_F(CommandHandlerTest, ResetReturnsToTheInitialState) {
  // Disarmed from the first tick: the flight controller does not fly, the vehicle stays on the
  // test stand in its initial state.
  expect_pending(send(CommandKindCode::kDisarm));
  harness_->ticks(harness_->rc_periods(3));
  ASSERT_TRUE(harness_->have_telemetry());
  const TelemetrySample initial = harness_->telemetry();
  ASSERT_TRUE(initial.on_test_stand);
  EXPECT_FALSE(harness_->fc()->armed());
  expect_pending(send(CommandKindCode::kArm));
  ASSERT_TRUE(fly_off_the_stand());
  harness_->ticks(ticks_of(1.0));
  ASSERT_FALSE(same_pose(initial, harness_->telemetry()));
  const std::int64_t flown_at_ns = harness_->telemetry().sim_ns;

  // Disarmed first, so that the flight controller does not release the vehicle again at once.
  expect_pending(send(CommandKindCode::kDisarm));
  harness_->ticks(harness_->rc_periods(3));
  EXPECT_FALSE(harness_->fc()->armed());
  const std::uint64_t events_before = harness_->events();
  expect_pending(send(CommandKindCode::kReset));
  const std::uint32_t reset_id = last_id_;
  harness_->ticks(harness_->rc_periods(2));
  const CommandOutcome* o = harness_->outcome_of(reset_id);
  ASSERT_NE(o, nullptr);
  EXPECT_TRUE(o->done);
  EXPECT_GT(harness_->events(), events_before);
  const TelemetrySample after = harness_->telemetry();
  EXPECT_TRUE(after.on_test_stand);
  EXPECT_FALSE(after.flight_controller_seen);
  EXPECT_EQ(bench().metrics().flight_controller_seen_at_s, -1.0);
  EXPECT_EQ(bench().metrics().flight_ticks, 0u);
  EXPECT_TRUE(same_pose(initial, after));
  EXPECT_EQ(after.euler_deg, initial.euler_deg);
  // Bench time goes on (node schedules, command timeouts and transfer sessions run on it).
  EXPECT_GT(after.sim_ns, flown_at_ns);

  // DISARM then ARM is the rising edge the flight controller needs to fly again.
  expect_pending(send(CommandKindCode::kArm));
  EXPECT_TRUE(fly_off_the_stand()) << "not released after ARM";
}

TEST_F(CommandHandlerTest, ShutdownIsRequestedByTheRealtimeSide) {
  expect_pending(send(CommandKindCode::kShutdown));
  EXPECT_FALSE(bench().shutdown_requested());  // not before a tick applied it
  harness_->tick();
  EXPECT_TRUE(bench().shutdown_requested());
  const CommandOutcome* o = harness_->outcome_of(last_id_);
  ASSERT_NE(o, nullptr);
  EXPECT_TRUE(o->done);
}

}  // namespace
}  // namespace hilbench::server

// --- campaign commands: SET_PARAMETER, SET_REFERENCE_PROGRAM ----------------------------------

namespace hilbench::server {
namespace {

TEST_F(CommandHandlerTest, SetParameterOfTheModelInstallsIt) {
  expect_pending(send(CommandKindCode::kSetParameter, {1.1}, "perturbation.mass_scale"));
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kSetModel);
  harness_->tick();
  expect_pending(send(CommandKindCode::kSetParameter, {7}, "bench.seed"));
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kSetModel);
}

TEST_F(CommandHandlerTest, SetParameterOutsideTheModelIsInvalidNamingTheKey) {
  expect_invalid(send(CommandKindCode::kSetParameter, {}, "can.link", "direct"),
                 {"can.link", "not a key of the bench's model"});
  // A flight controller's key: refused by a bench that does not own its flight controller.
  const CommandReply r = send(CommandKindCode::kSetParameter, {}, "controller.mode", "lqr");
  EXPECT_FALSE(r.pending);
  EXPECT_EQ(r.result, CommandResultCode::kRefused) << r.message;
  EXPECT_TRUE(contains(r.message, "controller.mode")) << r.message;
  EXPECT_TRUE(contains(r.message, "hilbench serve --fc")) << r.message;
  expect_invalid(send(CommandKindCode::kSetParameter, {1}, "perturbation.no_such_key"),
                 {"perturbation.no_such_key"});
  expect_invalid(send(CommandKindCode::kSetParameter, {1}, "perturbation.mass_scale=2"),
                 {"not a key"});
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, SetParameterWithoutANameGoesBackToTheStartupConfiguration) {
  expect_pending(send(CommandKindCode::kSetParameter, {1.5}, "perturbation.mass_scale"));
  (void)next_queued();
  harness_->tick();
  auto mass_scale = [&] {
    const ConfigEntry* e = handler_->tree().find("perturbation.mass_scale");
    return e == nullptr ? std::string("(startup default)") : e->value.Scalar();
  };
  EXPECT_EQ(mass_scale(), "1.5");
  const std::string startup = [&] {
    const ConfigEntry* e = tree_.find("perturbation.mass_scale");
    return e == nullptr ? std::string("(startup default)") : e->value.Scalar();
  }();
  expect_pending(send(CommandKindCode::kSetParameter));
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kSetModel);
  EXPECT_EQ(mass_scale(), startup);
  harness_->tick();
  expect_pending(send(CommandKindCode::kSetParameter));  // a restore of a restore is fine
}

TEST_F(CommandHandlerTest, SetReferenceProgramQueuesTheDecodedReferences) {
  expect_pending(send(CommandKindCode::kSetReferenceProgram, {}, "",
                      "step:0,5,0.5;sine:0,2,1,0;hold:-3;alt=2.5"));
  const BenchCommand q = next_queued();
  EXPECT_EQ(q.kind, BenchCommandKind::kSetReferenceProgram);
  EXPECT_EQ(q.reference.axes[0].kind, ShapeKind::kStep);
  EXPECT_DOUBLE_EQ(q.reference.axes[0].amplitude_deg, 5.0);
  EXPECT_EQ(q.reference.axes[1].kind, ShapeKind::kSine);
  EXPECT_DOUBLE_EQ(q.reference.axes[2].offset_deg, -3.0);
  EXPECT_DOUBLE_EQ(q.reference.altitude_m, 2.5);
}

TEST_F(CommandHandlerTest, SetReferenceProgramRefusesBadTextAndAnglesBeyondTheSticks) {
  expect_invalid(send(CommandKindCode::kSetReferenceProgram, {}, "", "hold:0;alt=1"),
                 {"SET_REFERENCE_PROGRAM", "parts"});
  const double beyond = config_.can.rc_max_tilt_deg + 1.0;
  expect_invalid(send(CommandKindCode::kSetReferenceProgram, {}, "",
                      "hold:0;step:0," + std::to_string(beyond) + ",1;hold:0;alt=-1"),
                 {"roll reaches", "stick range"});
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, AStepProgramIsFlownFromTheTickThatAppliesIt) {
  ASSERT_TRUE(fly_off_the_stand());
  expect_pending(
      send(CommandKindCode::kSetReferenceProgram, {}, "", "step:0,4,0.5;hold:0;hold:0;alt=-1"));
  const double altitude_before = harness_->telemetry().altitude_reference_m;
  harness_->tick();  // applies it
  const double start_s = harness_->telemetry().sim_ns * 1e-9;
  double before = 99, after = -99;
  for (std::uint64_t i = 0; i < ticks_of(1.0); ++i) {
    harness_->tick();
    const TelemetrySample& t = harness_->telemetry();
    const double since = t.sim_ns * 1e-9 - start_s;
    if (since < 0.45) before = std::min(before, std::abs(t.reference_deg[0]));
    if (since > 0.6) after = t.reference_deg[0];
    EXPECT_NEAR(t.altitude_reference_m, altitude_before, 1e-9);  // alt=-1: unchanged
  }
  EXPECT_LT(before, 0.1);
  EXPECT_NEAR(after, 4.0, 0.1);  // the sticks quantize to 1 us (~0.06 deg)
}

// --- ADVANCE and lockstep benches ----------------------------------------------------------------

TEST_F(CommandHandlerTest, AdvanceWithABadValueIsInvalid) {
  for (const double v : {0.0, -1.0, 3600.5, kNaN, kInf}) {
    expect_invalid(send(CommandKindCode::kAdvance, {v}), {"ADVANCE: values[0] = ", "(0, 3600]"});
  }
  EXPECT_TRUE(queue_empty());
}

TEST_F(CommandHandlerTest, AdvanceIsRefusedOnARealtimeBench) {
  const CommandReply r = send(CommandKindCode::kAdvance, {1.0});
  EXPECT_FALSE(r.pending);
  EXPECT_EQ(r.result, CommandResultCode::kRefused);
  EXPECT_EQ(r.message, "ADVANCE: this bench runs in real time (serve --lockstep for lockstep)");
  EXPECT_TRUE(queue_empty());
}

class LockstepCommandTest : public CommandHandlerTest {
 protected:
  void SetUp() override {
    extra_ = {"realtime.lockstep=true", "realtime.lockstep_fc_wait_s=0.005"};
    CommandHandlerTest::SetUp();
  }
  /// The outcome of command id, straight from the bench's queue (hold() and advance_pending()
  /// answer outside the harness's ticks); other outcomes are dropped.
  std::optional<CommandOutcome> take_outcome(std::uint32_t id) {
    CommandOutcome o;
    while (bench().outcomes().try_pop(o)) {
      if (o.id == id) return o;
    }
    return std::nullopt;
  }
  /// What the lockstep loop does while an ADVANCE runs; returns the ticks run.
  std::uint64_t advance_all(InprocBench& h) {
    std::uint64_t n = 0;
    while (h.bench().advance_pending()) {
      h.tick();
      h.bench().wait_for_flight_controller();
      ++n;
    }
    return n;
  }
  bool saw_event(const char* code) const {
    for (std::size_t i = 0; i < harness_->event_count(); ++i) {
      if (text_of(harness_->event(i).code) == code) return true;
    }
    return false;
  }
};

TEST_F(LockstepCommandTest, CommandsWhileHeldAreAppliedAtOnceAtTheHeldTime) {
  ASSERT_TRUE(bench().lockstep());
  bench().hold();
  EXPECT_FALSE(bench().advance_pending());
  EXPECT_EQ(bench().ticks(), 0u);
  expect_pending(send(CommandKindCode::kArm));
  const std::uint32_t arm = last_id_;
  bench().hold();  // no tick: applied and answered now
  std::optional<CommandOutcome> o = take_outcome(arm);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->done);
  EXPECT_EQ(o->sim_ns, 0);
  EXPECT_EQ(bench().ticks(), 0u);

  expect_pending(send(CommandKindCode::kAdvance, {0.5}));
  const std::uint32_t advance = last_id_;
  bench().hold();
  EXPECT_FALSE(take_outcome(advance).has_value());  // answered only at its target
  EXPECT_EQ(advance_all(*harness_), ticks_of(0.5));
  o = take_outcome(advance);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->done);
  EXPECT_EQ(o->sim_ns, 500'000'000);
  EXPECT_EQ(text_of(o->message), "advanced to t = 0.500000 s");
  EXPECT_NEAR(bench().time_s(), 0.5, 1e-12);

  // Held at 0.5 s: a reference program is timed from there, and answered with that stamp.
  expect_pending(
      send(CommandKindCode::kSetReferenceProgram, {}, "", "step:0,4,0.5;hold:0;hold:0;alt=-1"));
  const std::uint32_t program = last_id_;
  bench().hold();
  o = take_outcome(program);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->done);
  EXPECT_EQ(o->sim_ns, 500'000'000);
  EXPECT_TRUE(contains(std::string(text_of(o->message)), "t = 0.500000 s")) << text_of(o->message);
  EXPECT_EQ(bench().ticks(), ticks_of(0.5));
}

TEST_F(LockstepCommandTest, ASecondAdvanceWhileOneRunsIsRefused) {
  expect_pending(send(CommandKindCode::kAdvance, {1.0}));
  const std::uint32_t first = last_id_;
  bench().hold();
  ASSERT_TRUE(bench().advance_pending());
  expect_pending(send(CommandKindCode::kAdvance, {1.0}));
  const std::uint32_t second = last_id_;
  harness_->tick();  // takes the second
  const CommandOutcome* o = harness_->outcome_of(second);
  ASSERT_NE(o, nullptr);
  EXPECT_FALSE(o->done);
  EXPECT_EQ(text_of(o->message), "ADVANCE: another ADVANCE is running (to t = 1.000000 s)");
  EXPECT_EQ(advance_all(*harness_), ticks_of(1.0) - 1);
  const std::optional<CommandOutcome> done = take_outcome(first);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->sim_ns, 1'000'000'000);
}

TEST_F(LockstepCommandTest, TheBenchWaitsForTheFlightControllersAnswerAndStepsOnWithoutIt) {
  expect_pending(send(CommandKindCode::kArm));
  expect_pending(send(CommandKindCode::kAdvance, {3.0}));
  bench().hold();
  bench().hold();
  EXPECT_EQ(advance_all(*harness_), ticks_of(3.0));
  // Answered in time at every controller sample once it was heard: no timeout.
  const std::uint64_t steps = ticks_of(3.0) * static_cast<std::uint64_t>(config_.attitude.rate_hz) /
                              static_cast<std::uint64_t>(config_.physics_rate_hz);
  EXPECT_GT(bench().lockstep_fc_waits(), steps - 5);
  EXPECT_LE(bench().lockstep_fc_waits(), steps);
  EXPECT_EQ(bench().lockstep_fc_timeouts(), 0u);
  EXPECT_FALSE(harness_->telemetry().on_test_stand);  // it flies

  // The flight controller falls silent (its frames are not delivered): one timeout, one event,
  // and no more waiting until it is heard again.
  expect_pending(send(CommandKindCode::kAdvance, {0.2}));
  bench().hold();
  plant::TickTiming t;
  while (bench().advance_pending()) {
    bench().tick(t);
    bench().wait_for_flight_controller();
  }
  EXPECT_EQ(bench().lockstep_fc_timeouts(), 1u);
  harness_->tick();  // drains the events (and delivers the frames: the FC is heard again)
  EXPECT_TRUE(saw_event("lockstep_fc_timeout"));
  const std::uint64_t waits = bench().lockstep_fc_waits();
  expect_pending(send(CommandKindCode::kAdvance, {0.5}));
  bench().hold();
  advance_all(*harness_);
  EXPECT_GT(bench().lockstep_fc_waits(), waits);  // waiting again
  EXPECT_EQ(bench().lockstep_fc_timeouts(), 1u);
}

TEST_F(LockstepCommandTest, WithoutAFlightControllerTheBenchDoesNotWait) {
  RealtimeBenchOptions options;
  InprocBench solo(config_, options, false);
  BenchCommand c;
  c.id = 7;
  c.kind = BenchCommandKind::kAdvance;
  c.values[0] = 1.0;
  ASSERT_TRUE(solo.bench().commands().try_push(c));
  solo.bench().hold();
  EXPECT_EQ(advance_all(solo), ticks_of(1.0));
  EXPECT_EQ(solo.bench().lockstep_fc_waits(), 0u);
  EXPECT_EQ(solo.bench().lockstep_fc_timeouts(), 0u);
}

}  // namespace
}  // namespace hilbench::server

// --- a bench that owns its flight controller (serve --fc): staged keys, fc_restart -----------

namespace hilbench::server {
namespace {

/// Records what the handler asks of the flight-controller process; restart() fails on demand.
class RecordingHost final : public FlightControllerHost {
 public:
  const std::vector<std::string>& running_assignments() const override { return started_with; }
  std::string restart(const std::vector<std::string>& assignments) override {
    restarts.push_back(assignments);
    if (!failure.empty()) return failure;
    started_with = assignments;
    alive = true;
    return "";
  }
  bool running() override { return alive; }
  bool takes_config() const override { return takes; }
  std::string describe() const override { return "hexa-fc (pid 42)"; }

  std::vector<std::string> started_with;
  std::vector<std::vector<std::string>> restarts;
  std::string failure;
  bool alive = true;
  bool takes = true;  ///< hexa-fc
};

class OwnedFlightControllerTest : public CommandHandlerTest {
 protected:
  void SetUp() override {
    CommandHandlerTest::SetUp();
    handler_->set_flight_controller_host(&host_);
  }
  CommandReply set(const std::string& key, const std::string& value) {
    return send(CommandKindCode::kSetParameter, {}, key, value);
  }
  CommandReply staging(const std::string& word) {
    return send(CommandKindCode::kSetParameter, {}, "", word);
  }
  CommandReply fc_restart() { return send(CommandKindCode::kInjectFault, {}, "fc_restart"); }
  /// A run's keys staged and committed, and the model adopted by a tick.
  void apply_run(const std::vector<std::pair<std::string, std::string>>& keys) {
    expect_done_now(staging("begin"), "staging");
    for (const auto& [key, value] : keys) expect_done_now(set(key, value), "staged");
    expect_pending(staging("commit"));
    EXPECT_EQ(next_queued().kind, BenchCommandKind::kSetModel);
    harness_->tick();
  }
  void expect_done_now(const CommandReply& r, const std::string& part) {
    EXPECT_FALSE(r.pending) << r.message;
    EXPECT_EQ(r.result, CommandResultCode::kDone) << r.message;
    EXPECT_TRUE(contains(r.message, part)) << "expected '" << part << "' in: " << r.message;
  }
  RecordingHost host_;
};

TEST_F(OwnedFlightControllerTest, KeysSetOneByOneAreCheckedAloneSoStagingChecksThemTogether) {
  // The paper's moderate compensator: f_l = 50 above f_s = 10, but f_l = 50 alone is below the
  // startup f_s = 200, so setting it first fails on its own ...
  expect_invalid(set("controller.compensator.pitch.f_l_rad_s", "50"), {"f_l_rad_s", "f_s_rad_s"});
  // ... and staged, the pair is checked together at commit.
  expect_done_now(staging("begin"), "staging");
  expect_done_now(set("controller.compensator.pitch.f_l_rad_s", "50"), "staged");
  expect_done_now(set("controller.compensator.pitch.f_s_rad_s", "10"), "staged");
  expect_done_now(set("perturbation.mass_scale", "1.2"), "staged");
  EXPECT_TRUE(queue_empty());  // nothing applied before commit
  expect_pending(staging("commit"));
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kSetModel);
  EXPECT_EQ(handler_->tree().find("perturbation.mass_scale")->value.Scalar(), "1.2");
  EXPECT_EQ(handler_->staged_fc_assignments(),
            (std::vector<std::string>{"controller.compensator.pitch.f_l_rad_s=50",
                                      "controller.compensator.pitch.f_s_rad_s=10"}));
}

TEST_F(OwnedFlightControllerTest, ACommitWithABrokenRuleIsInvalidAndAppliesNothing) {
  apply_run({{"controller.mode", "lqr"}, {"perturbation.mass_scale", "1.3"}});  // in use ...
  // ... then a staging that breaks a rule: the commit applies none of it.
  expect_done_now(staging("begin"), "staging");
  expect_done_now(set("controller.compensator.roll.f_l_rad_s", "5"), "staged");
  expect_done_now(set("perturbation.mass_scale", "0.7"), "staged");
  expect_invalid(staging("commit"), {"controller.compensator.roll.f_l_rad_s", "f_s_rad_s"});
  EXPECT_TRUE(queue_empty());
  EXPECT_EQ(handler_->staged_fc_assignments(), (std::vector<std::string>{"controller.mode=lqr"}));
  EXPECT_EQ(handler_->tree().find("perturbation.mass_scale")->value.Scalar(), "1.3");
  // The staging is over: another commit has nothing to apply.
  const CommandReply again = staging("commit");
  EXPECT_EQ(again.result, CommandResultCode::kRefused) << again.message;
  EXPECT_TRUE(contains(again.message, "begin")) << again.message;
  expect_invalid(staging("apply"), {"'apply'", "begin", "commit"});
  expect_invalid(set("controller.rate_hz", "fast"), {"controller.rate_hz"});
}

TEST_F(OwnedFlightControllerTest, FcRestartStartsTheProcessWithTheStagedKeysOnlyWhenTheyChanged) {
  apply_run({{"controller.mode", "lqr"}, {"controller.feedback", "true_state"}});
  const CommandReply restarted = fc_restart();
  expect_done_now(restarted, "restarted hexa-fc (pid 42) with controller.mode=lqr");
  ASSERT_EQ(host_.restarts.size(), 1u);
  EXPECT_EQ(host_.restarts[0],
            (std::vector<std::string>{"controller.mode=lqr", "controller.feedback=true_state"}));
  EXPECT_TRUE(queue_empty());  // a process restart, not a RestartNode request
  // The same keys again: the process runs with them, so fc_restart is the RestartNode request.
  expect_pending(fc_restart());
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kInjectFault);
  EXPECT_EQ(host_.restarts.size(), 1u);
  // Back to the startup configuration: the next restart drops the keys.
  expect_pending(send(CommandKindCode::kSetParameter));
  (void)next_queued();
  harness_->tick();
  expect_done_now(fc_restart(), "the startup configuration");
  ASSERT_EQ(host_.restarts.size(), 2u);
  EXPECT_TRUE(host_.restarts[1].empty());
}

TEST_F(OwnedFlightControllerTest, TheModelKeysHexaFcReadsGoToItButNotThePlantsDeviation) {
  expect_done_now(staging("begin"), "staging");
  expect_done_now(set("sensors.imu.rate_hz", "500"), "staged");  // it counts samples at it
  expect_done_now(set("bench.seed", "7"), "staged");
  expect_done_now(set("perturbation.mass_scale", "1.2"), "staged");
  expect_done_now(set("controller.rate_hz", "250"), "staged");
  expect_pending(staging("commit"));
  EXPECT_EQ(handler_->staged_fc_assignments(),
            (std::vector<std::string>{"sensors.imu.rate_hz=500", "controller.rate_hz=250"}));
}

TEST_F(OwnedFlightControllerTest, AnotherProgramThanHexaFcTakesNoFlightControllerKeys) {
  host_.takes = false;
  const CommandReply r = set("controller.mode", "lqr");
  EXPECT_EQ(r.result, CommandResultCode::kRefused) << r.message;
  EXPECT_TRUE(contains(r.message, "is not hexa-fc")) << r.message;
  expect_pending(set("vehicle.mass_kg", "2.1"));  // the bench's model: its own
  EXPECT_TRUE(handler_->staged_fc_assignments().empty());
}

TEST_F(OwnedFlightControllerTest, AResetEndsAStagingLeftOpen) {
  expect_done_now(staging("begin"), "staging");
  expect_done_now(set("perturbation.mass_scale", "1.2"), "staged");
  expect_pending(send(CommandKindCode::kReset));  // a runner gone between begin and commit
  (void)next_queued();
  expect_pending(set("perturbation.mass_scale", "1.1"));  // applied, not staged
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kSetModel);
  const CommandReply commit = staging("commit");
  EXPECT_EQ(commit.result, CommandResultCode::kRefused) << commit.message;
}

TEST_F(OwnedFlightControllerTest, AStagingBelongsToItsSenderUntilItCommits) {
  const int kSet = static_cast<int>(CommandKindCode::kSetParameter);
  const auto from = [&](const std::string& sender, const std::string& name,
                        const std::string& text) {
    return send_kind(kSet, {}, name, text, sender);
  };
  expect_done_now(from("runner", "", "begin"), "staging");
  expect_done_now(from("runner", "perturbation.mass_scale", "1.2"), "staged");
  // Another sender (a CLI) can neither add a key, nor commit, nor restart or reset the staging.
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"perturbation.inertia_scale", "0.9"}, {"", "commit"}, {"", "begin"}, {"", ""}}) {
    SCOPED_TRACE(name + " " + text);
    const CommandReply r = from("cli", name, text);
    EXPECT_EQ(r.result, CommandResultCode::kRefused) << r.message;
    EXPECT_TRUE(contains(r.message, "staging a run's keys for sender 'runner'")) << r.message;
  }
  EXPECT_TRUE(queue_empty());
  expect_pending(from("runner", "", "commit"));  // the runner's keys only
  EXPECT_EQ(next_queued().kind, BenchCommandKind::kSetModel);
  EXPECT_EQ(handler_->tree().find("perturbation.mass_scale")->value.Scalar(), "1.2");
  const ConfigEntry* inertia = handler_->tree().find("perturbation.inertia_scale");
  EXPECT_TRUE(inertia == nullptr || inertia->value.Scalar() != "0.9");
  // The committed model adopted, then the staging is no one's: anyone may stage again.
  harness_->tick();
  expect_pending(from("cli", "perturbation.inertia_scale", "0.9"));
}

TEST_F(OwnedFlightControllerTest, AnExitedProcessIsStartedAgainAndAFailedStartIsRefused) {
  host_.alive = false;
  expect_done_now(fc_restart(), "restarted");
  EXPECT_EQ(host_.restarts.size(), 1u);
  host_.alive = false;
  host_.failure = "hexa-fc exited 2 at start";
  const CommandReply r = fc_restart();
  EXPECT_EQ(r.result, CommandResultCode::kRefused) << r.message;
  EXPECT_TRUE(contains(r.message, "exited 2 at start")) << r.message;
}

TEST_F(OwnedFlightControllerTest, TheTrueStateFeedbackOfARunReachesTheBenchsSideOfTheBus) {
  // controller.feedback true_state: the bench sends ahrs.Solution on controller ticks once the
  // committed model is in use (the startup configuration flies on the estimator).
  ASSERT_EQ(config_.feedback, FeedbackMode::kEstimator);
  auto solutions = [&] { return bench().bus_side().nodes().ahrs().core().counters().tx_transfers; };
  for (int i = 0; i < 20; ++i) harness_->tick();
  const std::uint64_t on_the_estimator = solutions();
  expect_done_now(staging("begin"), "staging");
  expect_done_now(set("controller.feedback", "true_state"), "staged");
  expect_pending(staging("commit"));
  for (int i = 0; i < 20; ++i) harness_->tick();
  EXPECT_GE(solutions(), on_the_estimator + 10);  // one per controller tick (1 kHz)
}

}  // namespace
}  // namespace hilbench::server
