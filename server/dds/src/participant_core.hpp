#pragma once
// The Fast DDS side of DdsParticipant (private to hilbench_dds): the DomainParticipant, its one
// Publisher and one Subscriber, the topics made so far, and the discovery record.
//
// Writer and reader cores hold a shared_ptr to it, so it is destroyed only after every DataWriter
// and DataReader made from it: then delete_contained_entities() finds only the publisher,
// subscriber and topics, and delete_participant() cannot fail for entities still in use.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "hilbench/dds/participant.hpp"
#include "hilbench/dds/participant_network.hpp"

namespace hilbench::dds::detail {

/// Keeps the locators every remote participant announced (SPDP), by GUID prefix.
class DiscoveryRecord : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  std::vector<ParticipantLocators> participants() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, ParticipantLocators> participants_;
};

class ParticipantCore {
 public:
  ParticipantCore(int domain_id, std::string profiles_xml_path, std::string participant_profile,
                  const DdsParticipantOptions& options = {});
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  /// The topic of that name, made on first use with the type make_type() describes (registered
  /// once). Throws if the name is already a topic of another type.
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name, MakeType make_type);

  /// "in config/dds/profiles.xml (participant profile hilbench_loopback)", for error messages.
  std::string where() const;

  int domain_id;
  int participant_id = -1;  ///< RTPS participant id (ports 7410 + 250 d + 2 id, 7411 + ...)
  std::string profiles_xml_path;
  std::string participant_profile;
  bool secure = false;  ///< made with DDS Security
  DiscoveryRecord discovery;
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  eprosima::fastdds::dds::Publisher* publisher = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;

 private:
  void destroy();

  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace hilbench::dds::detail
