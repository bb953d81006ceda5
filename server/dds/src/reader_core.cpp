// DdsReader's Fast DDS side: one DataReader made from a data reader profile, with a listener
// for on_data_available when the DdsReader has a callback.
//
// The listener may run before create_datareader() has returned (a transient-local writer's
// history can arrive at once), so the DataReader pointer is atomic and the listener sets it from
// its argument if it comes first.
#include <atomic>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "hilbench/dds/reader.hpp"
#include "participant_core.hpp"
#include "qos_text.hpp"

namespace hilbench::dds::detail {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

class ReaderCore {
 public:
  ReaderCore(std::shared_ptr<ParticipantCore> participant_in, std::string topic_name_in,
             ReaderCallback on_data_in)
      : participant(std::move(participant_in)),
        topic_name(std::move(topic_name_in)),
        on_data(std::move(on_data_in)),
        listener(*this) {}
  ~ReaderCore() {
    closing.store(true);
    if (fdds::DataReader* made = reader.load(); made != nullptr) {
      made->set_listener(nullptr);
      participant->subscriber->delete_datareader(made);
    }
  }
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  class Listener : public fdds::DataReaderListener {
   public:
    explicit Listener(ReaderCore& core) : core_(core) {}
    void on_data_available(fdds::DataReader* reader) override {
      fdds::DataReader* expected = nullptr;
      core_.reader.compare_exchange_strong(expected, reader);
      if (!core_.closing.load() && core_.on_data) {
        core_.on_data(core_);
      }
    }

   private:
    ReaderCore& core_;
  };

  std::shared_ptr<ParticipantCore> participant;
  std::string topic_name;
  ReaderCallback on_data;
  Listener listener;
  std::atomic<fdds::DataReader*> reader{nullptr};
  std::atomic<bool> closing{false};
};

std::shared_ptr<ReaderCore> make_reader_core(const std::shared_ptr<ParticipantCore>& participant,
                                             const std::string& topic_name,
                                             const std::string& qos_profile, MakeType make_type,
                                             ReaderCallback on_data) {
  fdds::Topic* topic = participant->topic(topic_name, make_type);
  fdds::DataReaderQos qos;
  if (participant->subscriber->get_datareader_qos_from_profile(qos_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS data reader profile '" + qos_profile + "' for topic " +
                             topic_name + " is not defined " + participant->where());
  }
  // No data sharing, whatever a profile file says: Fast DDS 2.9.1 turns it on by default for
  // bounded types (all of ours), independently of the transports, and its reader can then read
  // past its shared history and crash. DataSharingPayloadPool::advance publishes the writer's
  // position in shared memory with two stores, so a lapped reader may see the slot index equal
  // to the history size and dereference what lies after the history (SIGSEGV in the data-sharing
  // listener thread, ReaderPool::get_next_unread_payload; the runner died so 150 s into a long
  // lockstep run, whose telemetry bursts lap the 4-deep telemetry readers all the time). Samples
  // go over the profile's transports (UDP on 127.0.0.1) instead.
  qos.data_sharing().off();
  auto core = std::make_shared<ReaderCore>(participant, topic_name, std::move(on_data));
  const bool with_callback = static_cast<bool>(core->on_data);
  fdds::DataReader* reader = participant->subscriber->create_datareader(
      topic, qos, with_callback ? &core->listener : nullptr,
      with_callback ? fdds::StatusMask::data_available() : fdds::StatusMask::none());
  if (reader == nullptr) {
    throw std::runtime_error("DDS data reader for topic " + topic_name + " with profile '" +
                             qos_profile + "' could not be created " + participant->where());
  }
  core->reader.store(reader);
  return core;
}

bool take(ReaderCore& core, void* sample) {
  fdds::DataReader* reader = core.reader.load();
  if (reader == nullptr) {
    return false;
  }
  fdds::SampleInfo info;
  while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      return true;
    }
  }
  return false;
}

std::size_t matched(const ReaderCore& core) {
  fdds::DataReader* reader = core.reader.load();
  fdds::SubscriptionMatchedStatus status;
  if (reader == nullptr ||
      reader->get_subscription_matched_status(status) != ReturnCode_t::RETCODE_OK) {
    return 0;
  }
  return static_cast<std::size_t>(status.current_count);
}

EndpointQos qos(const ReaderCore& core) {
  fdds::DataReader* reader = core.reader.load();
  if (reader == nullptr) {
    return {};
  }
  const fdds::DataReaderQos& qos = reader->get_qos();
  return endpoint_qos(qos.reliability(), qos.durability(), qos.history(), qos.data_sharing());
}

const std::string& topic_name(const ReaderCore& core) { return core.topic_name; }

}  // namespace hilbench::dds::detail
