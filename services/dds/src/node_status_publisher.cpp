#include "hector/dds/node_status_publisher.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "hector/common/build_info.hpp"
#include "hector/common/errors.hpp"
#include "hector/common/identity.hpp"
#include "hector/dds/profiles.hpp"
#include "node_statusPubSubTypes.h"
#include "hector/dds/type_support.hpp"

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;

NodeStatusPublisher::NodeStatusPublisher(Participant& participant, std::function<Load()> load,
                                         std::chrono::milliseconds period)
    : participant_(participant), load_(std::move(load)), period_(period) {
  auto* topic = participant_.GetTopic(topics::kNodeStatus,
                                      MakeTypeSupport<v1::NodeStatusPubSubType>());
  writer_ = participant_.publisher()->create_datawriter_with_profile(topic, kStatusWriterProfile);
  if (writer_ == nullptr) {
    throw ConfigError({topics::kNodeStatus}, "datawriter", kStatusWriterProfile,
                      "Fast DDS must create the node status writer");
  }
  const auto& o = participant_.options();
  status_.instance_id(o.instance_id);
  status_.role(o.role);
  status_.host(HostName());
  status_.pid(static_cast<int32_t>(getpid()));
  status_.version(std::string(Version()));
  status_.interface_hash(o.interface_hash);
  status_.namespace_name(o.namespace_name);
  status_.state(v1::kNodeStarting);
  {
    std::lock_guard lock(mutex_);
    PublishLocked();
  }
  thread_ = std::thread([this] { Run(); });
}

NodeStatusPublisher::~NodeStatusPublisher() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    status_.state(v1::kNodeStopping);
    PublishLocked();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 300000000));
  if (writer_->dispose(&status_, fdds::HANDLE_NIL) != ReturnCode_t::RETCODE_OK) {
    spdlog::warn("node status dispose failed");
  }
  writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 300000000));
  participant_.publisher()->delete_datawriter(writer_);
}

void NodeStatusPublisher::SetState(v1::NodeState state) {
  std::lock_guard lock(mutex_);
  status_.state(state);
  PublishLocked();
}

void NodeStatusPublisher::PublishLocked() {
  status_.heartbeat_seq(status_.heartbeat_seq() + 1);
  status_.heartbeat_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count());
  if (!writer_->write(&status_)) {
    spdlog::warn("node status write failed (seq {})", status_.heartbeat_seq());
  }
}

void NodeStatusPublisher::Run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    if (cv_.wait_for(lock, period_, [&] { return stop_; })) break;
    if (load_) {
      auto l = load_();
      status_.load(l.load);
      status_.per_point_cost_s(l.per_point_cost_s);
      status_.queued_requests(l.queued_requests);
      status_.queue_capacity(l.queue_capacity);
      status_.requests_served(l.requests_served);
    }
    PublishLocked();
  }
}

}  // namespace hector::dds
