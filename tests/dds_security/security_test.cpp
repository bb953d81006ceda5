// DDS Security with real Fast DDS participants on 127.0.0.1 (run in the private network namespace
// scripts/test makes). Each test process makes its own certificates, governance and permissions
// with scripts/make-dds-security into a temporary directory (a second, unrelated set for the
// other-CA tests), then checks who may command a secured bench and who may read its telemetry,
// with the project's real topic types, topic names and QoS profiles.
//
// Negative checks ("nothing arrives") always run next to a permitted participant that does get
// through in the same domain at the same time, so they cannot pass because discovery was slow.
#include "hilbench/dds/security.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds/dds_test_support.hpp"
#include "hilbench/dds/participant.hpp"
#include "hilbench/dds/topics.hpp"
#include "hilbench/dds_types/CommandAckPubSubTypes.h"
#include "hilbench/dds_types/CommandPubSubTypes.h"
#include "hilbench/dds_types/VehicleStatePubSubTypes.h"
#include "hilbench/server/bench_config.hpp"
#include "hilbench/server/config_tree.hpp"
#include "hilbench/server/dds_security_config.hpp"

namespace hilbench::dds::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Authentication (a handshake of three messages per pair), then encrypted discovery: slower than
// plain discovery, and much slower under AddressSanitizer on a loaded machine.
constexpr std::chrono::seconds kSecureTimeout{40};
// How long "nothing happens" is watched after the permitted participant got through.
constexpr std::chrono::seconds kQuiet{3};

// Domains 140..149: clear of tests/dds (20..99) and tests/bench_system (110..114).
namespace domain_id {
constexpr int kRunnerCommands = 140;
constexpr int kPlainShutOut = 141;
constexpr int kIntruder = 142;
constexpr int kMonitor = 143;
constexpr int kOtherCa = 144;
constexpr int kPlainBaseline = 145;
}  // namespace domain_id

std::string str(std::string_view s) { return std::string(s); }

// Certificates made once per test process (the script takes about half a second).
class SecurityFiles : public ::testing::Environment {
 public:
  static fs::path dir() { return root() / "main"; }
  static fs::path other_ca_dir() { return root() / "other"; }

  void SetUp() override {
    fs::remove_all(root());
    for (const fs::path& d : {dir(), other_ca_dir()}) {
      const std::string command = std::string(HILBENCH_SOURCE_DIR) + "/scripts/make-dds-security " +
                                  d.string() + " > /dev/null";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  void TearDown() override { fs::remove_all(root()); }

 private:
  static fs::path root() {
    static const fs::path path =
        fs::temp_directory_path() / ("hilbench-dds-security-" + std::to_string(::getpid()));
    return path;
  }
};
[[maybe_unused]] const auto* const kFiles = ::testing::AddGlobalTestEnvironment(new SecurityFiles);

DdsParticipantOptions identity(const std::string& name,
                               const fs::path& dir = SecurityFiles::dir()) {
  DdsParticipantOptions options;
  DdsSecurityOptions& s = options.security;
  s.enabled = true;
  s.identity_ca = (dir / "ca.pem").string();
  s.identity_certificate = (dir / (name + ".pem")).string();
  s.private_key = (dir / (name + ".key")).string();
  s.permissions_ca = (dir / "ca.pem").string();
  s.governance = (dir / "governance.p7s").string();
  s.permissions = (dir / ("permissions_" + name + ".p7s")).string();
  return options;
}

hilbench::Command command(std::uint32_t id, const std::string& sender) {
  hilbench::Command c;
  c.bench_id("bench0");
  c.sender(sender);
  c.command_id(id);
  c.kind(hilbench::CommandKind::COMMAND_PAUSE);
  c.name("pause");
  return c;
}

// The bench side: reads commands, answers each with an ack, publishes vehicle_state on demand.
struct SecureBench {
  explicit SecureBench(int domain, const DdsParticipantOptions& options = identity("bench0"))
      : participant(domain, profiles_xml(), "hilbench_loopback", options) {
    acks = participant.make_writer<hilbench::CommandAckPubSubType>(str(topic::kCommandAck),
                                                                   str(qos_profile::kAck));
    vehicle = participant.make_writer<hilbench::VehicleStatePubSubType>(
        str(topic::kVehicleState), str(qos_profile::kTelemetry));
    commands = participant.make_reader<hilbench::CommandPubSubType>(
        str(topic::kCommand), str(qos_profile::kCommand), [this](const hilbench::Command& c) {
          {
            const std::lock_guard lock(mutex);
            senders.push_back(c.sender().to_string());
          }
          hilbench::CommandAck ack;
          ack.bench_id("bench0");
          ack.sender(c.sender());
          ack.command_id(c.command_id());
          ack.accepted(true);
          ack.message("ok");
          acks.write(ack);
        });
  }
  std::vector<std::string> command_senders() {
    const std::lock_guard lock(mutex);
    return senders;
  }
  void publish_vehicle(std::uint64_t tick) {
    hilbench::VehicleState v;
    v.bench_id("bench0");
    v.tick(tick);
    vehicle.write(v);
  }

  DdsParticipant participant;
  DdsWriter<hilbench::CommandAck> acks;
  DdsWriter<hilbench::VehicleState> vehicle;
  DdsReader<hilbench::Command> commands;
  std::mutex mutex;
  std::vector<std::string> senders;
};

// A commanding client: command writer and ack reader.
struct Commander {
  Commander(int domain, const DdsParticipantOptions& options, std::string name)
      : sender(std::move(name)), participant(domain, profiles_xml(), "hilbench_loopback", options) {
    commands = participant.make_writer<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                                    str(qos_profile::kCommand));
    acks = participant.make_reader<hilbench::CommandAckPubSubType>(str(topic::kCommandAck),
                                                                   str(qos_profile::kAck));
  }
  /// Sends a command (again every 200 ms) until its ack arrives or timeout.
  bool command_acknowledged(std::uint32_t id, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    hilbench::CommandAck ack;
    while (Clock::now() < deadline) {
      commands.write(command(id, sender));
      if (wait_until([&] { return acks.take(ack) && ack.command_id() == id; },
                     std::chrono::milliseconds(200))) {
        return true;
      }
    }
    return false;
  }
  std::string sender;
  DdsParticipant participant;
  DdsWriter<hilbench::Command> commands;
  DdsReader<hilbench::CommandAck> acks;
};

// Publishes vehicle_state from the bench until the reader has `count` samples or timeout.
bool telemetry_arrives(SecureBench& bench, DdsReader<hilbench::VehicleState>& reader,
                       std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  hilbench::VehicleState v;
  std::uint64_t tick = 0;
  while (Clock::now() < deadline) {
    bench.publish_vehicle(++tick);
    if (wait_until([&] { return reader.take(v); }, std::chrono::milliseconds(20))) {
      return true;
    }
  }
  return false;
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

TEST(DdsSecurity, PropertiesNameThePluginsAndFiles) {
  EXPECT_TRUE(security_properties(DdsSecurityOptions{}).empty());
  const auto properties = security_properties(identity("runner").security);
  std::vector<std::string> names;
  for (const auto& [name, value] : properties) {
    names.push_back(name);
    if (name.find("builtin.") != std::string::npos) {
      EXPECT_EQ(value.rfind("file:///", 0), 0u) << name << " = " << value;
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{
                       "dds.sec.auth.plugin",
                       "dds.sec.auth.builtin.PKI-DH.identity_ca",
                       "dds.sec.auth.builtin.PKI-DH.identity_certificate",
                       "dds.sec.auth.builtin.PKI-DH.private_key",
                       "dds.sec.access.plugin",
                       "dds.sec.access.builtin.Access-Permissions.permissions_ca",
                       "dds.sec.access.builtin.Access-Permissions.governance",
                       "dds.sec.access.builtin.Access-Permissions.permissions",
                       "dds.sec.crypto.plugin",
                   }));
}

TEST(DdsSecurity, MissingFileIsNamed) {
  DdsParticipantOptions options = identity("runner");
  options.security.permissions = "/nonexistent/permissions_runner.p7s";
  try {
    DdsParticipant participant(domain_id::kRunnerCommands, profiles_xml(), "hilbench_loopback",
                               options);
    FAIL() << "made a participant with a missing permissions file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("permissions file /nonexistent/permissions_runner.p7s "
                                         "does not exist"),
              std::string::npos)
        << e.what();
  }
  options = identity("runner");
  options.security.private_key.clear();
  EXPECT_THROW(
      DdsParticipant(domain_id::kRunnerCommands, profiles_xml(), "hilbench_loopback", options),
      std::runtime_error);
}

// dds.security.* of the configuration: off by default (no file looked at), relative paths taken
// against the config directory, a missing or unreadable file named with its key.
TEST(DdsSecurityConfig, KeysBecomeParticipantOptions) {
  const std::string shipped = std::string(HILBENCH_SOURCE_DIR) + "/config";
  const server::BenchConfig defaults =
      server::build_bench_config(server::load_config(shipped, {}, {}));
  EXPECT_FALSE(defaults.dds.security.enabled);
  EXPECT_FALSE(server::dds_participant_options(defaults.dds, shipped).security.enabled);

  const server::BenchConfig enabled =
      server::build_bench_config(server::load_config(shipped, {}, {"dds.security.enabled=true"}));
  ASSERT_TRUE(enabled.dds.security.enabled);
  try {
    server::dds_participant_options(enabled.dds, shipped);
    FAIL() << "accepted security files that do not exist";
  } catch (const server::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "dds.security.identity_ca: file " + shipped + "/dds/security/ca.pem does not exist");
  }

  server::DdsConfig dds;
  dds.security = {true,
                  "ca.pem",
                  "monitor.pem",
                  "monitor.key",
                  "ca.pem",
                  "governance.p7s",
                  "permissions_monitor.p7s"};
  const std::string dir = SecurityFiles::dir().string();
  const DdsSecurityOptions resolved = server::dds_participant_options(dds, dir).security;
  EXPECT_TRUE(resolved.enabled);
  EXPECT_EQ(resolved.identity_certificate, dir + "/monitor.pem");
  EXPECT_EQ(resolved.permissions, dir + "/permissions_monitor.p7s");
  DdsParticipant monitor(domain_id::kMonitor, profiles_xml(), "hilbench_loopback",
                         server::dds_participant_options(dds, dir));
  EXPECT_TRUE(monitor.secure());

  dds.security.governance = ".";  // a directory: exists, but is no readable file
  try {
    server::dds_participant_options(dds, dir);
    FAIL() << "accepted a directory as the governance file";
  } catch (const server::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "dds.security.governance: file " + dir + "/. cannot be read");
  }
}

// Without security, for the discovery-time comparison (docs/dds-security.md).
TEST(DdsSecurity, PlainBaselineDiscoveryTime) {
  const auto start = Clock::now();
  DdsParticipant bench(domain_id::kPlainBaseline, profiles_xml());
  DdsParticipant runner(domain_id::kPlainBaseline, profiles_xml());
  auto reader = bench.make_reader<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                               str(qos_profile::kCommand));
  auto writer = runner.make_writer<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                                str(qos_profile::kCommand));
  ASSERT_TRUE(
      wait_until([&] { return writer.matched() == 1 && reader.matched() == 1; }, kSecureTimeout));
  std::printf(
      "[ measured ] discovery without security: command writer and reader matched %.0f ms "
      "after the first participant was created\n",
      ms_since(start));
}

// (a) The permitted runner's command reaches the secured bench and its ack comes back.
TEST(DdsSecurity, PermittedRunnerCommandsAndGetsAck) {
  const auto start = Clock::now();
  SecureBench bench(domain_id::kRunnerCommands);
  Commander runner(domain_id::kRunnerCommands, identity("runner"), "runner");
  EXPECT_TRUE(bench.participant.secure());
  ASSERT_TRUE(
      wait_until([&] { return runner.commands.matched() == 1 && bench.commands.matched() == 1; },
                 kSecureTimeout))
      << "writer matched " << runner.commands.matched() << ", reader matched "
      << bench.commands.matched();
  std::printf(
      "[ measured ] discovery with security: command writer and reader matched %.0f ms "
      "after the first participant was created\n",
      ms_since(start));
  ASSERT_TRUE(runner.command_acknowledged(7, kSecureTimeout));
  EXPECT_FALSE(bench.command_senders().empty());
  EXPECT_EQ(bench.command_senders().front(), "runner");
}

// (b) A participant without security can neither command the secured bench nor read its
// telemetry; the permitted runner in the same domain gets through meanwhile.
TEST(DdsSecurity, PlainParticipantIsShutOut) {
  SecureBench bench(domain_id::kPlainShutOut);
  DdsParticipant plain(domain_id::kPlainShutOut, profiles_xml());
  auto plain_commands = plain.make_writer<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                                       str(qos_profile::kCommand));
  auto plain_vehicle = plain.make_reader<hilbench::VehicleStatePubSubType>(
      str(topic::kVehicleState), str(qos_profile::kTelemetry));
  Commander runner(domain_id::kPlainShutOut, identity("runner"), "runner");
  auto runner_vehicle = runner.participant.make_reader<hilbench::VehicleStatePubSubType>(
      str(topic::kVehicleState), str(qos_profile::kTelemetry));

  ASSERT_TRUE(runner.command_acknowledged(1, kSecureTimeout));
  ASSERT_TRUE(telemetry_arrives(bench, runner_vehicle, kSecureTimeout));
  const auto quiet_end = Clock::now() + kQuiet;
  hilbench::VehicleState v;
  std::uint64_t plain_samples = 0;
  std::uint64_t tick = 1000;
  while (Clock::now() < quiet_end) {
    plain_commands.write(command(2, "plain"));
    bench.publish_vehicle(++tick);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    while (plain_vehicle.take(v)) ++plain_samples;
  }
  EXPECT_EQ(plain_commands.matched(), 0u);
  EXPECT_EQ(plain_vehicle.matched(), 0u);
  EXPECT_EQ(plain_samples, 0u);
  EXPECT_EQ(bench.commands.matched(), 1u) << "only the runner's writer";
  for (const std::string& sender : bench.command_senders()) EXPECT_EQ(sender, "runner");
  // Participant discovery (SPDP) itself is not authenticated: Fast DDS 2.9 still reports the
  // plain participant to the bench's listener (DdsParticipant::discovered_participants() lists
  // it), but authentication never starts with it and none of its endpoints is matched (above).
}

// (c) "intruder" holds a valid certificate of the CA, but its permissions grant nothing on the
// bench's topics: Fast DDS refuses to create its command writer and its command reader (the
// access control plugin checks the local permissions at creation), and its telemetry reader.
TEST(DdsSecurity, IntruderCannotMakeCommandEndpoints) {
  SecureBench bench(domain_id::kIntruder);
  DdsParticipant intruder(domain_id::kIntruder, profiles_xml(), "hilbench_loopback",
                          identity("intruder"));  // joining the domain is allowed
  EXPECT_THROW(intruder.make_writer<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                                 str(qos_profile::kCommand)),
               std::runtime_error);
  EXPECT_THROW(intruder.make_reader<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                                 str(qos_profile::kCommand)),
               std::runtime_error);
  EXPECT_THROW(intruder.make_writer<hilbench::CommandAckPubSubType>(str(topic::kCommandAck),
                                                                    str(qos_profile::kAck)),
               std::runtime_error);
  EXPECT_THROW(intruder.make_reader<hilbench::VehicleStatePubSubType>(str(topic::kVehicleState),
                                                                      str(qos_profile::kTelemetry)),
               std::runtime_error);
  // The bench still serves the permitted runner, and took commands from nobody else.
  Commander runner(domain_id::kIntruder, identity("runner"), "runner");
  ASSERT_TRUE(runner.command_acknowledged(1, kSecureTimeout));
  std::this_thread::sleep_for(kQuiet);
  EXPECT_EQ(bench.commands.matched(), 1u);
  for (const std::string& sender : bench.command_senders()) EXPECT_EQ(sender, "runner");
}

// (d) "monitor" reads telemetry but cannot command.
TEST(DdsSecurity, MonitorReadsTelemetryButCannotCommand) {
  SecureBench bench(domain_id::kMonitor);
  DdsParticipant monitor(domain_id::kMonitor, profiles_xml(), "hilbench_loopback",
                         identity("monitor"));
  auto vehicle = monitor.make_reader<hilbench::VehicleStatePubSubType>(
      str(topic::kVehicleState), str(qos_profile::kTelemetry));
  ASSERT_TRUE(telemetry_arrives(bench, vehicle, kSecureTimeout));
  EXPECT_THROW(monitor.make_writer<hilbench::CommandPubSubType>(str(topic::kCommand),
                                                                str(qos_profile::kCommand)),
               std::runtime_error);
  EXPECT_THROW(monitor.make_reader<hilbench::CommandAckPubSubType>(str(topic::kCommandAck),
                                                                   str(qos_profile::kAck)),
               std::runtime_error);
  EXPECT_EQ(bench.commands.matched(), 0u);
}

// (e) A certificate from another CA: as the participant's own identity under this CA it is
// refused at creation; as a complete identity of another CA (its own CA, governance and
// permissions, everything valid there) it is refused by the bench in authentication.
TEST(DdsSecurity, CertificateOfAnotherCaIsRejected) {
  DdsParticipantOptions mixed = identity("runner");
  mixed.security.identity_certificate = (SecurityFiles::other_ca_dir() / "runner.pem").string();
  mixed.security.private_key = (SecurityFiles::other_ca_dir() / "runner.key").string();
  EXPECT_THROW(DdsParticipant(domain_id::kOtherCa, profiles_xml(), "hilbench_loopback", mixed),
               std::runtime_error);

  SecureBench bench(domain_id::kOtherCa);
  Commander stranger(domain_id::kOtherCa, identity("runner", SecurityFiles::other_ca_dir()),
                     "stranger");
  Commander runner(domain_id::kOtherCa, identity("runner"), "runner");
  ASSERT_TRUE(runner.command_acknowledged(1, kSecureTimeout));
  EXPECT_FALSE(stranger.command_acknowledged(2, kQuiet));
  EXPECT_EQ(stranger.commands.matched(), 0u);
  EXPECT_EQ(bench.commands.matched(), 1u);
  for (const std::string& sender : bench.command_senders()) EXPECT_EQ(sender, "runner");
}

}  // namespace
}  // namespace hilbench::dds::testing
