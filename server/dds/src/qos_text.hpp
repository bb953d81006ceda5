#pragma once
// Fast DDS QoS and locators as the text hilbench_dds reports them (endpoint_qos.hpp,
// participant_network.hpp): the XML's spelling for QoS kinds, Fast DDS's operator<< for locators.
#include <fastdds/rtps/common/Locator.h>

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <string>
#include <vector>

#include "hilbench/dds/endpoint_qos.hpp"

namespace hilbench::dds::detail {

EndpointQos endpoint_qos(const eprosima::fastdds::dds::ReliabilityQosPolicy& reliability,
                         const eprosima::fastdds::dds::DurabilityQosPolicy& durability,
                         const eprosima::fastdds::dds::HistoryQosPolicy& history,
                         const eprosima::fastdds::dds::DataSharingQosPolicy& data_sharing);

std::string locator_text(const eprosima::fastrtps::rtps::Locator_t& locator);

template <typename Locators>
std::vector<std::string> locator_texts(const Locators& locators) {
  std::vector<std::string> texts;
  for (const auto& locator : locators) {
    texts.push_back(locator_text(locator));
  }
  return texts;
}

}  // namespace hilbench::dds::detail
