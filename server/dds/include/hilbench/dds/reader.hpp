#pragma once
// DdsReader<T>: one DDS data reader of sample type T on one topic, made by
// DdsParticipant::make_reader (participant.hpp).
//
// Two ways to get samples, chosen when the reader is made:
// - poll: take(out) moves the oldest unread sample into out and returns true, or returns false at
//   once when there is none (never blocks);
// - callback: on_sample(sample) runs on a Fast DDS receive thread for every sample as it arrives,
//   and take() then finds nothing (the callback took it). The callback must not block for long
//   (it holds up that thread's reception), and must not destroy its own reader. Destroying the
//   reader waits for a callback in progress, so it must not happen while holding a lock that the
//   callback takes. Calls of one reader's callback never overlap (the reader serializes
//   them, whichever Fast DDS thread delivers), so a callback needs no lock for state only it
//   touches.
// Samples that only announce a disposed or unregistered instance carry no data and are skipped.
// The reader owns its Fast DDS DataReader and keeps its participant alive, like DdsWriter.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "hilbench/dds/endpoint_qos.hpp"

namespace hilbench::dds {

class DdsParticipant;

namespace detail {
class ReaderCore;
bool take(ReaderCore& core, void* sample);
std::size_t matched(const ReaderCore& core);
EndpointQos qos(const ReaderCore& core);
const std::string& topic_name(const ReaderCore& core);
}  // namespace detail

template <typename T>
class DdsReader {
 public:
  using Sample = T;
  using OnSample = std::function<void(const T&)>;

  DdsReader() = default;  ///< empty: take() returns false, matched() 0
  DdsReader(DdsReader&&) noexcept = default;
  DdsReader& operator=(DdsReader&&) noexcept = default;
  DdsReader(const DdsReader&) = delete;
  DdsReader& operator=(const DdsReader&) = delete;
  ~DdsReader() = default;

  explicit operator bool() const { return core_ != nullptr; }

  bool take(T& out) { return core_ != nullptr && detail::take(*core_, &out); }

  /// Writers currently matched (discovered, compatible QoS).
  std::size_t matched() const { return core_ != nullptr ? detail::matched(*core_) : 0; }

  /// The QoS the reader got from its profile.
  EndpointQos qos() const { return core_ != nullptr ? detail::qos(*core_) : EndpointQos{}; }

  /// The topic's name ("" for an empty object).
  const std::string& topic_name() const {
    static const std::string kNone;
    return core_ != nullptr ? detail::topic_name(*core_) : kNone;
  }

 private:
  friend class DdsParticipant;
  explicit DdsReader(std::shared_ptr<detail::ReaderCore> core) : core_(std::move(core)) {}

  std::shared_ptr<detail::ReaderCore> core_;
};

}  // namespace hilbench::dds
