#include "qos_text.hpp"

#include <sstream>

namespace hilbench::dds::detail {

namespace fdds = eprosima::fastdds::dds;

EndpointQos endpoint_qos(const fdds::ReliabilityQosPolicy& reliability,
                         const fdds::DurabilityQosPolicy& durability,
                         const fdds::HistoryQosPolicy& history,
                         const fdds::DataSharingQosPolicy& data_sharing) {
  EndpointQos qos;
  qos.data_sharing = data_sharing.kind() != fdds::DataSharingKind::OFF;
  qos.reliability = reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
  switch (durability.kind) {
    case fdds::VOLATILE_DURABILITY_QOS:
      qos.durability = "VOLATILE";
      break;
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
      qos.durability = "TRANSIENT_LOCAL";
      break;
    case fdds::TRANSIENT_DURABILITY_QOS:
      qos.durability = "TRANSIENT";
      break;
    case fdds::PERSISTENT_DURABILITY_QOS:
      qos.durability = "PERSISTENT";
      break;
  }
  qos.history = history.kind == fdds::KEEP_ALL_HISTORY_QOS ? "KEEP_ALL" : "KEEP_LAST";
  qos.history_depth = history.depth;
  return qos;
}

std::string locator_text(const eprosima::fastrtps::rtps::Locator_t& locator) {
  std::ostringstream text;
  text << locator;
  return text.str();
}

}  // namespace hilbench::dds::detail
