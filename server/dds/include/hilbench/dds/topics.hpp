#pragma once
// The one table of every DDS topic the bench publishes or subscribes to: topic name, registered
// type name (the IDL's scoped name, the same in Fast DDS and Cyclone DDS), default rate (the
// config key that sets it, with its default from config/bench.yaml), the data writer / reader
// QoS profile of config/dds/profiles*.xml it uses, and what it is for. The topic table in
// dds_idl/README.md is rendered from it (topic_table_markdown.hpp; tests/dds checks that the
// README carries it verbatim), and tests/dds checks every type name against the generated type
// support and every profile against the XML.
//
// QoS profiles (see the header comment of config/dds/profiles.xml):
//   telemetry  BEST_EFFORT, VOLATILE, KEEP_LAST 4        high-rate streams
//   command    RELIABLE, VOLATILE, KEEP_LAST 32          requests to a bench
//   ack        RELIABLE, VOLATILE, KEEP_LAST 32          a bench's answers
//   status     RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1    latest state, for late joiners
//   events     RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 100  the last 100 events, for late joiners
// Topic names use '/' like ROS 2's "rt/..." names; no "rt/" prefix: these are not ROS 2 topics.
#include <array>
#include <string_view>

namespace hilbench::dds {

namespace qos_profile {
inline constexpr std::string_view kTelemetry = "telemetry";
inline constexpr std::string_view kCommand = "command";
inline constexpr std::string_view kAck = "ack";
inline constexpr std::string_view kStatus = "status";
inline constexpr std::string_view kEvents = "events";
inline constexpr std::array<std::string_view, 5> kAll{kTelemetry, kCommand, kAck, kStatus, kEvents};
}  // namespace qos_profile

namespace topic {
inline constexpr std::string_view kVehicleState = "hilbench/vehicle_state";
inline constexpr std::string_view kImuSample = "hilbench/imu_sample";
inline constexpr std::string_view kEscStatus = "hilbench/esc_status";
inline constexpr std::string_view kRcReference = "hilbench/rc_reference";
inline constexpr std::string_view kControllerState = "hilbench/controller_state";
inline constexpr std::string_view kBusStatistics = "hilbench/bus_statistics";
inline constexpr std::string_view kTimingStatistics = "hilbench/timing_statistics";
inline constexpr std::string_view kBenchStatus = "hilbench/bench_status";
inline constexpr std::string_view kCommand = "hilbench/command";
inline constexpr std::string_view kCommandAck = "hilbench/command_ack";
inline constexpr std::string_view kEvent = "hilbench/event";
}  // namespace topic

struct TopicInfo {
  std::string_view name;         ///< DDS topic name
  std::string_view type_name;    ///< registered type name (IDL module::struct)
  std::string_view rate;         ///< default publication rate, as text for people
  std::string_view qos_profile;  ///< data writer and reader profile name
  std::string_view purpose;      ///< one line
};

inline constexpr std::array<TopicInfo, 11> kTopics{{
    {topic::kVehicleState, "hilbench::VehicleState", "telemetry.vehicle_state_rate_hz (250 Hz)",
     qos_profile::kTelemetry,
     "true plant state: NED position and velocity, attitude, body rates, altitude"},
    {topic::kImuSample, "hilbench::ImuSample", "telemetry.imu_rate_hz (250 Hz)",
     qos_profile::kTelemetry, "emulated IMU samples as they went on the bus (every k-th one)"},
    {topic::kEscStatus, "hilbench::EscStatus", "telemetry.esc_rate_hz (50 Hz)",
     qos_profile::kTelemetry,
     "the six ESCs: command received, rpm, current, voltage, temperature, timeouts"},
    {topic::kRcReference, "hilbench::RcReference", "can.rc.rate_hz (50 Hz)",
     qos_profile::kTelemetry, "RC channels sent and the attitude / altitude reference they encode"},
    {topic::kControllerState, "hilbench::ControllerState", "with vehicle_state (250 Hz)",
     qos_profile::kTelemetry,
     "the flight controller as the bus shows it: armed, failsafe, tracking error against its own "
     "estimate (hilbench.debug.AttitudeEstimate, error_from_controller) while a fresh one is on "
     "the bus, else against the truth (a flight controller may publish its internals on it too)"},
    {topic::kBusStatistics, "hilbench::BusStatistics", "telemetry.statistics_rate_hz (1 Hz)",
     qos_profile::kStatus, "CAN bus load, errors and drops, busiest message types"},
    {topic::kTimingStatistics, "hilbench::TimingStatistics",
     "telemetry.statistics_rate_hz (1 Hz), per loop", qos_profile::kStatus,
     "real-time loop: overruns, wake-up and step time percentiles, RT settings applied"},
    {topic::kBenchStatus, "hilbench::BenchStatus", "telemetry.status_rate_hz (1 Hz) and on change",
     qos_profile::kStatus,
     "heartbeat: bench state, bus, times, armed, recording, flight controller seen"},
    {topic::kCommand, "hilbench::Command", "on demand (subscribed)", qos_profile::kCommand,
     "requests to one bench (bench_id must equal the bench's own)"},
    {topic::kCommandAck, "hilbench::CommandAck", "one per command", qos_profile::kAck,
     "the bench's answer to each command addressed to it"},
    {topic::kEvent, "hilbench::Event", "on occurrence", qos_profile::kEvents,
     "things that happened once: ESC timeout, failsafe, overruns, recording"},
}};

/// The table entry of a topic name; nullptr if the bench has no such topic.
constexpr const TopicInfo* find_topic(std::string_view name) {
  for (const TopicInfo& info : kTopics) {
    if (info.name == name) {
      return &info;
    }
  }
  return nullptr;
}

}  // namespace hilbench::dds
