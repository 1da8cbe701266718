#include "hector/dds/discovery_graph.hpp"

namespace hector::dds {

std::string PeerParticipant::Property(const std::string& key) const {
  auto it = properties.find(key);
  return it == properties.end() ? std::string() : it->second;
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
  }
  changed_.notify_all();
}

std::vector<PeerParticipant> DiscoveryGraph::Peers() const {
  std::lock_guard lock(mutex_);
  std::vector<PeerParticipant> out;
  out.reserve(peers_.size());
  for (const auto& [k, p] : peers_) out.push_back(p);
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

}  // namespace hector::dds
