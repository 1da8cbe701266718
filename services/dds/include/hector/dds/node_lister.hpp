#pragma once
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hector/dds/participant.hpp"

namespace hector::dds {

/// One hector process as `hector node list` reports it.
struct NodeEntry {
  std::string instance_id;
  std::string guid_prefix;    // of its participant; empty when it has left discovery
  std::string role;
  std::string host;
  long pid = 0;
  std::string state;          // starting | ready | busy | stopping | unknown
  std::string interface_hash;
  std::string version;
  std::string namespace_name;
  bool compatible = true;     // interface hash equals ours
  bool stale = false;         // no fresh heartbeat (or its writer is gone)
  bool has_status = false;    // a NodeStatus sample was received
  double heartbeat_age_s = -1.0;  // since this process received its last status (local clock)
  double load = 0.0;
  double per_point_cost_s = 0.0;
  std::uint64_t requests_served = 0;
  std::uint32_t queued_requests = 0;   // waiting in its work queue (NodeStatus)
  std::uint32_t queue_capacity = 0;    // the bound beyond which it answers kBusy
  long long started_at_ms = 0;  // the process's start by its host's clock (0 = not announced)
  std::uint64_t heartbeat_seq = 0;  // publications of its NodeStatus so far (1 s period)
};

/// A live node heartbeats every second (NodeStatusPublisher): a listing that waited this long and saw
/// no new heartbeat of a node calls it stale.
inline constexpr std::chrono::milliseconds kHeartbeatProof{1500};

struct NodeListOptions {
  std::chrono::milliseconds timeout{2000};         // upper bound on the wait
  std::chrono::milliseconds settle{400};           // quiet period that ends the wait early
  std::chrono::milliseconds min_wait{500};
  std::chrono::milliseconds stale_after{3000};     // heartbeat age that marks a node stale
  bool all_namespaces = false;
};

/// Discovers the hector processes in the participant's domain (and namespace) from participant
/// discovery and hector/v1/node/status, waiting until the picture is stable or the timeout ends.
std::vector<NodeEntry> ListNodes(Participant& participant, const NodeListOptions& options);

nlohmann::json ToJson(const NodeEntry& entry);

}  // namespace hector::dds
