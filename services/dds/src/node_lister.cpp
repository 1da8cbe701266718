#include "hector/dds/node_lister.hpp"

#include <algorithm>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <map>
#include <thread>

#include "hector/common/errors.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/security.hpp"
#include "node_statusPubSubTypes.h"
#include "hector/dds/type_support.hpp"

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {
std::string StateName(v1::NodeState s) {
  switch (s) {
    case v1::kNodeStarting: return "starting";
    case v1::kNodeReady: return "ready";
    case v1::kNodeBusy: return "busy";
    case v1::kNodeStopping: return "stopping";
  }
  return "unknown";
}

struct StatusSample {
  v1::NodeStatus status;
  bool alive = true;
  /// When this process received it (steady clock): staleness never compares the remote host's
  /// wall clock with ours (issue 16: 3 s of clock skew marked live nodes stale). A status reaches
  /// a new reader only from a live writer (TRANSIENT_LOCAL replays come from the writer itself).
  std::chrono::steady_clock::time_point received;
  /// A newer heartbeat (higher seq) arrived during this listing: the node is beating now. The
  /// first sample may be a replay of the writer's last one, however old.
  bool advanced = false;
  /// When the first sample of this node arrived in this listing: a heartbeat can only be expected
  /// to advance kHeartbeatProof after it (behind a discovery server the first sample can arrive
  /// a second or more into the listing; measured from the listing's start, live nodes were
  /// called stale).
  std::chrono::steady_clock::time_point first_received;
};

void Drain(fdds::DataReader* reader, std::map<std::string, StatusSample>& out) {
  v1::NodeStatus sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      const auto now = std::chrono::steady_clock::now();
      const bool alive = info.instance_state == fdds::ALIVE_INSTANCE_STATE;
      auto it = out.find(sample.instance_id());
      if (it == out.end()) {
        out[sample.instance_id()] = {sample, alive, now, false, now};
      } else {
        auto& s = it->second;
        if (sample.heartbeat_seq() != s.status.heartbeat_seq()) {
          s.advanced = true;
          s.received = now;
        }
        s.status = sample;
        s.alive = alive;
      }
    } else {
      // Dispose or no-writers notification: mark every sample of that instance not alive.
      for (auto& [id, s] : out) {
        (void)id;
        if (info.instance_handle.isDefined() && reader->lookup_instance(&s.status) == info.instance_handle) {
          s.alive = false;
        }
      }
    }
  }
}
}  // namespace

std::vector<NodeEntry> ListNodes(Participant& participant, const NodeListOptions& options) {
  auto* topic = participant.GetTopic(topics::kNodeStatus,
                                     MakeTypeSupport<v1::NodeStatusPubSubType>());
  auto* reader =
      participant.subscriber()->create_datareader_with_profile(topic, kStatusReaderProfile);
  if (reader == nullptr) {
    throw ConfigError({topics::kNodeStatus}, "datareader", kStatusReaderProfile, "must be created");
  }
  const auto& self = participant.options();
  auto in_scope = [&](const PeerParticipant& p) {
    return p.IsHector() && p.Property("hector.role") != "cli" &&
           (options.all_namespaces || p.Property("hector.namespace") == self.namespace_name);
  };

  const auto min_wait = self.identity.empty() ? options.min_wait : std::max(options.min_wait, kSecureMinWait);
  std::map<std::string, StatusSample> statuses;
  auto start = std::chrono::steady_clock::now();
  auto deadline = start + options.timeout;
  auto last_change = start;
  std::uint64_t gen = participant.graph().Generation();
  std::size_t last_status_count = 0;
  for (;;) {
    auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    participant.graph().WaitForChange(gen, std::min(deadline, now + std::chrono::milliseconds(50)));
    Drain(reader, statuses);
    now = std::chrono::steady_clock::now();
    auto g = participant.graph().Generation();
    if (g != gen || statuses.size() != last_status_count) {
      gen = g;
      last_status_count = statuses.size();
      last_change = now;
    }
    // Stable when every compatible hector peer in scope has sent its status, and nothing changed
    // for the settle period.
    // An empty picture is never "complete": discovery outliers reach 1.6 s (fastdds-notes), so
    // with nothing found the wait runs to the timeout.
    bool any = false;
    bool complete = true;
    for (const auto& p : participant.graph().Peers()) {
      if (!in_scope(p)) continue;
      any = true;
      if (p.Property("hector.interface_hash") != self.interface_hash) continue;
      auto it = statuses.find(p.Property("hector.instance"));
      // Complete once every node's heartbeat advanced (it beats now), or kHeartbeatProof passed
      // since its first sample here.
      if (it == statuses.end() ||
          (!it->second.advanced && now - it->second.first_received < kHeartbeatProof)) {
        complete = false;
      }
    }
    complete = complete && any;
    if (now - start >= min_wait && complete && now - last_change >= options.settle) break;
  }
  Drain(reader, statuses);
  participant.subscriber()->delete_datareader(reader);

  const auto now = std::chrono::steady_clock::now();
  auto proof_waited = [&](const StatusSample& s) { return now - s.first_received >= kHeartbeatProof; };
  auto age_s = [&](const StatusSample& s) { return std::chrono::duration<double>(now - s.received).count(); };
  std::vector<NodeEntry> nodes;
  std::map<std::string, bool> seen;
  for (const auto& p : participant.graph().Peers()) {
    if (!in_scope(p)) continue;
    NodeEntry e;
    e.instance_id = p.Property("hector.instance");
    e.guid_prefix = p.guid_prefix;
    e.role = p.Property("hector.role");
    e.host = p.Property("hector.host");
    e.pid = std::strtol(p.Property("hector.pid").c_str(), nullptr, 10);
    e.started_at_ms = std::strtoll(p.Property("hector.started_at_ms").c_str(), nullptr, 10);
    e.interface_hash = p.Property("hector.interface_hash");
    e.version = p.Property("hector.version");
    e.namespace_name = p.Property("hector.namespace");
    e.compatible = e.interface_hash == self.interface_hash;
    e.state = e.compatible ? "unknown" : "incompatible";
    if (auto it = statuses.find(e.instance_id); e.compatible && it != statuses.end()) {
      const auto& s = it->second.status;
      e.has_status = true;
      e.state = StateName(s.state());
      e.heartbeat_age_s = age_s(it->second);
      e.load = s.load();
      e.per_point_cost_s = s.per_point_cost_s();
      e.requests_served = s.requests_served();
      e.queued_requests = s.queued_requests();
      e.queue_capacity = s.queue_capacity();
      e.heartbeat_seq = s.heartbeat_seq();
      // Judged by this process's clock only (never the remote host's wall clock): stale when its
      // writer is gone, when its last heartbeat seen here is older than stale_after, or when no
      // new heartbeat arrived within kHeartbeatProof (a node that stopped beating but whose
      // participant is still in discovery; its first sample here was a replay).
      e.stale = !it->second.alive ||
                e.heartbeat_age_s * 1000.0 > static_cast<double>(options.stale_after.count()) ||
                (!it->second.advanced && proof_waited(it->second));
    } else if (e.compatible) {
      e.stale = true;  // discovered but never sent a status within the wait
    }
    seen[e.instance_id] = true;
    nodes.push_back(std::move(e));
  }
  // A status whose participant has left discovery: the process is gone or unreachable.
  for (const auto& [id, s] : statuses) {
    if (seen.count(id) != 0) continue;
    if (!options.all_namespaces && s.status.namespace_name() != self.namespace_name) continue;
    NodeEntry e;
    e.instance_id = id;
    e.role = s.status.role();
    e.host = s.status.host();
    e.pid = s.status.pid();
    e.interface_hash = s.status.interface_hash();
    e.version = s.status.version();
    e.namespace_name = s.status.namespace_name();
    e.compatible = e.interface_hash == self.interface_hash;
    e.has_status = true;
    e.state = StateName(s.status.state());
    e.heartbeat_age_s = age_s(s);
    e.heartbeat_seq = s.status.heartbeat_seq();
    e.stale = true;
    nodes.push_back(std::move(e));
  }
  std::sort(nodes.begin(), nodes.end(), [](const NodeEntry& a, const NodeEntry& b) {
    return std::tie(a.role, a.instance_id) < std::tie(b.role, b.instance_id);
  });
  return nodes;
}

nlohmann::json ToJson(const NodeEntry& e) {
  return {{"instance_id", e.instance_id},   {"role", e.role},
          {"host", e.host},                 {"pid", e.pid},
          {"state", e.state},               {"interface_hash", e.interface_hash},
          {"version", e.version},           {"namespace", e.namespace_name},
          {"compatible", e.compatible},     {"stale", e.stale},
          {"heartbeat_age_s", e.heartbeat_age_s}, {"load", e.load},
          {"per_point_cost_s", e.per_point_cost_s}, {"requests_served", e.requests_served},
          {"queued_requests", e.queued_requests}, {"queue_capacity", e.queue_capacity},
          {"heartbeat_seq", e.heartbeat_seq}};
}

}  // namespace hector::dds
