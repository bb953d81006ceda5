#include "hilbench/server/fault_command.hpp"

#include <cstdlib>
#include <string>

#include "hilbench/can/transfer/can_id.hpp"
#include "hilbench/dsdl/registry.hpp"

namespace hilbench::server {

std::optional<FaultTarget> parse_fault_target(std::string_view text) {
  if (!check_fault_target(text).empty()) return std::nullopt;
  FaultTarget t;
  if (text == "all") return t;
  if (text.starts_with("id:")) {
    t.kind = FaultTarget::Kind::kCanId;
    t.can_id =
        static_cast<std::uint32_t>(std::strtoull(std::string(text.substr(3)).c_str(), nullptr, 0));
    return t;
  }
  for (const dsdl::TypeInfo& info : dsdl::kTypes) {
    if (info.full_name != text) continue;
    t.kind = FaultTarget::Kind::kDataType;
    t.service = info.kind == can::codec::TypeKind::kService;
    t.data_type_id = static_cast<std::uint16_t>(info.default_data_type_id);
    return t;
  }
  return std::nullopt;
}

bool fault_target_matches(const FaultTarget& target, const can::CanFrame& frame) {
  switch (target.kind) {
    case FaultTarget::Kind::kAll:
      return true;
    case FaultTarget::Kind::kCanId:
      return frame.extended && frame.id == target.can_id;
    case FaultTarget::Kind::kDataType: {
      if (!frame.extended || frame.error) return false;
      can::TransferHeader h;
      if (can::decode_can_id(frame.id, h) != can::TransferError::kOk) return false;
      const bool service = h.kind != can::TransferKind::kMessage;
      // Anonymous messages carry only 2 bits of their type ID: never a named type's frames.
      if (!service && h.source_node_id == 0) return false;
      return service == target.service && h.data_type_id == target.data_type_id;
    }
  }
  return false;
}

}  // namespace hilbench::server
