#pragma once
// DdsParticipant: one DDS domain participant made from a named profile of a Fast DDS XML
// profiles file (config/dds/profiles.xml: loopback only; profiles-network.xml: the real network),
// and the factory of typed writers and readers on it.
//
// Construction loads the XML file with DomainParticipantFactory::load_XML_profiles_file BEFORE
// anything else touches the factory (Fast DDS reads XML lazily, and QoS fetched before the load
// silently ignores the file), then creates the participant from the named participant profile.
// Every failure throws std::runtime_error naming the file and the profile: a missing or
// unreadable file, a file the Fast DDS parser rejects (its errors go to stdout), a participant
// profile the file does not define, a domain id outside 0..232.
//
// Profiles are process-wide in Fast DDS: once a file is loaded its profiles stay, and a second
// file that defines a profile name again does not replace it (Fast DDS logs "Error adding
// profile" and keeps the first). profiles.xml and profiles-network.xml define the same data
// profiles, so using both in one process is harmless; one file per process is the rule.
//
// make_writer / make_reader take the generated PubSubType (e.g. hilbench::VehicleStatePubSubType
// from "hilbench/dds_types/VehicleStatePubSubTypes.h") and a data writer / reader profile name of
// the file (topics.hpp lists which topic uses which). The type is registered once per
// participant under its IDL name and the Topic is created once per name; asking for an existing
// topic name with another type, or for a profile the XML does not define, throws
// std::runtime_error naming the topic, type and profile.
//
// Thread safety: making writers and readers, and the queries below, may run on any thread.
// Lifetime: writers and readers keep what they need alive, so any destruction order is fine; a
// moved-from DdsParticipant may only be destroyed or assigned. Do not keep one in static storage
// (Fast DDS's factory is itself a static and may be gone first). Make every participant of the
// process through this class: it hands out the RTPS participant ids (participant_core.cpp), and
// Fast DDS 2.9 crashes when a second participant asks for an id already in use.
//
// DDS Security (security.hpp, docs/dds-security.md): DdsParticipantOptions::security.enabled adds
// the builtin plugins' properties to the profile's QoS. The files are checked first (a missing or
// unreadable one throws naming the option and the file); a participant Fast DDS then refuses
// (a bad certificate, a governance or permissions document that fails its signature or does not
// parse, permissions that do not allow the domain) throws "could not be created ... with DDS
// Security" (Fast DDS's own message goes to its log on stderr). With security on, make_writer /
// make_reader on a topic the permissions do not allow throw like any refused entity.
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "hilbench/dds/participant_network.hpp"
#include "hilbench/dds/reader.hpp"
#include "hilbench/dds/security.hpp"
#include "hilbench/dds/writer.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace hilbench::dds {

namespace detail {
class ParticipantCore;
using MakeType = eprosima::fastdds::dds::TopicDataType* (*)();
using ReaderCallback = std::function<void(ReaderCore&)>;
std::shared_ptr<WriterCore> make_writer_core(const std::shared_ptr<ParticipantCore>& participant,
                                             const std::string& topic_name,
                                             const std::string& qos_profile, MakeType make_type);
std::shared_ptr<ReaderCore> make_reader_core(const std::shared_ptr<ParticipantCore>& participant,
                                             const std::string& topic_name,
                                             const std::string& qos_profile, MakeType make_type,
                                             ReaderCallback on_data);
}  // namespace detail

class DdsParticipant {
 public:
  DdsParticipant(int domain_id, const std::string& profiles_xml_path,
                 const std::string& participant_profile = "hilbench_loopback");
  DdsParticipant(int domain_id, const std::string& profiles_xml_path,
                 const std::string& participant_profile, const DdsParticipantOptions& options);
  ~DdsParticipant();
  DdsParticipant(DdsParticipant&&) noexcept;
  DdsParticipant& operator=(DdsParticipant&&) noexcept;
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  template <typename PubSubType>
  DdsWriter<typename PubSubType::type> make_writer(const std::string& topic_name,
                                                   const std::string& qos_profile) {
    return DdsWriter<typename PubSubType::type>(
        detail::make_writer_core(core_, topic_name, qos_profile, &make_type<PubSubType>));
  }

  /// on_sample empty: poll with take(); otherwise see reader.hpp.
  template <typename PubSubType>
  DdsReader<typename PubSubType::type> make_reader(
      const std::string& topic_name, const std::string& qos_profile,
      typename DdsReader<typename PubSubType::type>::OnSample on_sample = {}) {
    using T = typename PubSubType::type;
    detail::ReaderCallback on_data;
    if (on_sample) {
      // One sample buffer per reader, and on_sample, taken one thread at a time: Fast DDS's
      // documentation does not promise that a reader's data callbacks come from one thread
      // only (each receive resource has its own), and the buffer would not survive two at
      // once. A test with two remote writers saw no overlap; the lock, uncontended, costs tens
      // of nanoseconds on a DDS thread.
      struct Shared {
        std::mutex mutex;
        T sample;
      };
      on_data = [shared = std::make_shared<Shared>(),
                 on_sample = std::move(on_sample)](detail::ReaderCore& core) {
        std::lock_guard lock(shared->mutex);
        while (detail::take(core, &shared->sample)) {
          on_sample(shared->sample);
        }
      };
    }
    return DdsReader<T>(detail::make_reader_core(core_, topic_name, qos_profile,
                                                 &make_type<PubSubType>, std::move(on_data)));
  }

  int domain_id() const;
  const std::string& profiles_xml_path() const;
  const std::string& participant_profile() const;
  /// Whether the participant runs with DDS Security (DdsParticipantOptions::security.enabled).
  bool secure() const;

  /// Transports, initial peers and locators as configured by the profile (participant_network.hpp).
  ParticipantNetwork network() const;

  /// Every other participant this one currently knows, with the locators it announced.
  std::vector<ParticipantLocators> discovered_participants() const;

 private:
  template <typename PubSubType>
  static eprosima::fastdds::dds::TopicDataType* make_type() {
    return new PubSubType();
  }

  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace hilbench::dds
