// Generated codec behaviour: signatures and max bits of docs §7, cast modes, tail array
// optimization on and off, decode errors, unions, constants, the registry and describe().
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "hilbench/can/nodes/attitude_estimate.hpp"
#include "hilbench/dsdl/all.hpp"
#include "hilbench/dsdl/registry.hpp"

namespace {

using hilbench::can::codec::BitWriter;
using hilbench::can::codec::DecodeStatus;
using hilbench::can::codec::FixedVector;
using hilbench::can::codec::TypeKind;
namespace dsdl = hilbench::dsdl;
namespace esc = hilbench::dsdl::uavcan::equipment::esc;
namespace ahrs = hilbench::dsdl::uavcan::equipment::ahrs;
namespace power = hilbench::dsdl::uavcan::equipment::power;
namespace protocol = hilbench::dsdl::uavcan::protocol;
namespace param = hilbench::dsdl::uavcan::protocol::param;

template <class T>
std::vector<std::uint8_t> encoded(const T& value, bool tao = true) {
  std::vector<std::uint8_t> out(T::kMaxBytes);
  out.resize(encode(value, out, tao));
  return out;
}

template <class T>
T decoded(const std::vector<std::uint8_t>& payload, DecodeStatus expected = DecodeStatus::kOk,
          bool tao = true) {
  T value{};
  EXPECT_EQ(decode(payload, value, tao), expected);
  return value;
}

// ---- docs §7 table, from the generated constants ---------------------------------------------

template <class T>
constexpr bool has(std::uint64_t signature, std::size_t max_bits) {
  return T::kSignature == signature && T::kMaxBits == max_bits;
}
static_assert(has<esc::RawCommand>(0x217F5C87D7EC951DULL, 285));
static_assert(has<esc::RPMCommand>(0xCE0F9F621CF7E70BULL, 365));
static_assert(has<esc::Status>(0xA9AF28AEA2FBB254ULL, 110));
static_assert(has<esc::StatusExtended>(0x02DC203C50960EDCULL, 56));
static_assert(has<ahrs::Solution>(0x72A63A3C6F41FA9BULL, 668));
static_assert(has<ahrs::MagneticFieldStrength>(0xE2A7D4A9460BC2F2ULL, 196));
static_assert(has<ahrs::MagneticFieldStrength2>(0xB6AC0C442430297EULL, 204));
static_assert(has<ahrs::RawIMU>(0x8280632C40E574B5ULL, 958));
static_assert(has<power::PrimaryPowerSupplyStatus>(0xBBA05074AD757480ULL, 47));
static_assert(has<power::CircuitStatus>(0x8313D33D0DDDA115ULL, 56));
static_assert(has<power::BatteryInfo>(0x249C26548A711966ULL, 437));
static_assert(has<dsdl::uavcan::equipment::device::Temperature>(0x70261C28A94144C6ULL, 40));
static_assert(has<dsdl::uavcan::equipment::safety::ArmingStatus>(0x8700F375556A8003ULL, 8));
static_assert(has<dsdl::ardupilot::indication::SafetyState>(0xE965701A95A1A6A1ULL, 8));
static_assert(has<protocol::NodeStatus>(0x0F0868D0C1A7C6F1ULL, 56));
static_assert(has<protocol::GlobalTimeSync>(0x20271116A793C2DBULL, 56));
static_assert(has<protocol::dynamic_node_id::Allocation>(0x0B2A812620A11D40ULL, 141));
static_assert(has<protocol::debug::LogMessage>(0xD654A48E0C049D75ULL, 983));
static_assert(has<dsdl::dronecan::protocol::Stats>(0x763AE3B8A986F8D1ULL, 224));
static_assert(has<dsdl::dronecan::protocol::CanStats>(0xCE080CAE3CA33C75ULL, 200));
static_assert(has<dsdl::uavcan::Timestamp>(0x05BD0B5C81087E0DULL, 56));
static_assert(has<protocol::SoftwareVersion>(0xDD46FD376527FEA1ULL, 120));
static_assert(has<protocol::HardwareVersion>(0x0AD5C4C933F4A0C4ULL, 2192));

template <class S>
constexpr bool service_has(std::uint64_t signature, std::size_t request_bits,
                           std::size_t response_bits) {
  return S::kSignature == signature && S::Request::kSignature == signature &&
         S::Response::kSignature == signature && S::Request::kMaxBits == request_bits &&
         S::Response::kMaxBits == response_bits && S::kKind == TypeKind::kService;
}
static_assert(service_has<protocol::GetNodeInfo>(0xEE468A8121C46A9EULL, 0, 3015));
static_assert(service_has<protocol::GetDataTypeInfo>(0x1B283338A7BED2D8ULL, 671, 743));
static_assert(service_has<protocol::GetTransportStats>(0xBE6F76A7EC312B04ULL, 0, 578));
static_assert(service_has<protocol::RestartNode>(0x569E05394A3017F0ULL, 40, 1));
static_assert(service_has<param::ExecuteOpcode>(0x3B131AC5EB69D2CDULL, 56, 49));
static_assert(service_has<param::GetSet>(0xA7B622F939D1A4D5ULL, 1791, 2967));

// ---- the generated struct API ----------------------------------------------------------------

static_assert(esc::RawCommand::kFullName == "uavcan.equipment.esc.RawCommand");
static_assert(esc::RawCommand::kDefaultDataTypeId == 1030 &&
              esc::RawCommand::kHasDefaultDataTypeId);
static_assert(esc::RawCommand::kKind == TypeKind::kMessage);
static_assert(esc::RawCommand::kMaxBytes == 36);
static_assert(!dsdl::uavcan::Timestamp::kHasDefaultDataTypeId);
static_assert(protocol::GetNodeInfo::kDefaultDataTypeId == 1);
static_assert(protocol::GetNodeInfo::Request::kIsRequest);
static_assert(!protocol::GetNodeInfo::Response::kIsRequest);
static_assert(std::is_same_v<decltype(esc::RawCommand::cmd), FixedVector<std::int16_t, 20>>);
static_assert(std::is_same_v<decltype(esc::Status::rpm), std::int32_t>);
static_assert(std::is_same_v<decltype(esc::Status::voltage), float>);
static_assert(std::is_same_v<decltype(esc::Status::power_rating_pct), std::uint8_t>);
static_assert(std::is_same_v<decltype(ahrs::RawIMU::rate_gyro_latest), std::array<float, 3>>);
static_assert(std::is_same_v<decltype(ahrs::RawIMU::timestamp), dsdl::uavcan::Timestamp>);
static_assert(std::is_same_v<decltype(dsdl::uavcan::Timestamp::usec), std::uint64_t>);
static_assert(
    std::is_same_v<decltype(protocol::dynamic_node_id::Allocation::first_part_of_unique_id), bool>);
static_assert(std::is_same_v<decltype(param::ExecuteOpcode::Request::argument), std::int64_t>);
// Constants, with their DSDL names and types.
static_assert(protocol::NodeStatus::MODE_OFFLINE == 7);
static_assert(std::is_same_v<decltype(protocol::NodeStatus::HEALTH_CRITICAL), const std::uint8_t>);
static_assert(power::BatteryInfo::STATUS_FLAG_BMS_ERROR == 256);
static_assert(
    std::is_same_v<decltype(power::BatteryInfo::STATUS_FLAG_BMS_ERROR), const std::uint16_t>);
static_assert(protocol::RestartNode::Request::MAGIC_NUMBER == 0xACCE551B1EULL);
static_assert(
    std::is_same_v<decltype(protocol::RestartNode::Request::MAGIC_NUMBER), const std::uint64_t>);
static_assert(dsdl::dronecan::sensors::rc::RCInput::STATUS_FAILSAFE == 2);
static_assert(dsdl::uavcan::equipment::safety::ArmingStatus::STATUS_FULLY_ARMED == 255);
static_assert(param::Value::kAlternativeCount == 5 && param::Value::kTagStringValue == 4);

TEST(Codec, RegistryTableMatchesGeneratedConstants) {
  const dsdl::TypeInfo* t = dsdl::find_type(TypeKind::kMessage, 1030);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->full_name, "uavcan.equipment.esc.RawCommand");
  EXPECT_EQ(t->signature, esc::RawCommand::kSignature);
  EXPECT_EQ(t->max_bits, 285U);
  t = dsdl::find_type(TypeKind::kService, 1);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->full_name, "uavcan.protocol.GetNodeInfo");
  EXPECT_EQ(t->max_bits, 0U);
  EXPECT_EQ(t->response_max_bits, 3015U);
  EXPECT_EQ(dsdl::find_type(TypeKind::kMessage, 1)->full_name,
            "uavcan.protocol.dynamic_node_id.Allocation");
  EXPECT_EQ(dsdl::find_type(TypeKind::kMessage, 4)->full_name, "uavcan.protocol.GlobalTimeSync");
  EXPECT_EQ(dsdl::find_type(TypeKind::kService, 4)->full_name, "uavcan.protocol.GetTransportStats");
  EXPECT_EQ(dsdl::find_type(TypeKind::kMessage, 2), nullptr);
  EXPECT_EQ(dsdl::find_type("uavcan.Timestamp")->default_data_type_id, -1);
  EXPECT_EQ(dsdl::find_type("uavcan.Timestamp")->signature, 0x05BD0B5C81087E0DULL);
  EXPECT_EQ(dsdl::find_type("no.such.Type"), nullptr);
  for (const dsdl::TypeInfo& info : dsdl::kTypes) EXPECT_GE(info.default_data_type_id, 0);
  std::size_t units = 0;
  for (const dsdl::TypeInfo& info : dsdl::kTypes) units += info.kind == TypeKind::kService ? 2 : 1;
  EXPECT_EQ(units, dsdl::kUnitCount);
  bool visited = false;
  EXPECT_FALSE(dsdl::visit_type(TypeKind::kMessage, 2, false, [&](auto) { visited = true; }));
  EXPECT_FALSE(visited);
  EXPECT_TRUE(dsdl::visit_type(TypeKind::kService, 1, true, [&]<class T>(std::type_identity<T>) {
    visited = std::is_same_v<T, protocol::GetNodeInfo::Request>;
  }));
  EXPECT_TRUE(visited);
  // Every unit's registry entry agrees with the struct.
  dsdl::for_each_unit([]<class T>(std::type_identity<T>, std::size_t) {
    const dsdl::TypeInfo* info = dsdl::find_type(T::kKind, T::kDefaultDataTypeId);
    ASSERT_NE(info, nullptr) << T::kFullName;
    EXPECT_EQ(info->full_name, T::kFullName);
    EXPECT_EQ(info->signature, T::kSignature);
    if constexpr (T::kKind == TypeKind::kService) {
      EXPECT_EQ(T::kIsRequest ? info->max_bits : info->response_max_bits, T::kMaxBits);
    } else {
      EXPECT_EQ(info->max_bits, T::kMaxBits);
    }
  });
}

// ---- cast modes ------------------------------------------------------------------------------

TEST(Codec, SaturatedIntegersClamp) {
  esc::RawCommand cmd;
  cmd.cmd = {9000, -9000, 8191, -8192, 32767, -32768};
  const auto back = decoded<esc::RawCommand>(encoded(cmd));
  EXPECT_EQ(back.cmd, (FixedVector<std::int16_t, 20>{8191, -8192, 8191, -8192, 8191, -8192}));

  esc::Status status;
  status.power_rating_pct = 200;  // uint7
  status.esc_index = 40;          // uint5
  status.rpm = -1'000'000;        // int18
  const auto s = decoded<esc::Status>(encoded(status));
  EXPECT_EQ(s.power_rating_pct, 127);
  EXPECT_EQ(s.esc_index, 31);
  EXPECT_EQ(s.rpm, -131072);

  esc::StatusExtended ext;
  ext.motor_temperature_degC = 300;  // int9
  ext.status_flags = 0xFFFFFFFF;     // uint19
  const auto e = decoded<esc::StatusExtended>(encoded(ext));
  EXPECT_EQ(e.motor_temperature_degC, 255);
  EXPECT_EQ(e.status_flags, 0x7FFFFU);
  ext.motor_temperature_degC = -300;
  EXPECT_EQ(decoded<esc::StatusExtended>(encoded(ext)).motor_temperature_degC, -256);

  protocol::NodeStatus ns;
  ns.health = 9;  // uint2
  EXPECT_EQ(decoded<protocol::NodeStatus>(encoded(ns)).health, 3);
}

TEST(Codec, SaturatedFloat16ClampsToMaxFinite) {
  esc::Status status;
  status.voltage = 1e6F;
  status.current = -std::numeric_limits<float>::infinity();
  status.temperature = std::numeric_limits<float>::quiet_NaN();
  const auto s = decoded<esc::Status>(encoded(status));
  EXPECT_EQ(s.voltage, 65504.0F);
  EXPECT_EQ(s.current, -65504.0F);
  EXPECT_TRUE(std::isnan(s.temperature));
}

TEST(Codec, TruncatedDropsTopBits) {
  dsdl::uavcan::Timestamp ts;
  ts.usec = (std::uint64_t{1} << 56) + 5;
  const auto bytes = encoded(ts);
  EXPECT_EQ(bytes, (std::vector<std::uint8_t>{5, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(decoded<dsdl::uavcan::Timestamp>(bytes).usec, 5U);
  ts.usec = ~std::uint64_t{0};
  EXPECT_EQ(decoded<dsdl::uavcan::Timestamp>(encoded(ts)).usec, 0x00FFFFFFFFFFFFFFULL);
  protocol::GlobalTimeSync sync;
  sync.previous_transmission_timestamp_usec = 0x0123456789ABCDEFULL;
  EXPECT_EQ(decoded<protocol::GlobalTimeSync>(encoded(sync)).previous_transmission_timestamp_usec,
            0x0023456789ABCDEFULL);
}

TEST(Codec, ConstantsEncode) {
  protocol::RestartNode::Request restart;
  restart.magic_number = protocol::RestartNode::Request::MAGIC_NUMBER;
  EXPECT_EQ(encoded(restart), (std::vector<std::uint8_t>{0x1E, 0x1B, 0x55, 0xCE, 0xAC}));
  protocol::RestartNode::Response ok;
  ok.ok = true;
  EXPECT_EQ(encoded(ok), (std::vector<std::uint8_t>{0x80}));
}

// ---- tail array optimization -----------------------------------------------------------------

TEST(Codec, TailArrayOptimizationOff) {
  esc::RawCommand cmd;
  cmd.cmd = {0, 1638, 3277, 4915, 6553, 8191};
  const auto with_tao = encoded(cmd, true);
  EXPECT_EQ(with_tao.size(), 11U);
  const auto without = encoded(cmd, false);
  EXPECT_EQ(without.size(), 12U);  // 5 + 84 bits
  EXPECT_EQ(without[0] >> 3, 6);   // the 5-bit length prefix
  // The rest is the TAO stream shifted by 5 bits.
  std::vector<std::uint8_t> expected(12);
  BitWriter w(expected);
  w.write_uint(6, 5);
  for (std::int16_t v : cmd.cmd) w.write_int(v, 14);
  EXPECT_EQ(w.finish(), 12U);
  EXPECT_EQ(without, expected);
  EXPECT_EQ(decoded<esc::RawCommand>(without, DecodeStatus::kOk, false), cmd);
  EXPECT_EQ(decoded<esc::RawCommand>(with_tao, DecodeStatus::kOk, true), cmd);

  protocol::GetNodeInfo::Response info;
  EXPECT_TRUE(info.name.assign(std::string_view("node")));
  const auto info_tao = encoded(info, true);
  const auto info_fd = encoded(info, false);
  EXPECT_EQ(info_tao.size(), 7U + 15U + 19U + 4U);
  EXPECT_EQ(info_fd.size(), 7U + 15U + 19U + 5U);  // + 7-bit prefix
  EXPECT_EQ(decoded<protocol::GetNodeInfo::Response>(info_fd, DecodeStatus::kOk, false), info);
  EXPECT_EQ(decoded<protocol::GetNodeInfo::Response>(info_tao, DecodeStatus::kOk, true), info);
}

TEST(Codec, TailArrayOnlyForTheLastFieldAndWideElements) {
  // Solution: the two inner covariances keep their prefix (void4 + 4-bit length = 1 byte).
  ahrs::Solution solution;
  solution.orientation_covariance = {1.0F, 2.0F};
  solution.linear_acceleration_covariance = {0.5F};
  const auto bytes = encoded(solution);
  EXPECT_EQ(bytes.size(), 29U + 4U + 2U);
  EXPECT_EQ(bytes[15], 0x02);  // void4 then length 2
  EXPECT_EQ(decoded<ahrs::Solution>(bytes), solution);
  // RCInput: uint12 elements are >= 8 bits, so rcin is a tail array.
  dsdl::dronecan::sensors::rc::RCInput rc;
  rc.rcin = {1000, 1500, 2000};
  EXPECT_EQ(encoded(rc).size(), (16U + 8U + 4U + 36U + 7U) / 8U);
  EXPECT_EQ(decoded<dsdl::dronecan::sensors::rc::RCInput>(encoded(rc)), rc);
  // A union in tail position passes TAO to its alternative.
  param::Value value;
  value.union_tag = param::Value::kTagStringValue;
  EXPECT_TRUE(value.string_value.assign(std::string_view("abc")));
  EXPECT_EQ(encoded(value, true).size(), 4U);   // 3 + 24 bits
  EXPECT_EQ(encoded(value, false).size(), 5U);  // 3 + 8 + 24 bits
  EXPECT_EQ(decoded<param::Value>(encoded(value, true)), value);
  EXPECT_EQ(decoded<param::Value>(encoded(value, false), DecodeStatus::kOk, false), value);
  // Arrays of compounds as a tail array (fixed-size elements).
  protocol::GetTransportStats::Response stats;
  stats.transfers_tx = 1;
  stats.can_iface_stats.resize(2);
  stats.can_iface_stats[1].errors = 7;
  const auto stats_bytes = encoded(stats);
  EXPECT_EQ(stats_bytes.size(), (3U * 48U + 2U * 144U) / 8U);
  EXPECT_EQ(decoded<protocol::GetTransportStats::Response>(stats_bytes), stats);
  EXPECT_EQ(decoded<protocol::GetTransportStats::Response>(encoded(stats, false), DecodeStatus::kOk,
                                                           false),
            stats);
}

// ---- decode errors ---------------------------------------------------------------------------

TEST(Codec, TailArrayTooLong) {
  EXPECT_EQ(decoded<esc::RawCommand>(std::vector<std::uint8_t>(35, 0)).cmd.size(), 20U);
  decoded<esc::RawCommand>(std::vector<std::uint8_t>(36, 0), DecodeStatus::kArrayTooLong);
  decoded<esc::RawCommand>(std::vector<std::uint8_t>(37, 0), DecodeStatus::kArrayTooLong);
  decoded<esc::RawCommand>(std::vector<std::uint8_t>(100, 0), DecodeStatus::kArrayTooLong);
  // Allocation.unique_id: uint8[<=16] in tail position.
  std::vector<std::uint8_t> alloc(1 + 16, 0xAB);
  EXPECT_EQ(decoded<protocol::dynamic_node_id::Allocation>(alloc).unique_id.size(), 16U);
  alloc.push_back(0);
  decoded<protocol::dynamic_node_id::Allocation>(alloc, DecodeStatus::kArrayTooLong);
  std::vector<std::uint8_t> log(1 + 91, 'x');
  log[0] = 0;  // level 0, source length 0
  decoded<protocol::debug::LogMessage>(log, DecodeStatus::kArrayTooLong);
  log.pop_back();
  EXPECT_EQ(decoded<protocol::debug::LogMessage>(log).text.size(), 90U);
}

TEST(Codec, LengthPrefixTooLong) {
  // RawCommand without TAO: prefix 21 (> 20).
  std::vector<std::uint8_t> cmd(40, 0);
  cmd[0] = 21 << 3;
  decoded<esc::RawCommand>(cmd, DecodeStatus::kArrayTooLong, false);
  cmd[0] = 20 << 3;
  decoded<esc::RawCommand>(std::vector<std::uint8_t>(cmd.begin(), cmd.begin() + 36),
                           DecodeStatus::kOk, false);
  // Solution.orientation_covariance: 4-bit prefix 10 (> 9), not in tail position.
  std::vector<std::uint8_t> solution(59, 0);  // 376 fixed bits + 6 tail elements
  solution[15] = 0x0A;
  decoded<ahrs::Solution>(solution, DecodeStatus::kArrayTooLong);
  solution[15] = 0x09;
  EXPECT_EQ(decoded<ahrs::Solution>(solution).orientation_covariance.size(), 9U);
  // GetSet request: name [<=92] (7-bit prefix) is the tail; Value.string_value [<=128] has an
  // 8-bit prefix: 129 is too long.
  std::vector<std::uint8_t> getset(200, 0);
  BitWriter w(getset);
  w.write_uint(0, 13);
  w.write_uint(4, 3);  // string_value
  w.write_uint(129, 8);
  decoded<param::GetSet::Request>(getset, DecodeStatus::kArrayTooLong);
}

TEST(Codec, TruncatedPayloads) {
  const std::vector<std::uint8_t> status{0xD2, 0x04, 0, 0, 0, 0, 0};
  decoded<protocol::NodeStatus>(std::vector<std::uint8_t>(status.begin(), status.end() - 1),
                                DecodeStatus::kTruncated);
  decoded<protocol::NodeStatus>({}, DecodeStatus::kTruncated);
  // A tail array of 14-bit elements that ends inside an element.
  EXPECT_EQ(decoded<esc::RawCommand>({0, 0}).cmd.size(), 1U);     // 16 bits: 1 element + 2 pad bits
  decoded<esc::RawCommand>({0, 0, 0}, DecodeStatus::kTruncated);  // 24 bits: 1 element + 10 bits
}

TEST(Codec, TrailingBytes) {
  std::vector<std::uint8_t> payload{0xD2, 0x04, 0, 0, 0x48, 0xEF, 0xBE, 0x00};
  const auto value = decoded<protocol::NodeStatus>(payload, DecodeStatus::kTrailingBytes);
  EXPECT_EQ(value.uptime_sec, 1234U);  // still complete
  EXPECT_EQ(value.vendor_specific_status_code, 0xBEEF);
  decoded<protocol::GetNodeInfo::Request>({0x00}, DecodeStatus::kTrailingBytes);
  decoded<protocol::GetNodeInfo::Request>({}, DecodeStatus::kOk);
  esc::RawCommand cmd;
  cmd.cmd = {1, 2};
  auto fd = encoded(cmd, false);
  fd.push_back(0);
  EXPECT_EQ(decoded<esc::RawCommand>(fd, DecodeStatus::kTrailingBytes, false), cmd);
}

// ---- unions ----------------------------------------------------------------------------------

TEST(Codec, UnionRoundTripsEveryAlternative) {
  param::GetSet::Request request;
  request.index = 7;
  EXPECT_TRUE(request.name.assign(std::string_view("ESC_CMD_TIMO")));
  for (std::uint8_t tag = 0; tag < param::Value::kAlternativeCount; ++tag) {
    request.value = {};
    request.value.union_tag = tag;
    request.value.integer_value = tag == param::Value::kTagIntegerValue ? -5 : 0;
    request.value.real_value = tag == param::Value::kTagRealValue ? 0.25F : 0.0F;
    request.value.boolean_value = tag == param::Value::kTagBooleanValue ? 1 : 0;
    if (tag == param::Value::kTagStringValue) {
      EXPECT_TRUE(request.value.string_value.assign(std::string_view("hello")));
    }
    EXPECT_EQ(decoded<param::GetSet::Request>(encoded(request)), request) << int{tag};
  }
  // Only the selected alternative is serialized; decode resets the others.
  param::Value value;
  value.union_tag = param::Value::kTagBooleanValue;
  value.boolean_value = 1;
  value.integer_value = 99;  // ignored
  EXPECT_EQ(encoded(value), (std::vector<std::uint8_t>{0x60, 0x20}));
  param::Value reused;
  reused.integer_value = 42;
  EXPECT_EQ(decode(encoded(value), reused), DecodeStatus::kOk);
  EXPECT_EQ(reused.integer_value, 0);
  EXPECT_EQ(reused.boolean_value, 1);

  param::GetSet::Response response;
  response.value.union_tag = param::Value::kTagRealValue;
  response.value.real_value = 1.5F;
  response.max_value.union_tag = param::NumericValue::kTagIntegerValue;
  response.max_value.integer_value = 1000;
  EXPECT_TRUE(response.name.assign(std::string_view("X")));
  EXPECT_EQ(decoded<param::GetSet::Response>(encoded(response)), response);
  DecodeStatus status = DecodeStatus::kTruncated;
  EXPECT_EQ(dsdl::describe(TypeKind::kService, 11, false, encoded(response), false, status),
            "uavcan.protocol.param.GetSet.Response value={real_value=1.5} "
            "default_value={empty={}} max_value={integer_value=1000} min_value={empty={}} "
            "name=\"X\"");
  EXPECT_EQ(status, DecodeStatus::kOk);
}

TEST(Codec, BadUnionTag) {
  for (std::uint8_t tag = 5; tag < 8; ++tag) {
    decoded<param::GetSet::Request>({0x00, tag}, DecodeStatus::kBadUnionTag);
    decoded<param::Value>({static_cast<std::uint8_t>(tag << 5)}, DecodeStatus::kBadUnionTag);
  }
  decoded<param::NumericValue>({0xC0}, DecodeStatus::kBadUnionTag);  // tag 3 of 3
}

TEST(Codec, EmptyTypes) {
  EXPECT_TRUE(encoded(param::Empty{}).empty());
  EXPECT_TRUE(encoded(protocol::GetNodeInfo::Request{}).empty());
  EXPECT_EQ(encode(param::Empty{}, std::span<std::uint8_t>{}), 0U);
  decoded<param::Empty>({}, DecodeStatus::kOk);
}

TEST(Codec, EncodeIntoTooSmallBuffer) {
  protocol::NodeStatus status;
  status.uptime_sec = 1;
  std::vector<std::uint8_t> small(6, 0xEE);
  EXPECT_EQ(encode(status, small), 0U);
  std::vector<std::uint8_t> exact(7);
  EXPECT_EQ(encode(status, exact), 7U);
  esc::RawCommand cmd;
  cmd.cmd = {1, 2, 3};
  std::vector<std::uint8_t> five(5);
  EXPECT_EQ(encode(cmd, five), 0U);  // 42 bits need 6 bytes
  std::vector<std::uint8_t> six(6);
  EXPECT_EQ(encode(cmd, six), 6U);
}

// ---- describe --------------------------------------------------------------------------------

TEST(Codec, DescribeErrorsAndUnknownTypes) {
  DecodeStatus status = DecodeStatus::kOk;
  EXPECT_EQ(dsdl::describe(TypeKind::kMessage, 341, false, std::vector<std::uint8_t>{1, 2}, false,
                           status),
            "uavcan.protocol.NodeStatus !truncated");
  EXPECT_EQ(status, DecodeStatus::kTruncated);
  EXPECT_EQ(
      dsdl::describe(TypeKind::kMessage, 341, false, std::vector<std::uint8_t>{1, 2}, true, status),
      "{\"type\":\"uavcan.protocol.NodeStatus\",\"status\":\"truncated\"}");
  const std::vector<std::uint8_t> long_status{1, 0, 0, 0, 0, 0, 0, 9};
  EXPECT_EQ(dsdl::describe(TypeKind::kMessage, 341, false, long_status, false, status),
            "uavcan.protocol.NodeStatus uptime_sec=1 health=0 mode=0 sub_mode=0 "
            "vendor_specific_status_code=0 !trailing_bytes");
  status = DecodeStatus::kBadUnionTag;
  EXPECT_EQ(dsdl::describe(TypeKind::kMessage, 2, false, long_status, false, status), "");
  EXPECT_EQ(status, DecodeStatus::kBadUnionTag);  // untouched
  std::string out = "prefix:";
  EXPECT_FALSE(dsdl::describe_to(out, TypeKind::kService, 200, true, long_status, false, status));
  EXPECT_EQ(out, "prefix:");
  EXPECT_TRUE(dsdl::describe_to(out, TypeKind::kService, 5, false, std::vector<std::uint8_t>{0x80},
                                false, status));
  EXPECT_EQ(out, "prefix:uavcan.protocol.RestartNode.Response ok=true");
}

TEST(Codec, DescribeFloatsRoundTrip) {
  ahrs::RawIMU imu;
  imu.integration_interval = 0.0025F;
  imu.rate_gyro_integral = {0.1F, 1e-30F, -3.4028235e38F};
  imu.covariance = {std::numeric_limits<float>::infinity()};
  const std::string text = hilbench::can::codec::to_text(imu);
  EXPECT_NE(text.find("integration_interval=0.0025 "), std::string::npos) << text;
  EXPECT_NE(text.find("rate_gyro_integral=[0.1,1e-30,-3.4028235e+38]"), std::string::npos) << text;
  EXPECT_NE(text.find("covariance=[inf]"), std::string::npos) << text;
  const std::string json = hilbench::can::codec::to_text(imu, true);
  EXPECT_NE(json.find("\"covariance\":[null]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"timestamp\":{\"usec\":0}"), std::string::npos) << json;
  protocol::debug::LogMessage log;
  EXPECT_TRUE(log.text.assign(std::string_view("say \"hi\" \\o/")));
  EXPECT_NE(hilbench::can::codec::to_text(log).find("text=\"say \\\"hi\\\" \\\\o/\""),
            std::string::npos)
      << hilbench::can::codec::to_text(log);
  log.text = {0x01, 'a'};  // not printable: numbers
  EXPECT_NE(hilbench::can::codec::to_text(log).find("text=[1,97]"), std::string::npos);
}

// ---- hilbench.debug.AttitudeEstimate (20303): one classic frame, 1e-4 rad, saturated ----------

TEST(Codec, AttitudeEstimateRoundTripsInOneClassicFrame) {
  using dsdl::hilbench::debug::AttitudeEstimate;
  namespace ae = hilbench::can::attitude_estimate;
  static_assert(AttitudeEstimate::kDefaultDataTypeId == ae::kDataTypeId);
  static_assert(AttitudeEstimate::kMaxBits == 48 && AttitudeEstimate::kMaxBytes == 6);
  static_assert(
      std::is_same_v<decltype(AttitudeEstimate::euler_100urad), std::array<std::int16_t, 3>>);
  AttitudeEstimate e;
  const double rad[3] = {0.0012345, -M_PI, 0.5};  // pitch, roll, yaw
  for (std::size_t i = 0; i < 3; ++i) e.euler_100urad[i] = ae::to_units(rad[i]);
  EXPECT_EQ(e.euler_100urad[0], 12);
  EXPECT_EQ(e.euler_100urad[1], -31416);
  EXPECT_EQ(e.euler_100urad[2], 5000);
  for (bool tao : {true, false}) {
    const std::vector<std::uint8_t> bytes = encoded(e, tao);
    ASSERT_EQ(bytes.size(), 6u) << "6 payload bytes + the tail byte: one classic CAN frame";
    // int16 little-endian, as DSDL lays out multi-byte fields.
    EXPECT_EQ(bytes[0], 12);
    EXPECT_EQ(bytes[1], 0);
    EXPECT_EQ(decoded<AttitudeEstimate>(bytes, DecodeStatus::kOk, tao), e);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(ae::to_rad(e.euler_100urad[i]), rad[i], 0.5e-4) << i;
  }
  // The resolution: rounding at most half a unit (0.0029 deg) anywhere in the range.
  for (double r = -M_PI; r <= M_PI; r += 0.0123) {
    EXPECT_LE(std::abs(ae::to_rad(ae::to_units(r)) - r), 0.5e-4 + 1e-12) << r;
  }
  EXPECT_EQ(ae::to_units(4.0), 32767);
  EXPECT_EQ(ae::to_units(-4.0), -32768);
  EXPECT_EQ(ae::to_units(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(ae::to_units(std::numeric_limits<double>::infinity()), 32767);
  // The extremes decode as they are.
  EXPECT_EQ(decoded<AttitudeEstimate>(std::vector<std::uint8_t>{0xFF, 0x7F, 0x00, 0x80, 0, 0})
                .euler_100urad,
            (std::array<std::int16_t, 3>{32767, -32768, 0}));
}

}  // namespace
