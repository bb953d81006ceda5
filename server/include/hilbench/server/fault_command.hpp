#pragma once
// A validated INJECT_FAULT / CLEAR_FAULT as plain numbers, for the real-time thread's command
// queue (BenchCommand::fault): the fault's kind, its parameters in catalogue order
// (fault_catalog.hpp) and the CAN target already parsed, so that no string reaches the
// real-time path. What each fault does: fault_state.hpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "hilbench/can/can_frame.hpp"
#include "hilbench/server/fault_catalog.hpp"

namespace hilbench::server {

inline constexpr int kFaultMotorCount = 6;
inline constexpr std::size_t kFaultValueCount = 6;

/// Which frames a CAN fault acts on, as numbers (parsed off the real-time thread).
struct FaultTarget {
  enum class Kind : std::uint8_t { kAll, kDataType, kCanId };
  Kind kind = Kind::kAll;
  bool service = false;            ///< kDataType: a service type (requests and responses)
  std::uint16_t data_type_id = 0;  ///< kDataType
  std::uint32_t can_id = 0;        ///< kCanId: the exact 29-bit ID
};

/// "all", "id:0x..." or a DroneCAN data type's full name (check_fault_target() says why not).
std::optional<FaultTarget> parse_fault_target(std::string_view text);
/// True when the frame is one the target names (a data type: from its decoded CAN ID).
bool fault_target_matches(const FaultTarget& target, const can::CanFrame& frame);

/// An INJECT_FAULT or CLEAR_FAULT that passed validation, for the real-time thread.
struct FaultCommand {
  FaultKind kind = FaultKind::kMotorLoss;
  bool all = false;  ///< CLEAR_FAULT "all"
  std::array<double, kFaultValueCount> values{};
  FaultTarget target{};
};

}  // namespace hilbench::server
