#include "hector/dds/replica_set.hpp"

#include <algorithm>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <set>

#include "hector/common/errors.hpp"
#include "hector/dds/profiles.hpp"
#include "node_statusPubSubTypes.h"
#include "hector/dds/type_support.hpp"

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;

ReplicaSet::ReplicaSet(Participant& participant, std::string role)
    : participant_(participant), role_(std::move(role)) {
  auto* topic = participant_.GetTopic(topics::kNodeStatus,
                                      MakeTypeSupport<v1::NodeStatusPubSubType>());
  reader_ = participant_.subscriber()->create_datareader_with_profile(topic, kStatusReaderProfile);
  if (reader_ == nullptr) {
    throw ConfigError({topics::kNodeStatus}, "datareader", kStatusReaderProfile, "must be created");
  }
}

ReplicaSet::~ReplicaSet() { participant_.subscriber()->delete_datareader(reader_); }

std::vector<std::string> ReplicaSet::Poll() {
  std::vector<std::string> names;
  for (auto& r : PollWithLoad()) names.push_back(std::move(r.instance));
  return names;
}

std::vector<ReplicaInfo> ReplicaSet::PollWithLoad() {
  const auto& self = participant_.options();
  v1::NodeStatus s;
  fdds::SampleInfo info;
  while (reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      if (s.role() != role_) continue;
      handles_[info.instance_handle] = s.instance_id();
      ready_[s.instance_id()] = s.state() == v1::kNodeReady &&
                                s.interface_hash() == self.interface_hash &&
                                s.namespace_name() == self.namespace_name &&
                                info.instance_state == fdds::ALIVE_INSTANCE_STATE;
      auto& l = load_[s.instance_id()];
      l.instance = s.instance_id();
      l.per_point_cost_s = s.per_point_cost_s();
      l.queued_requests = s.queued_requests();
      l.incarnation = s.host() + ":" + std::to_string(s.pid());
    } else {
      // Disposed or writer gone: find the instance's key and mark it not ready.
      auto h = handles_.find(info.instance_handle);
      if (h != handles_.end()) ready_[h->second] = false;
    }
  }
  std::set<std::string> present;
  for (const auto& p : participant_.graph().Peers()) {
    if (p.Property("hector.role") == role_) present.insert(p.Property("hector.instance"));
  }
  std::vector<ReplicaInfo> live;
  for (const auto& [id, ready] : ready_) {
    if (ready && present.count(id) != 0) live.push_back(load_[id]);
  }
  return live;
}

}  // namespace hector::dds
