#pragma once
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace hector::dds {

/// A participant seen through discovery, with the hector properties it announced.
struct PeerParticipant {
  std::string guid_prefix;
  std::string name;             // participant name = instance id
  std::map<std::string, std::string> properties;  // hector.role, hector.instance, ...
  std::chrono::steady_clock::time_point discovered_at;
  std::string Property(const std::string& key) const;
  bool IsHector() const { return properties.count("hector.role") != 0; }
};

/// The set of live participants in the domain, maintained from participant-listener callbacks
/// (a peer leaves on REMOVED or DROPPED, i.e. within the lease after it dies).
class DiscoveryGraph {
 public:
  void OnDiscovered(PeerParticipant peer);
  void OnLeft(const std::string& guid_prefix);

  std::vector<PeerParticipant> Peers() const;
  /// Monotonic counter bumped on every change (to detect quiet periods).
  std::uint64_t Generation() const;
  /// Waits until the generation differs from `seen` or the deadline passes.
  bool WaitForChange(std::uint64_t seen, std::chrono::steady_clock::time_point deadline) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, PeerParticipant> peers_;
  std::uint64_t generation_ = 0;
};

}  // namespace hector::dds
