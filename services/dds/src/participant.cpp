#include "hector/dds/participant.hpp"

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

 private:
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
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError({options_.profile}, "participant profile", kParticipantProfile,
                      "must be defined");
  }
  qos.name(options_.instance_id);
  auto& props = qos.properties().properties();
  auto add = [&](const std::string& k, const std::string& v) { props.emplace_back(k, v, true); };
  add("hector.role", options_.role);
  add("hector.instance", options_.instance_id);
  add("hector.interface_hash", options_.interface_hash);
  add("hector.namespace", options_.namespace_name);
  add("hector.version", std::string(Version()));
  add("hector.host", HostName());
  add("hector.pid", std::to_string(getpid()));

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
