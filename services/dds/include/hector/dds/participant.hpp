#pragma once
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hector/dds/discovery_graph.hpp"

namespace hector::dds {

/// What identifies a hector process on the bus.
struct ParticipantOptions {
  int domain_id = 42;
  std::string namespace_name = "default";   // DDS partition
  std::string profile;                      // Fast DDS XML file; empty = localhost profile
  std::string role;                         // trim | engine | emissions | orchestrator | cli
  std::string instance_id;
  std::string interface_hash;               // empty = this build's InterfaceHash()
  /// A monitor (topic / node commands): uses the profile's hector_participant_monitor when the
  /// loaded profile defines one (discovery server: SUPER_CLIENT), else hector_participant.
  bool monitor = false;
  /// `[ID@]HOST[:PORT]` (comma-separated for several): overrides the profile's discovery with a
  /// Fast DDS discovery server — CLIENT, or SUPER_CLIENT for a monitor — so one profile file
  /// serves every deployment and `hector launch` points everyone at the server it starts.
  std::string discovery_server;
  /// DDS Security (issue 16 item 4): <security dir>/<role> made by `hector security init`. A secure
  /// profile requires it and any other profile refuses it (ApplyIdentity, security.hpp).
  std::string identity;
  /// Throws ConfigError on a domain outside 0..232 or an empty role/instance/namespace.
  void Validate() const;
};

/// One discovery server of ParticipantOptions::discovery_server.
struct DiscoveryServerAddress {
  int id = 0;                 // fast-discovery-server -i (0..255): the server's GUID prefix
  std::string host;           // IPv4 address (a name is resolved once)
  int port = 11811;
  std::string guid_prefix() const;   // 44.53.<id>.5f.45.50.52.4f.53.49.4d.41
};
/// Parses `[ID@]HOST[:PORT][,…]`; throws ConfigError naming the field, the value and the rule.
std::vector<DiscoveryServerAddress> ParseDiscoveryServers(const std::string& text);

/// One DomainParticipant per process (RAII), created from the built-in QoS plus the user profile,
/// with the hector identity in its name and properties, one publisher and one subscriber in the
/// namespace partition, and a discovery graph fed by the participant listener.
class Participant {
 public:
  explicit Participant(ParticipantOptions options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const ParticipantOptions& options() const { return options_; }
  const DiscoveryGraph& graph() const { return *graph_; }

  /// Registers the type (once) and returns the topic (created once per name).
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name,
                                          eprosima::fastdds::dds::TypeSupport type);

 private:
  class Listener;
  ParticipantOptions options_;
  std::unique_ptr<DiscoveryGraph> graph_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

/// Topic names (v1).
namespace topics {
inline constexpr const char* kNodeStatus = "hector/v1/node/status";
inline constexpr const char* kTrimRequest = "hector/v1/trim/request";
inline constexpr const char* kTrimReply = "hector/v1/trim/reply";
inline constexpr const char* kEngineRequest = "hector/v1/engine/request";
inline constexpr const char* kEngineReply = "hector/v1/engine/reply";
inline constexpr const char* kEngineRatingRequest = "hector/v1/engine/rating/request";
inline constexpr const char* kEngineRatingReply = "hector/v1/engine/rating/reply";
inline constexpr const char* kEmissionsRequest = "hector/v1/emissions/request";
inline constexpr const char* kEmissionsReply = "hector/v1/emissions/reply";
inline constexpr const char* kEquilibriumRequest = "hector/v1/equilibrium/request";
inline constexpr const char* kEquilibriumReply = "hector/v1/equilibrium/reply";
inline constexpr const char* kModelRequest = "hector/v1/model/request";
inline constexpr const char* kModelReply = "hector/v1/model/reply";
// v2 (issue 15): the durable job protocol of hector-orchestrator.
inline constexpr const char* kJobCommand = "hector/v2/job/command";
inline constexpr const char* kJobCommandReply = "hector/v2/job/command_reply";
inline constexpr const char* kJobProgress = "hector/v2/job/progress";
inline constexpr const char* kJobPoint = "hector/v2/job/point";
inline constexpr const char* kMissionProgress = "hector/v1/mission/progress";
inline constexpr const char* kMissionSegment = "hector/v1/mission/segment";
}  // namespace topics

}  // namespace hector::dds
