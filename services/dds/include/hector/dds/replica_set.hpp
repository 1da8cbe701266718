#pragma once
#include <fastdds/rtps/common/InstanceHandle.h>
#include <map>
#include <string>
#include <vector>

#include "hector/dds/participant.hpp"

namespace eprosima::fastdds::dds {
class DataReader;
}

namespace hector::dds {

/// The live replicas of one role in this participant's namespace: instances whose NodeStatus is
/// `ready` with this build's interface hash and whose participant is still in discovery. A
/// SIGKILLed replica leaves when its participant lease (3 s) expires; a stopping one at once.
class ReplicaSet {
 public:
  ReplicaSet(Participant& participant, std::string role);
  ~ReplicaSet();
  ReplicaSet(const ReplicaSet&) = delete;
  ReplicaSet& operator=(const ReplicaSet&) = delete;

  /// Takes new status samples and returns the live replicas, sorted by instance id.
  std::vector<std::string> Poll();
  const std::string& role() const { return role_; }

 private:
  Participant& participant_;
  std::string role_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::map<std::string, bool> ready_;   // instance → last status ready (and compatible)
  struct HandleLess {
    bool operator()(const eprosima::fastrtps::rtps::InstanceHandle_t& a,
                    const eprosima::fastrtps::rtps::InstanceHandle_t& b) const {
      return a.value < b.value;
    }
  };
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::string, HandleLess> handles_;
};

}  // namespace hector::dds
