#pragma once
// The one way hector makes a Fast DDS TypeSupport from a fastddsgen PubSubType.
//
// Why a wrapper: the generated PubSubType::deserialize catches only Fast CDR's
// NotEnoughMemoryException. Every other decoding failure — BadParamException for an encapsulation
// header that is not CDR (found by tests/fuzz/requests_fuzz.cpp: two bytes "\n\n" were enough) or a
// boolean byte other than 0/1 — escapes through DataReader::take_next_sample into the listener
// callback, where nothing catches it and the process terminates. CheckedPubSubType turns every Fast
// CDR exception into "not a valid sample" (false), which Fast DDS handles by dropping the sample.
//
// And getKey: the generated one serializes the key into one buffer and one MD5 state owned by the
// type object, which the participant shares between every writer and reader of the type; Fast DDS
// calls it from the writing thread and from the receiving thread alike. TSan (make sanitize,
// 2026-12-22) caught the orchestrator's heartbeat thread and its NodeStatus reader's receive thread
// writing the same key buffer, so an instance handle could be computed from another sample's key.
// CheckedPubSubType computes one key at a time.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstring>
#include <mutex>

namespace hector::dds {

template <class PubSub>
class CheckedPubSubType final : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSub::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;  // a malformed sample, never a dead service
    }
  }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    std::lock_guard lock(key_mutex_);
    return PubSub::getKey(data, handle, force_md5);
  }

 private:
  std::mutex key_mutex_;
};

/// The TypeSupport of every hector topic (readers and writers alike, so the type is registered once).
template <class PubSub>
eprosima::fastdds::dds::TypeSupport MakeTypeSupport() {
  return eprosima::fastdds::dds::TypeSupport(new CheckedPubSubType<PubSub>());
}

/// Decodes `size` bytes of a serialized payload (CDR encapsulation first) into `sample` exactly as
/// a DataReader of MakeTypeSupport<PubSub>() does; false when the bytes are not such a sample. For
/// the fuzz targets and tests: no participant needed.
template <class PubSub, class T>
bool DecodeSample(const void* bytes, std::size_t size, T* sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, bytes, size);
  payload.length = static_cast<std::uint32_t>(size);
  CheckedPubSubType<PubSub> type;
  return type.deserialize(&payload, sample);
}

}  // namespace hector::dds
