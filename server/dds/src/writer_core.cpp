// DdsWriter's Fast DDS side: one DataWriter made from a data writer profile.
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "hilbench/dds/writer.hpp"
#include "participant_core.hpp"
#include "qos_text.hpp"

namespace hilbench::dds::detail {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

class WriterCore {
 public:
  WriterCore(std::shared_ptr<ParticipantCore> participant_in, fdds::DataWriter* writer_in,
             std::string topic_name_in)
      : participant(std::move(participant_in)),
        writer(writer_in),
        topic_name(std::move(topic_name_in)) {}
  ~WriterCore() { participant->publisher->delete_datawriter(writer); }
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  std::shared_ptr<ParticipantCore> participant;
  fdds::DataWriter* writer;
  std::string topic_name;
};

std::shared_ptr<WriterCore> make_writer_core(const std::shared_ptr<ParticipantCore>& participant,
                                             const std::string& topic_name,
                                             const std::string& qos_profile, MakeType make_type) {
  fdds::Topic* topic = participant->topic(topic_name, make_type);
  fdds::DataWriterQos qos;
  if (participant->publisher->get_datawriter_qos_from_profile(qos_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS data writer profile '" + qos_profile + "' for topic " +
                             topic_name + " is not defined " + participant->where());
  }
  qos.data_sharing().off();  // a 2.9.1 data-sharing reader can crash (reader_core.cpp)
  fdds::DataWriter* writer = participant->publisher->create_datawriter(topic, qos);
  if (writer == nullptr) {
    throw std::runtime_error("DDS data writer for topic " + topic_name + " with profile '" +
                             qos_profile + "' could not be created " + participant->where());
  }
  return std::make_shared<WriterCore>(participant, writer, topic_name);
}

bool write(WriterCore& core, const void* sample) {
  // Fast DDS 2.9: write() returns bool (true: accepted), not a ReturnCode_t.
  return core.writer->write(const_cast<void*>(sample));
}

std::size_t matched(const WriterCore& core) {
  fdds::PublicationMatchedStatus status;
  if (core.writer->get_publication_matched_status(status) != ReturnCode_t::RETCODE_OK) {
    return 0;
  }
  return static_cast<std::size_t>(status.current_count);
}

EndpointQos qos(const WriterCore& core) {
  const fdds::DataWriterQos& qos = core.writer->get_qos();
  return endpoint_qos(qos.reliability(), qos.durability(), qos.history(), qos.data_sharing());
}

const std::string& topic_name(const WriterCore& core) { return core.topic_name; }

}  // namespace hilbench::dds::detail
