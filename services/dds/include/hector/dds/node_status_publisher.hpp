#pragma once
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "hector/dds/participant.hpp"
#include "node_status.h"

namespace eprosima::fastdds::dds {
class DataWriter;
}

namespace hector::dds {

/// Publishes this process's NodeStatus on hector/v1/node/status every period (heartbeat), and at
/// once on a state change. On destruction it publishes kNodeStopping and disposes the instance.
class NodeStatusPublisher {
 public:
  /// `load` is polled once per period (returns the busy fraction and per-point cost).
  struct Load {
    double load = 0.0;
    double per_point_cost_s = 0.0;
    std::uint64_t requests_served = 0;
    std::uint32_t queued_requests = 0;   // waiting in the work queue now
    std::uint32_t queue_capacity = 0;    // its bound (0: no work queue)
  };
  NodeStatusPublisher(Participant& participant, std::function<Load()> load,
                      std::chrono::milliseconds period = std::chrono::milliseconds(1000));
  ~NodeStatusPublisher();
  void SetState(v1::NodeState state);

 private:
  void PublishLocked();
  void Run();
  Participant& participant_;
  std::function<Load()> load_;
  std::chrono::milliseconds period_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  v1::NodeStatus status_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace hector::dds
