#include "participant_core.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "qos_text.hpp"

namespace hilbench::dds::detail {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

namespace {

// RTPS port arithmetic: 7400 + 250 * domain must stay below 65536 with the participant offsets.
constexpr int kMaxDomainId = 232;

// Whether the XML text has a <participant ... profile_name="name" ...> start tag. Fast DDS keeps
// the profiles of every file loaded so far in one process-wide table, so asking Fast DDS alone
// would also accept a profile that some other file defined.
bool defines_participant_profile(const std::string& xml, const std::string& name) {
  const std::string double_quoted = "profile_name=\"" + name + "\"";
  const std::string single_quoted = "profile_name='" + name + "'";
  for (std::size_t at = xml.find("<participant"); at != std::string::npos;
       at = xml.find("<participant", at + 1)) {
    const std::size_t end = xml.find('>', at);
    const std::string tag = xml.substr(at, end == std::string::npos ? end : end - at);
    if (tag.find(double_quoted) != std::string::npos ||
        tag.find(single_quoted) != std::string::npos) {
      return true;
    }
  }
  return false;
}

// Participant ids of the live ParticipantCores of this process, per domain. Fast DDS 2.9 gives
// automatic ids from a counter that never goes back (the fifth participant a process creates gets
// id 4 even when the first four are gone), and a peer that discovers through initial peers on
// 127.0.0.1 only looks at the ports of ids 0..maxInitialPeersRange-1; worse, creating a second
// participant with an id already in use in the process crashes inside create_participant. So
// ids are given here: the lowest one free in this process. Another process on the same id and
// domain is no problem: Fast DDS then moves to the next free port pair by itself.
class ParticipantIds {
 public:
  static ParticipantIds& instance() {
    static ParticipantIds ids;
    return ids;
  }
  int acquire_lowest(int domain_id) {
    const std::lock_guard lock(mutex_);
    int id = 0;
    while (used_.count({domain_id, id}) != 0) {
      ++id;
    }
    used_.insert({domain_id, id});
    return id;
  }
  bool acquire(int domain_id, int id) {
    const std::lock_guard lock(mutex_);
    return used_.insert({domain_id, id}).second;
  }
  void release(int domain_id, int id) {
    const std::lock_guard lock(mutex_);
    used_.erase({domain_id, id});
  }

 private:
  std::mutex mutex_;
  std::set<std::pair<int, int>> used_;
};

}  // namespace

void DiscoveryRecord::on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                               ParticipantDiscoveryInfo&& info) {
  std::ostringstream prefix;
  prefix << info.info.m_guid.guidPrefix;
  const std::lock_guard lock(mutex_);
  switch (info.status) {
    case ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: {
      ParticipantLocators& entry = participants_[prefix.str()];
      entry.name = info.info.m_participantName.to_string();
      entry.guid_prefix = prefix.str();
      entry.metatraffic_unicast = locator_texts(info.info.metatraffic_locators.unicast);
      entry.metatraffic_multicast = locator_texts(info.info.metatraffic_locators.multicast);
      entry.default_unicast = locator_texts(info.info.default_locators.unicast);
      entry.default_multicast = locator_texts(info.info.default_locators.multicast);
      break;
    }
    case ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
    case ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
      participants_.erase(prefix.str());
      break;
  }
}

std::vector<ParticipantLocators> DiscoveryRecord::participants() const {
  const std::lock_guard lock(mutex_);
  std::vector<ParticipantLocators> list;
  for (const auto& [prefix, entry] : participants_) {
    list.push_back(entry);
  }
  return list;
}

ParticipantCore::ParticipantCore(int domain_id_in, std::string profiles_xml_path_in,
                                 std::string participant_profile_in,
                                 const DdsParticipantOptions& options)
    : domain_id(domain_id_in),
      profiles_xml_path(std::move(profiles_xml_path_in)),
      participant_profile(std::move(participant_profile_in)),
      secure(options.security.enabled) {
  if (domain_id < 0 || domain_id > kMaxDomainId) {
    throw std::runtime_error("DDS domain id " + std::to_string(domain_id) + " is outside 0.." +
                             std::to_string(kMaxDomainId) + " " + where());
  }
  std::ifstream file(profiles_xml_path);
  if (!file) {
    throw std::runtime_error("DDS profiles file " + profiles_xml_path +
                             " cannot be read (participant profile " + participant_profile + ")");
  }
  const std::string xml{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};

  // First thing on the factory: load the file (see participant.hpp).
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profiles_xml_path) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profiles file " + profiles_xml_path +
                             " was rejected by the Fast DDS XML parser (its messages are on "
                             "stdout); wanted participant profile " +
                             participant_profile);
  }
  fdds::DomainParticipantQos qos;
  if (!defines_participant_profile(xml, participant_profile) ||
      factory->get_participant_qos_from_profile(participant_profile, qos) !=
          ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profiles file " + profiles_xml_path +
                             " has no participant profile '" + participant_profile + "'");
  }
  // DDS Security: the plugins and their files as participant properties (security.hpp); checks
  // the files first, so a missing one is named here rather than deep in Fast DDS's log.
  for (auto& [name, value] : security_properties(options.security)) {
    qos.properties().properties().emplace_back(std::move(name), std::move(value));
  }
  // The profile may pin a participant id (<participantID>); otherwise the lowest free one.
  ParticipantIds& ids = ParticipantIds::instance();
  if (qos.wire_protocol().participant_id >= 0) {
    participant_id = qos.wire_protocol().participant_id;
    if (!ids.acquire(domain_id, participant_id)) {
      throw std::runtime_error("DDS participant id " + std::to_string(participant_id) +
                               " is already in use in this process on domain " +
                               std::to_string(domain_id) + " " + where());
    }
  } else {
    participant_id = ids.acquire_lowest(domain_id);
    qos.wire_protocol().participant_id = participant_id;
  }
  participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id), qos,
                                            &discovery, fdds::StatusMask::none());
  if (participant == nullptr) {
    // Fast DDS 2.9 keeps the RTPS participant id of a participant its security plugins refused
    // ("RTPSParticipant with the same ID already exists" for the next one on it): leave that id
    // taken for the rest of the process.
    if (!secure) {
      ids.release(domain_id, participant_id);
    }
    throw std::runtime_error(
        "DDS participant could not be created on domain " + std::to_string(domain_id) + " " +
        where() + (secure ? " with DDS Security (Fast DDS's reason is in its log)" : ""));
  }
  publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher == nullptr || subscriber == nullptr) {
    destroy();
    throw std::runtime_error("DDS publisher / subscriber could not be created " + where());
  }
}

ParticipantCore::~ParticipantCore() { destroy(); }

void ParticipantCore::destroy() {
  if (participant == nullptr) {
    return;
  }
  // Every writer and reader is gone (they own a reference to this core): what is left are the
  // publisher, the subscriber and the topics.
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  ParticipantIds::instance().release(domain_id, participant_id);
  participant = nullptr;
  publisher = nullptr;
  subscriber = nullptr;
}

std::string ParticipantCore::where() const {
  return "in " + profiles_xml_path + " (participant profile " + participant_profile + ")";
}

fdds::Topic* ParticipantCore::topic(const std::string& topic_name, MakeType make_type) {
  fdds::TypeSupport type(make_type());
  const std::string type_name = type.get_type_name();
  const std::lock_guard lock(topics_mutex_);
  if (const auto found = topics_.find(topic_name); found != topics_.end()) {
    if (found->second->get_type_name() != type_name) {
      throw std::runtime_error("DDS topic " + topic_name + " already has type " +
                               found->second->get_type_name() + ", not " + type_name);
    }
    return found->second;
  }
  if (participant->find_type(type_name).empty() &&
      participant->register_type(type) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS type " + type_name + " could not be registered " + where());
  }
  fdds::Topic* made = participant->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (made == nullptr) {
    throw std::runtime_error("DDS topic " + topic_name + " (type " + type_name +
                             ") could not be created " + where());
  }
  topics_.emplace(topic_name, made);
  return made;
}

}  // namespace hilbench::dds::detail
