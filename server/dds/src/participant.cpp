#include "hilbench/dds/participant.hpp"

#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/TCPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <memory>
#include <sstream>
#include <string>

#include "participant_core.hpp"
#include "qos_text.hpp"

namespace hilbench::dds {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastdds::rtps;

namespace {

// "UDPv4 [127.0.0.1]", "UDPv4 [*]" (no whitelist), "SHM", ...
std::string transport_text(const frtps::TransportDescriptorInterface& descriptor) {
  std::string kind = "other";
  if (dynamic_cast<const frtps::UDPv4TransportDescriptor*>(&descriptor) != nullptr) {
    kind = "UDPv4";
  } else if (dynamic_cast<const frtps::UDPv6TransportDescriptor*>(&descriptor) != nullptr) {
    kind = "UDPv6";
  } else if (dynamic_cast<const frtps::TCPv4TransportDescriptor*>(&descriptor) != nullptr) {
    kind = "TCPv4";
  } else if (dynamic_cast<const frtps::TCPv6TransportDescriptor*>(&descriptor) != nullptr) {
    kind = "TCPv6";
  } else if (dynamic_cast<const frtps::SharedMemTransportDescriptor*>(&descriptor) != nullptr) {
    return "SHM";
  }
  const auto* socket = dynamic_cast<const frtps::SocketTransportDescriptor*>(&descriptor);
  if (socket == nullptr) {
    return kind;
  }
  std::string interfaces;
  for (const std::string& address : socket->interfaceWhiteList) {
    interfaces += (interfaces.empty() ? "" : " ") + address;
  }
  return kind + " [" + (interfaces.empty() ? "*" : interfaces) + "]";
}

}  // namespace

DdsParticipant::DdsParticipant(int domain_id, const std::string& profiles_xml_path,
                               const std::string& participant_profile)
    : DdsParticipant(domain_id, profiles_xml_path, participant_profile, DdsParticipantOptions{}) {}

DdsParticipant::DdsParticipant(int domain_id, const std::string& profiles_xml_path,
                               const std::string& participant_profile,
                               const DdsParticipantOptions& options)
    : core_(std::make_shared<detail::ParticipantCore>(domain_id, profiles_xml_path,
                                                      participant_profile, options)) {}

DdsParticipant::~DdsParticipant() = default;
DdsParticipant::DdsParticipant(DdsParticipant&&) noexcept = default;
DdsParticipant& DdsParticipant::operator=(DdsParticipant&&) noexcept = default;

int DdsParticipant::domain_id() const { return core_->domain_id; }

const std::string& DdsParticipant::profiles_xml_path() const { return core_->profiles_xml_path; }

const std::string& DdsParticipant::participant_profile() const {
  return core_->participant_profile;
}

bool DdsParticipant::secure() const { return core_->secure; }

ParticipantNetwork DdsParticipant::network() const {
  const fdds::DomainParticipantQos& qos = core_->participant->get_qos();
  ParticipantNetwork network;
  network.builtin_transports = qos.transport().use_builtin_transports;
  for (const auto& descriptor : qos.transport().user_transports) {
    network.user_transports.push_back(transport_text(*descriptor));
  }
  const auto& wire = qos.wire_protocol();
  network.initial_peers = detail::locator_texts(wire.builtin.initialPeersList);
  network.locators.name = qos.name().to_string();
  std::ostringstream prefix;
  prefix << core_->participant->guid().guidPrefix;
  network.locators.guid_prefix = prefix.str();
  network.locators.metatraffic_unicast =
      detail::locator_texts(wire.builtin.metatrafficUnicastLocatorList);
  network.locators.metatraffic_multicast =
      detail::locator_texts(wire.builtin.metatrafficMulticastLocatorList);
  network.locators.default_unicast = detail::locator_texts(wire.default_unicast_locator_list);
  network.locators.default_multicast = detail::locator_texts(wire.default_multicast_locator_list);
  return network;
}

std::vector<ParticipantLocators> DdsParticipant::discovered_participants() const {
  return core_->discovery.participants();
}

}  // namespace hilbench::dds
