#pragma once
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace hector::dds {

/// A participant seen through discovery, with the hector properties it announced.
struct PeerParticipant {
  std::string guid_prefix;
  std::string name;                               // participant name = instance id
  std::map<std::string, std::string> properties;  // hector.role, hector.instance, ...
  std::chrono::steady_clock::time_point discovered_at;
  std::string Property(const std::string& key) const;
  bool IsHector() const { return properties.count("hector.role") != 0; }
};

/// A data writer or reader seen through endpoint discovery (EDP), with the QoS that discovery
/// carries. History kind and depth are local to an endpoint: RTPS discovery does not send them,
/// so they are not here.
struct DiscoveredEndpoint {
  enum class Kind { kWriter, kReader };
  Kind kind = Kind::kWriter;
  std::string guid;         // full endpoint GUID
  std::string guid_prefix;  // its participant's GUID prefix (PeerParticipant::guid_prefix)
  std::string topic_name;
  std::string type_name;
  std::vector<std::string> partitions;       // publisher/subscriber partitions; empty = default ""
  std::string reliability;                   // RELIABLE | BEST_EFFORT
  std::string durability;                    // VOLATILE | TRANSIENT_LOCAL | TRANSIENT | PERSISTENT
  std::string liveliness;                    // AUTOMATIC | MANUAL_BY_PARTICIPANT | MANUAL_BY_TOPIC
  std::optional<double> liveliness_lease_s;  // empty = infinite
  bool keyed = false;                        // WITH_KEY topic kind
  std::chrono::steady_clock::time_point discovered_at;

  bool IsWriter() const { return kind == Kind::kWriter; }
  /// True when one of the partitions equals `name` (an empty list is the default partition "").
  bool InPartition(const std::string& name) const;
};

/// The set of live participants in the domain, maintained from participant-listener callbacks
/// (a peer leaves on REMOVED or DROPPED, i.e. within the lease after it dies), and the writers and
/// readers they announced (removed on REMOVED_WRITER/READER or with their participant).
class DiscoveryGraph {
 public:
  void OnDiscovered(PeerParticipant peer);
  void OnLeft(const std::string& guid_prefix);
  void OnEndpointDiscovered(DiscoveredEndpoint endpoint);
  void OnEndpointLeft(const std::string& guid);
  /// GUID prefix of the local participant (its own endpoints are excluded by default).
  void SetSelf(std::string guid_prefix);

  std::vector<PeerParticipant> Peers() const;
  /// The participant with this GUID prefix, if it is live.
  std::optional<PeerParticipant> Peer(const std::string& guid_prefix) const;
  /// Discovered endpoints, sorted by topic then GUID; the local participant's only if asked.
  std::vector<DiscoveredEndpoint> Endpoints(bool include_self = false) const;
  /// Monotonic counter bumped on every participant change (to detect quiet periods).
  std::uint64_t Generation() const;
  /// Waits until the generation differs from `seen` or the deadline passes.
  bool WaitForChange(std::uint64_t seen, std::chrono::steady_clock::time_point deadline) const;
  /// Like Generation()/WaitForChange() for endpoint changes (kept apart so that `node list`
  /// settles on participants alone, as before).
  std::uint64_t EndpointGeneration() const;
  bool WaitForEndpointChange(std::uint64_t seen,
                             std::chrono::steady_clock::time_point deadline) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, PeerParticipant> peers_;
  std::map<std::string, DiscoveredEndpoint> endpoints_;  // by endpoint GUID
  std::string self_prefix_;
  std::uint64_t generation_ = 0;
  std::uint64_t endpoint_generation_ = 0;
};

}  // namespace hector::dds
