// The QoS in config/dds/profiles.xml is what the entities get, and it behaves as it says:
// telemetry is best-effort (a reliable reader does not match it), command is reliable (every
// sample, in order), status and events are transient-local (a late-joining reader gets the last
// status / the last 100 events), command is volatile (a late joiner gets nothing old).
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "dds_test_support.hpp"
#include "filled_samples.hpp"
#include "hilbench/dds/participant.hpp"
#include "hilbench/dds/topics.hpp"

namespace hilbench::dds::testing {
namespace {

struct ExpectedQos {
  std::string_view profile;
  std::string_view reliability;
  std::string_view durability;
  int depth;
};

// The table in config/dds/profiles.xml's header comment, on purpose written out again here.
constexpr std::array<ExpectedQos, 5> kExpected{{
    {qos_profile::kTelemetry, "BEST_EFFORT", "VOLATILE", 4},
    {qos_profile::kCommand, "RELIABLE", "VOLATILE", 32},
    {qos_profile::kAck, "RELIABLE", "VOLATILE", 32},
    {qos_profile::kStatus, "RELIABLE", "TRANSIENT_LOCAL", 1},
    {qos_profile::kEvents, "RELIABLE", "TRANSIENT_LOCAL", 100},
}};

void expect_qos(const EndpointQos& got, const ExpectedQos& want, const std::string& what) {
  EXPECT_EQ(got.reliability, want.reliability) << what;
  EXPECT_EQ(got.durability, want.durability) << what;
  EXPECT_EQ(got.history, "KEEP_LAST") << what;
  EXPECT_EQ(got.history_depth, want.depth) << what;
  // Off whatever the XML says (Fast DDS 2.9.1's data-sharing reader crashes: reader_core.cpp).
  EXPECT_FALSE(got.data_sharing) << what;
}

TEST(Qos, EveryProfileGivesWritersAndReadersTheXmlQos) {
  DdsParticipant participant(domain::kQosOfEntities, profiles_xml());
  for (const ExpectedQos& want : kExpected) {
    const std::string profile(want.profile);
    const std::string topic = "hilbench_test/qos_" + profile;
    auto writer = participant.make_writer<hilbench::EventPubSubType>(topic, profile);
    auto reader = participant.make_reader<hilbench::EventPubSubType>(topic, profile);
    expect_qos(writer.qos(), want, "writer " + profile);
    expect_qos(reader.qos(), want, "reader " + profile);
  }
}

TEST(Qos, EveryTopicUsesAProfileOfTheXml) {
  for (const TopicInfo& info : kTopics) {
    bool known = false;
    for (const ExpectedQos& want : kExpected) {
      known = known || want.profile == info.qos_profile;
    }
    EXPECT_TRUE(known) << info.name << " uses " << info.qos_profile;
  }
}

TEST(Qos, TelemetryIsBestEffortSoReliableAndTransientReadersDoNotMatch) {
  DdsParticipant bench(domain::kBestEffortRefusesReliableReader, profiles_xml());
  DdsParticipant monitor(domain::kBestEffortRefusesReliableReader, profiles_xml());
  const std::string topic(topic::kVehicleState);
  auto writer = bench.make_writer<hilbench::VehicleStatePubSubType>(topic, "telemetry");
  auto telemetry = monitor.make_reader<hilbench::VehicleStatePubSubType>(topic, "telemetry");
  auto reliable = monitor.make_reader<hilbench::VehicleStatePubSubType>(topic, "command");
  auto transient = monitor.make_reader<hilbench::VehicleStatePubSubType>(topic, "status");
  // The monitor knows the writer once the telemetry reader matched it; the other two readers were
  // judged at the same discovery step. Wait a little longer to be sure they stay unmatched.
  ASSERT_TRUE(wait_until([&] { return writer.matched() == 1 && telemetry.matched() == 1; }));
  EXPECT_FALSE(
      wait_until([&] { return reliable.matched() > 0 || transient.matched() > 0; }, kSettle));
  EXPECT_EQ(writer.matched(), 1U);
}

TEST(Qos, CommandIsReliableEverySampleArrivesInOrder) {
  DdsParticipant operator_side(domain::kReliableInOrder, profiles_xml());
  DdsParticipant bench(domain::kReliableInOrder, profiles_xml());
  const std::string topic(topic::kCommand);
  auto writer = operator_side.make_writer<hilbench::CommandPubSubType>(topic, "command");
  auto reader = bench.make_reader<hilbench::CommandPubSubType>(topic, "command");
  ASSERT_TRUE(wait_until([&] { return writer.matched() == 1 && reader.matched() == 1; }));

  constexpr unsigned kCount = 20;  // below the depth of 32: nothing may be overwritten
  for (unsigned id = 1; id <= kCount; ++id) {
    hilbench::Command command = filled<hilbench::Command>();
    command.command_id(id);
    ASSERT_TRUE(writer.write(command));
  }
  std::vector<unsigned> ids;
  ASSERT_TRUE(wait_until([&] {
    hilbench::Command command;
    while (reader.take(command)) {
      ids.push_back(command.command_id());
    }
    return ids.size() >= kCount;
  })) << "got "
      << ids.size() << " of " << kCount;
  EXPECT_FALSE(wait_until(
      [&] {
        hilbench::Command command;
        return reader.take(command);
      },
      kSettle))
      << "a sample arrived twice";
  for (unsigned i = 0; i < kCount; ++i) {
    EXPECT_EQ(ids[i], i + 1);
  }
}

TEST(Qos, StatusIsTransientLocalALateJoinerGetsTheLastStatus) {
  DdsParticipant bench(domain::kStatusLateJoiner, profiles_xml());
  const std::string topic(topic::kBenchStatus);
  auto writer = bench.make_writer<hilbench::BenchStatusPubSubType>(topic, "status");
  for (unsigned long long seq = 1; seq <= 3; ++seq) {
    hilbench::BenchStatus status = filled<hilbench::BenchStatus>();
    status.heartbeat_seq(seq);
    ASSERT_TRUE(writer.write(status));
  }

  // The monitor starts only now, after every write.
  DdsParticipant monitor(domain::kStatusLateJoiner, profiles_xml());
  auto reader = monitor.make_reader<hilbench::BenchStatusPubSubType>(topic, "status");
  hilbench::BenchStatus got;
  ASSERT_TRUE(wait_until([&] { return reader.take(got); })) << "the late joiner got no status";
  EXPECT_EQ(got.heartbeat_seq(), 3U) << "KEEP_LAST 1: only the latest status is kept";
  EXPECT_TRUE(got.bench_id() == filled<hilbench::BenchStatus>().bench_id());
  EXPECT_FALSE(wait_until([&] { return reader.take(got); }, kSettle)) << "more than the last";
}

TEST(Qos, EventsAreTransientLocalALateJoinerGetsTheLastHundred) {
  DdsParticipant bench(domain::kEventsLateJoiner, profiles_xml());
  const std::string topic(topic::kEvent);
  auto writer = bench.make_writer<hilbench::EventPubSubType>(topic, "events");
  constexpr int kWritten = 150;
  for (int i = 0; i < kWritten; ++i) {
    hilbench::Event event = filled<hilbench::Event>();
    event.code("event_" + std::to_string(i));
    ASSERT_TRUE(writer.write(event));
  }

  DdsParticipant monitor(domain::kEventsLateJoiner, profiles_xml());
  auto reader = monitor.make_reader<hilbench::EventPubSubType>(topic, "events");
  std::vector<std::string> codes;
  auto drain = [&] {
    hilbench::Event event;
    while (reader.take(event)) {
      codes.push_back(event.code().to_string());
    }
  };
  ASSERT_TRUE(wait_until([&] {
    drain();
    return codes.size() >= 100;
  })) << "got "
      << codes.size();
  EXPECT_FALSE(wait_until(
      [&] {
        drain();
        return codes.size() > 100;
      },
      kSettle));
  ASSERT_EQ(codes.size(), 100U);
  EXPECT_EQ(codes.front(), "event_50");
  EXPECT_EQ(codes.back(), "event_149");
}

TEST(Qos, CommandIsVolatileALateJoinerGetsNothingOld) {
  DdsParticipant operator_side(domain::kVolatileLateJoiner, profiles_xml());
  const std::string topic(topic::kCommand);
  auto writer = operator_side.make_writer<hilbench::CommandPubSubType>(topic, "command");
  ASSERT_TRUE(writer.write(filled<hilbench::Command>()));

  DdsParticipant bench(domain::kVolatileLateJoiner, profiles_xml());
  auto reader = bench.make_reader<hilbench::CommandPubSubType>(topic, "command");
  ASSERT_TRUE(wait_until([&] { return writer.matched() == 1 && reader.matched() == 1; }));
  hilbench::Command got;
  EXPECT_FALSE(wait_until([&] { return reader.take(got); }, kSettle))
      << "a command sent before the bench joined was delivered";
  // And what is written after the match does arrive.
  hilbench::Command fresh = filled<hilbench::Command>();
  fresh.command_id(2);
  ASSERT_TRUE(writer.write(fresh));
  ASSERT_TRUE(wait_until([&] { return reader.take(got); }));
  EXPECT_EQ(got.command_id(), 2U);
}

}  // namespace
}  // namespace hilbench::dds::testing
