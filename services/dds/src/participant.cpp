#include "hector/dds/participant.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastrtps/utils/IPLocator.h>
#include <netdb.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <sstream>

#include "hector/common/build_info.hpp"
#include "hector/common/errors.hpp"
#include "hector/common/identity.hpp"
#include "hector/dds/log_routing.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/security.hpp"
#include "hector/dds/target_filter.hpp"

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

void ParticipantOptions::Validate() const {
  // UDP ports are 7400 + 250 * domain: above 232 they overflow (fastdds-notes #17).
  if (domain_id < 0 || domain_id > 232) {
    throw ConfigError({"--domain-id"}, "domain-id", std::to_string(domain_id),
                      "0 <= domain id <= 232 (use 1..99 for tests)");
  }
  if (namespace_name.empty()) {
    throw ConfigError({"--namespace"}, "namespace", "\"\"", "must not be empty");
  }
  if (role.empty() || instance_id.empty()) {
    throw ConfigError({"participant"}, "role/instance", role + "/" + instance_id,
                      "role and instance id must be set");
  }
}

std::string DiscoveryServerAddress::guid_prefix() const {
  char text[48];
  std::snprintf(text, sizeof text, "44.53.%02x.5f.45.50.52.4f.53.49.4d.41", id & 0xff);
  return text;
}

namespace {

std::string ResolveIpv4(const std::string& host, const std::string& whole) {
  in_addr addr{};
  if (inet_pton(AF_INET, host.c_str(), &addr) == 1) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || found == nullptr) {
    throw ConfigError({"--discovery-server"}, "discovery-server", "\"" + whole + "\"",
                      "HOST is an IPv4 address or a name that resolves to one (\"" + host +
                          "\" does not)");
  }
  char text[INET_ADDRSTRLEN];
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(found);
  return text;
}

int ParsePart(const std::string& digits, int lo, int hi, const std::string& whole,
              const std::string& what) {
  int value = -1;
  const bool ok = !digits.empty() && digits.size() <= 5 &&
                  digits.find_first_not_of("0123456789") == std::string::npos &&
                  (value = std::stoi(digits)) >= lo && value <= hi;
  if (!ok) {
    throw ConfigError({"--discovery-server"}, "discovery-server", "\"" + whole + "\"",
                      what + " is an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                          " ([ID@]HOST[:PORT], e.g. 0@10.0.0.1:11811)");
  }
  return value;
}

}  // namespace

std::vector<DiscoveryServerAddress> ParseDiscoveryServers(const std::string& text) {
  std::vector<DiscoveryServerAddress> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    start = comma + 1;
    DiscoveryServerAddress a;
    std::string rest = item;
    if (const auto at = rest.find('@'); at != std::string::npos) {
      a.id = ParsePart(rest.substr(0, at), 0, 255, item, "ID");
      rest = rest.substr(at + 1);
    }
    if (const auto colon = rest.rfind(':'); colon != std::string::npos) {
      a.port = ParsePart(rest.substr(colon + 1), 1, 65535, item, "PORT");
      rest = rest.substr(0, colon);
    }
    if (rest.empty()) {
      throw ConfigError({"--discovery-server"}, "discovery-server", "\"" + item + "\"",
                        "[ID@]HOST[:PORT] names a host (e.g. 10.0.0.1:11811)");
    }
    a.host = ResolveIpv4(rest, item);
    out.push_back(a);
    if (comma == text.size()) break;
  }
  return out;
}

class Participant::Listener final : public fdds::DomainParticipantListener {
 public:
  explicit Listener(DiscoveryGraph* graph) : graph_(graph) {}
  void on_participant_discovery(fdds::DomainParticipant* /*self*/,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
      case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: {
        PeerParticipant peer;
        peer.guid_prefix = guid.str();
        peer.name = info.info.m_participantName.to_string();
        for (auto it = info.info.m_properties.begin(); it != info.info.m_properties.end(); ++it) {
          peer.properties[it->first()] = it->second();
        }
        peer.discovered_at = std::chrono::steady_clock::now();
        graph_->OnDiscovered(std::move(peer));
        break;
      }
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
        graph_->OnLeft(guid.str());
        break;
      default:
        break;
    }
  }

  // Endpoint discovery (EDP) feeds the writer/reader part of the graph (`hector topic …`).
  // Discovery callbacks are not governed by the status mask, so the mask rule above still holds.
  void on_publisher_discovery(fdds::DomainParticipant* /*self*/,
                              rtps::WriterDiscoveryInfo&& info) override {
    const auto& data = info.info;
    switch (info.status) {
      case rtps::WriterDiscoveryInfo::DISCOVERED_WRITER:
      case rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER: {
        DiscoveredEndpoint e = Common(data.guid(), data.topicName().to_string(),
                                      data.typeName().to_string(), data.topicKind());
        e.kind = DiscoveredEndpoint::Kind::kWriter;
        Qos(e, data.m_qos.m_reliability, data.m_qos.m_durability, data.m_qos.m_liveliness,
            data.m_qos.m_partition);
        graph_->OnEndpointDiscovered(std::move(e));
        break;
      }
      case rtps::WriterDiscoveryInfo::REMOVED_WRITER:
        graph_->OnEndpointLeft(GuidString(data.guid()));
        break;
      default:
        break;
    }
  }

  void on_subscriber_discovery(fdds::DomainParticipant* /*self*/,
                               rtps::ReaderDiscoveryInfo&& info) override {
    const auto& data = info.info;
    switch (info.status) {
      case rtps::ReaderDiscoveryInfo::DISCOVERED_READER:
      case rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER: {
        DiscoveredEndpoint e = Common(data.guid(), data.topicName().to_string(),
                                      data.typeName().to_string(), data.topicKind());
        e.kind = DiscoveredEndpoint::Kind::kReader;
        Qos(e, data.m_qos.m_reliability, data.m_qos.m_durability, data.m_qos.m_liveliness,
            data.m_qos.m_partition);
        graph_->OnEndpointDiscovered(std::move(e));
        break;
      }
      case rtps::ReaderDiscoveryInfo::REMOVED_READER:
        graph_->OnEndpointLeft(GuidString(data.guid()));
        break;
      default:
        break;
    }
  }

 private:
  static std::string GuidString(const rtps::GUID_t& guid) {
    std::ostringstream s;
    s << guid;
    return s.str();
  }

  static DiscoveredEndpoint Common(const rtps::GUID_t& guid, std::string topic, std::string type,
                                   rtps::TopicKind_t kind) {
    DiscoveredEndpoint e;
    e.guid = GuidString(guid);
    std::ostringstream prefix;
    prefix << guid.guidPrefix;
    e.guid_prefix = prefix.str();
    e.topic_name = std::move(topic);
    e.type_name = std::move(type);
    e.keyed = kind == rtps::WITH_KEY;
    e.discovered_at = std::chrono::steady_clock::now();
    return e;
  }

  static void Qos(DiscoveredEndpoint& e, const fdds::ReliabilityQosPolicy& reliability,
                  const fdds::DurabilityQosPolicy& durability,
                  const fdds::LivelinessQosPolicy& liveliness,
                  const fdds::PartitionQosPolicy& partition) {
    e.reliability = reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
    switch (durability.kind) {
      case fdds::VOLATILE_DURABILITY_QOS:
        e.durability = "VOLATILE";
        break;
      case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
        e.durability = "TRANSIENT_LOCAL";
        break;
      case fdds::TRANSIENT_DURABILITY_QOS:
        e.durability = "TRANSIENT";
        break;
      case fdds::PERSISTENT_DURABILITY_QOS:
        e.durability = "PERSISTENT";
        break;
    }
    switch (liveliness.kind) {
      case fdds::AUTOMATIC_LIVELINESS_QOS:
        e.liveliness = "AUTOMATIC";
        break;
      case fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
        e.liveliness = "MANUAL_BY_PARTICIPANT";
        break;
      case fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
        e.liveliness = "MANUAL_BY_TOPIC";
        break;
    }
    if (liveliness.lease_duration != eprosima::fastrtps::c_TimeInfinite) {
      e.liveliness_lease_s = liveliness.lease_duration.to_ns() * 1e-9;
    }
    e.partitions = partition.names();
  }

  DiscoveryGraph* graph_;
};

Participant::Participant(ParticipantOptions options)
    : options_(std::move(options)), graph_(std::make_unique<DiscoveryGraph>()) {
  options_.Validate();
  if (options_.interface_hash.empty()) options_.interface_hash = std::string(InterfaceHash());
  RouteMiddlewareLog();
  LoadProfiles(options_.profile);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  const bool monitor_profile =
      options_.monitor &&
      factory->get_participant_qos_from_profile(kMonitorParticipantProfile, qos) == ReturnCode_t::RETCODE_OK;
  if (!monitor_profile && factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
                              ReturnCode_t::RETCODE_OK) {
    throw ConfigError({options_.profile}, "participant profile", kParticipantProfile,
                      "must be defined");
  }
  if (!options_.discovery_server.empty()) {
    // A discovery server given on the command line (or by `hector launch`) replaces whatever
    // discovery the profile configures; the profile still gives the transports.
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.discoveryProtocol = options_.monitor ? rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                   : rtps::DiscoveryProtocol_t::CLIENT;
    discovery.m_DiscoveryServers.clear();
    for (const auto& server : ParseDiscoveryServers(options_.discovery_server)) {
      rtps::RemoteServerAttributes remote;
      remote.ReadguidPrefix(server.guid_prefix().c_str());
      rtps::Locator_t locator;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, server.host);
      locator.port = static_cast<std::uint32_t>(server.port);
      locator.kind = LOCATOR_KIND_UDPv4;
      remote.metatrafficUnicastLocatorList.push_back(locator);
      discovery.m_DiscoveryServers.push_back(remote);
    }
    discovery.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 100000000);
  }
  qos.name(options_.instance_id);
  ApplyIdentity(options_, qos);
  auto& props = qos.properties().properties();
  auto add = [&](const std::string& k, const std::string& v) { props.emplace_back(k, v, true); };
  add("hector.role", options_.role);
  add("hector.instance", options_.instance_id);
  add("hector.interface_hash", options_.interface_hash);
  add("hector.namespace", options_.namespace_name);
  add("hector.version", std::string(Version()));
  add("hector.host", HostName());
  add("hector.pid", std::to_string(getpid()));
  // Its start (wall clock of its host): `node info` shows it and the uptime it implies.
  add("hector.started_at_ms", std::to_string(ProcessStartUnixMs()));

  listener_ = std::make_unique<Listener>(graph_.get());
  // A participant listener with the default mask swallows every reader's on_data_available
  // (fastdds-notes #4): subscribe to everything except the data callbacks.
  auto mask = fdds::StatusMask::all() >> fdds::StatusMask::data_on_readers() >>
              fdds::StatusMask::data_available();
  participant_ =
      factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id), qos,
                                  listener_.get(), mask);
  if (participant_ == nullptr) {
    throw ConfigError({options_.profile}, "participant", options_.instance_id,
                      "Fast DDS must create the participant (see the fastdds log lines)");
  }
  // The target-instance filter (target_filter.hpp) before any writer exists: a replica's filtered
  // request reader is then filtered on this writer's side.
  if (participant_->register_content_filter_factory(kTargetFilterClass,
                                                    &TargetFilterFactory::Instance()) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError({options_.profile}, "content filter", kTargetFilterClass,
                      "Fast DDS must register the target-instance filter factory");
  }
  {
    std::ostringstream self;
    self << participant_->guid().guidPrefix;
    graph_->SetSelf(self.str());
  }
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(options_.namespace_name.c_str());
  publisher_ = participant_->create_publisher(pub_qos);
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  sub_qos.partition().push_back(options_.namespace_name.c_str());
  subscriber_ = participant_->create_subscriber(sub_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw ConfigError({options_.profile}, "publisher/subscriber", options_.namespace_name,
                      "Fast DDS must create the publisher and subscriber");
  }
  spdlog::debug("participant {} on domain {} namespace {}", options_.instance_id,
                options_.domain_id, options_.namespace_name);
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  FlushMiddlewareLog();
}

fdds::Topic* Participant::GetTopic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard lock(topics_mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw ConfigError({name}, "type", type.get_type_name(), "must register");
    }
  }
  auto* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw ConfigError({name}, "topic", name, "Fast DDS must create the topic");
  }
  topics_[name] = topic;
  return topic;
}

}  // namespace hector::dds
