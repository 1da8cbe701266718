#pragma once
// A typed DataWriter on one topic with one of the embedded QoS profiles (monitor topics such as
// hector/v1/mission/progress and /segment). Every write() return code is checked and counted.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <string>

#include "hector/common/errors.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/type_support.hpp"

namespace hector::dds {

template <class T, class PubSub>
class TopicWriter {
 public:
  TopicWriter(Participant& participant, const std::string& topic, const char* profile)
      : participant_(participant) {
    namespace fdds = eprosima::fastdds::dds;
    auto* t = participant_.GetTopic(topic, MakeTypeSupport<PubSub>());
    writer_ = participant_.publisher()->create_datawriter_with_profile(t, profile);
    if (writer_ == nullptr) throw ConfigError({topic}, "datawriter", profile, "must be created");
  }
  ~TopicWriter() { participant_.publisher()->delete_datawriter(writer_); }
  TopicWriter(const TopicWriter&) = delete;
  TopicWriter& operator=(const TopicWriter&) = delete;

  /// Writes one sample; false (and counted) when Fast DDS refused it.
  bool Write(const T& sample) {
    const bool ok = writer_->write(const_cast<T*>(&sample));
    if (!ok) ++failures_;
    return ok;
  }
  std::uint64_t failures() const { return failures_.load(); }
  /// Unregisters the instance of a keyed sample (readers drop it; TRANSIENT_LOCAL stops replaying it).
  bool Unregister(const T& sample) {
    return writer_->unregister_instance(const_cast<T*>(&sample), eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) ==
           ReturnCode_t::RETCODE_OK;
  }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> failures_{0};
};

}  // namespace hector::dds
