#pragma once
// The QoS a data writer or reader actually got, in the XML's spelling, so tests and diagnostics
// can compare it with config/dds/profiles*.xml without the Fast DDS headers.
#include <cstdint>
#include <string>

namespace hilbench::dds {

struct EndpointQos {
  std::string reliability;  ///< "BEST_EFFORT" or "RELIABLE"
  std::string durability;   ///< "VOLATILE", "TRANSIENT_LOCAL", "TRANSIENT" or "PERSISTENT"
  std::string history;      ///< "KEEP_LAST" or "KEEP_ALL"
  std::int32_t history_depth = 0;
  /// Fast DDS data sharing (delivery through /dev/shm files between processes of one host). Off
  /// for every endpoint hilbench_dds makes (reader_core.cpp says why).
  bool data_sharing = false;
};

}  // namespace hilbench::dds
