#include "hector/dds/discovery_graph.hpp"

#include <algorithm>
#include <tuple>

namespace hector::dds {

std::string PeerParticipant::Property(const std::string& key) const {
  auto it = properties.find(key);
  return it == properties.end() ? std::string() : it->second;
}

bool DiscoveredEndpoint::InPartition(const std::string& name) const {
  if (partitions.empty()) return name.empty();
  return std::find(partitions.begin(), partitions.end(), name) != partitions.end();
}

void DiscoveryGraph::OnDiscovered(PeerParticipant peer) {
  {
    std::lock_guard lock(mutex_);
    auto key = peer.guid_prefix;
    peers_[key] = std::move(peer);
    ++generation_;
  }
  changed_.notify_all();
}

void DiscoveryGraph::OnLeft(const std::string& guid_prefix) {
  {
    std::lock_guard lock(mutex_);
    peers_.erase(guid_prefix);
    ++generation_;
    // Fast DDS reports REMOVED_WRITER/READER for a dropped participant's endpoints; remove them
    // here too so a lost callback cannot leave ghosts.
    bool removed = false;
    for (auto it = endpoints_.begin(); it != endpoints_.end();) {
      if (it->second.guid_prefix == guid_prefix) {
        it = endpoints_.erase(it);
        removed = true;
      } else {
        ++it;
      }
    }
    if (removed) ++endpoint_generation_;
  }
  changed_.notify_all();
}

void DiscoveryGraph::OnEndpointDiscovered(DiscoveredEndpoint endpoint) {
  {
    std::lock_guard lock(mutex_);
    auto key = endpoint.guid;
    endpoints_[key] = std::move(endpoint);
    ++endpoint_generation_;
  }
  changed_.notify_all();
}

void DiscoveryGraph::OnEndpointLeft(const std::string& guid) {
  {
    std::lock_guard lock(mutex_);
    endpoints_.erase(guid);
    ++endpoint_generation_;
  }
  changed_.notify_all();
}

void DiscoveryGraph::SetSelf(std::string guid_prefix) {
  std::lock_guard lock(mutex_);
  self_prefix_ = std::move(guid_prefix);
}

std::vector<PeerParticipant> DiscoveryGraph::Peers() const {
  std::lock_guard lock(mutex_);
  std::vector<PeerParticipant> out;
  out.reserve(peers_.size());
  for (const auto& [k, p] : peers_) out.push_back(p);
  return out;
}

std::optional<PeerParticipant> DiscoveryGraph::Peer(const std::string& guid_prefix) const {
  std::lock_guard lock(mutex_);
  auto it = peers_.find(guid_prefix);
  if (it == peers_.end()) return std::nullopt;
  return it->second;
}

std::vector<DiscoveredEndpoint> DiscoveryGraph::Endpoints(bool include_self) const {
  std::vector<DiscoveredEndpoint> out;
  {
    std::lock_guard lock(mutex_);
    out.reserve(endpoints_.size());
    for (const auto& [k, e] : endpoints_) {
      if (!include_self && !self_prefix_.empty() && e.guid_prefix == self_prefix_) continue;
      out.push_back(e);
    }
  }
  std::sort(out.begin(), out.end(), [](const DiscoveredEndpoint& a, const DiscoveredEndpoint& b) {
    return std::tie(a.topic_name, a.guid) < std::tie(b.topic_name, b.guid);
  });
  return out;
}

std::uint64_t DiscoveryGraph::Generation() const {
  std::lock_guard lock(mutex_);
  return generation_;
}

bool DiscoveryGraph::WaitForChange(std::uint64_t seen,
                                   std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_until(lock, deadline, [&] { return generation_ != seen; });
}

std::uint64_t DiscoveryGraph::EndpointGeneration() const {
  std::lock_guard lock(mutex_);
  return endpoint_generation_;
}

bool DiscoveryGraph::WaitForEndpointChange(std::uint64_t seen,
                                           std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_until(lock, deadline, [&] { return endpoint_generation_ != seen; });
}

}  // namespace hector::dds
