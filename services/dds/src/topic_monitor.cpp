#include "hector/dds/topic_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <set>

#include "hector/common/errors.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/security.hpp"

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;

bool EndpointScope::Matches(const DiscoveredEndpoint& e) const {
  if (!topic.empty() && e.topic_name != topic) return false;
  if (writers_only && !e.IsWriter()) return false;
  return all_namespaces || e.InPartition(namespace_name);
}

namespace {
// True when every hector service participant in scope (CLI participants may own no endpoint) has
// at least one endpoint in the graph.
bool ServicesAnnounced(const Participant& participant, const EndpointScope& scope) {
  const auto& graph = participant.graph();
  std::set<std::string> with_endpoints;
  for (const auto& e : graph.Endpoints()) with_endpoints.insert(e.guid_prefix);
  for (const auto& p : graph.Peers()) {
    if (!p.IsHector() || p.Property("hector.role") == "cli") continue;
    if (!scope.all_namespaces && p.Property("hector.namespace") != scope.namespace_name) continue;
    if (with_endpoints.count(p.guid_prefix) == 0) return false;
  }
  return true;
}
}  // namespace

std::vector<DiscoveredEndpoint> CollectEndpoints(const Participant& participant,
                                                 const EndpointScope& scope,
                                                 const DiscoveryWait& wait) {
  const auto& graph = participant.graph();
  auto in_scope = [&] {
    std::vector<DiscoveredEndpoint> out;
    for (auto& e : graph.Endpoints()) {
      if (scope.Matches(e)) out.push_back(std::move(e));
    }
    return out;
  };
  const auto min_wait =
      participant.options().identity.empty() ? wait.min_wait : std::max(wait.min_wait, kSecureMinWait);
  auto start = std::chrono::steady_clock::now();
  auto deadline = start + wait.timeout;
  auto last_change = start;
  auto gen = graph.EndpointGeneration();
  auto peers_gen = graph.Generation();
  for (;;) {
    auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    graph.WaitForEndpointChange(gen, std::min(deadline, now + std::chrono::milliseconds(50)));
    now = std::chrono::steady_clock::now();
    // Quiet means no endpoint and no participant appeared or left for `settle`.
    if (auto g = graph.EndpointGeneration(); g != gen) {
      gen = g;
      last_change = now;
    }
    if (auto g = graph.Generation(); g != peers_gen) {
      peers_gen = g;
      last_change = now;
    }
    // Nothing found is never "complete": discovery outliers reach 1.6 s (fastdds-notes), so with
    // nothing in scope the wait runs to the timeout. Nor is a picture in which a hector service
    // already discovered as a participant has announced no endpoint yet (EDP follows PDP).
    if (now - start >= min_wait && now - last_change >= wait.settle && !in_scope().empty() &&
        ServicesAnnounced(participant, scope)) {
      break;
    }
  }
  return in_scope();
}

std::vector<TopicSummary> SummarizeTopics(const std::vector<DiscoveredEndpoint>& endpoints) {
  std::vector<TopicSummary> out;
  for (const auto& e : endpoints) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const TopicSummary& t) { return t.name == e.topic_name; });
    if (it == out.end()) {
      out.push_back(TopicSummary{e.topic_name, {}, 0, 0, {}});
      it = std::prev(out.end());
    }
    if (std::find(it->type_names.begin(), it->type_names.end(), e.type_name) ==
        it->type_names.end()) {
      it->type_names.push_back(e.type_name);
    }
    (e.IsWriter() ? it->writers : it->readers) += 1;
    for (const auto& p : e.partitions) {
      if (std::find(it->partitions.begin(), it->partitions.end(), p) == it->partitions.end()) {
        it->partitions.push_back(p);
      }
    }
  }
  std::sort(out.begin(), out.end(),
            [](const TopicSummary& a, const TopicSummary& b) { return a.name < b.name; });
  for (auto& t : out) {
    std::sort(t.type_names.begin(), t.type_names.end());
    std::sort(t.partitions.begin(), t.partitions.end());
  }
  return out;
}

nlohmann::ordered_json ToJson(const DiscoveredEndpoint& e,
                              const std::optional<PeerParticipant>& peer) {
  nlohmann::ordered_json j;
  j["kind"] = e.IsWriter() ? "writer" : "reader";
  j["guid"] = e.guid;
  nlohmann::ordered_json p;
  p["guid_prefix"] = e.guid_prefix;
  if (peer) {
    p["name"] = peer->name;
    p["instance"] = peer->Property("hector.instance");
    p["role"] = peer->Property("hector.role");
    p["host"] = peer->Property("hector.host");
    auto pid = peer->Property("hector.pid");
    p["pid"] = pid.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(std::stol(pid));
  } else {
    p["name"] = nullptr;  // its participant announcement has not been processed (or it left)
  }
  j["participant"] = p;
  j["topic"] = e.topic_name;
  j["type"] = e.type_name;
  j["keyed"] = e.keyed;
  j["partitions"] = e.partitions;
  j["reliability"] = e.reliability;
  j["durability"] = e.durability;
  j["history"] = nullptr;  // kind and depth are not carried by RTPS discovery
  j["liveliness"] = {
      {"kind", e.liveliness},
      {"lease_s", e.liveliness_lease_s ? nlohmann::ordered_json(*e.liveliness_lease_s)
                                       : nlohmann::ordered_json()}};
  return j;
}

fdds::DataReaderQos MonitorReaderQos(const Participant& participant, const std::string& topic,
                                     const std::vector<DiscoveredEndpoint>& writers,
                                     ReaderPurpose purpose) {
  const char* profile = topic == topics::kNodeStatus ? kStatusReaderProfile : kRpcReaderProfile;
  fdds::DataReaderQos qos;
  if (participant.subscriber()->get_datareader_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError({"builtin_qos.xml"}, "data_reader profile", profile, "must be defined");
  }
  bool all_reliable = !writers.empty();
  bool all_transient_local = !writers.empty();
  std::optional<double> longest_lease_s;  // empty = some writer's lease is infinite
  bool any_infinite = false;
  for (const auto& w : writers) {
    all_reliable = all_reliable && w.reliability == "RELIABLE";
    all_transient_local = all_transient_local && w.durability != "VOLATILE";
    if (!w.liveliness_lease_s) {
      any_infinite = true;
    } else {
      longest_lease_s = std::max(longest_lease_s.value_or(0.0), *w.liveliness_lease_s);
    }
  }
  qos.reliability().kind =
      all_reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = purpose != ReaderPurpose::kCount && all_transient_local
                              ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : fdds::VOLATILE_DURABILITY_QOS;
  // A reader requests a lease; a writer offering a longer one does not match (RxO).
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  if (qos.liveliness().lease_duration != eprosima::fastrtps::c_TimeInfinite) {
    double requested_s = static_cast<double>(qos.liveliness().lease_duration.to_ns()) * 1e-9;
    if (any_infinite) {
      qos.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
    } else if (longest_lease_s && *longest_lease_s > requested_s) {
      qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(*longest_lease_s);
    }
  }
  if (purpose != ReaderPurpose::kEcho) {
    // Deep enough that a burst between two polls is counted, not overwritten (KEEP_LAST is
    // latest-value semantics, fastdds-notes); max_samples = max_instances * per instance.
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 1024;
    qos.resource_limits().max_instances = 64;
    qos.resource_limits().max_samples_per_instance = 1024;
    qos.resource_limits().max_samples = 64 * 1024;
    qos.resource_limits().allocated_samples = 64;
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  }
  return qos;
}

void RateWindow::Add(std::int64_t source_timestamp_ns) {
  ++messages_;
  stamps_.insert(std::upper_bound(stamps_.begin(), stamps_.end(), source_timestamp_ns),
                 source_timestamp_ns);
  while (stamps_.size() > window_ + 1) stamps_.pop_front();
}

std::optional<RateWindow::Stats> RateWindow::Compute() const {
  if (stamps_.size() < 2) return std::nullopt;
  Stats s;
  s.periods = stamps_.size() - 1;
  double sum = 0.0;
  double sum_sq = 0.0;
  s.min_s = INFINITY;
  s.max_s = 0.0;
  for (std::size_t i = 1; i < stamps_.size(); ++i) {
    double p = static_cast<double>(stamps_[i] - stamps_[i - 1]) * 1e-9;
    sum += p;
    sum_sq += p * p;
    s.min_s = std::min(s.min_s, p);
    s.max_s = std::max(s.max_s, p);
  }
  auto n = static_cast<double>(s.periods);
  s.mean_s = sum / n;
  s.std_dev_s = std::sqrt(std::max(0.0, sum_sq / n - s.mean_s * s.mean_s));
  s.rate_hz = s.mean_s > 0.0 ? 1.0 / s.mean_s : 0.0;
  return s;
}

const char* WriterProfileOf(const std::string& topic) {
  if (topic == topics::kNodeStatus) return kStatusWriterProfile;
  if (topic == topics::kMissionProgress) return kProgressWriterProfile;
  if (topic == topics::kJobProgress) return kJobProgressWriterProfile;
  if (topic == topics::kMissionSegment || topic == topics::kJobPoint) return kSegmentWriterProfile;
  return kRpcWriterProfile;
}

MonitorReader::MonitorReader(Participant& participant, const std::string& topic,
                             const TopicType& type, const std::vector<DiscoveredEndpoint>& writers,
                             ReaderPurpose purpose)
    : participant_(participant), type_(type), support_(type.make_type_support()) {
  auto* t = participant_.GetTopic(topic, support_);
  auto qos = MonitorReaderQos(participant_, topic, writers, purpose);
  reader_ = participant_.subscriber()->create_datareader(t, qos, nullptr, fdds::StatusMask::none());
  if (reader_ == nullptr) {
    throw ConfigError({topic}, "datareader", type.type_name,
                      "Fast DDS must create the monitor reader (see the fastdds log lines)");
  }
  sample_ = support_.create_data();
}

MonitorReader::~MonitorReader() {
  support_.delete_data(sample_);
  if (auto rc = participant_.subscriber()->delete_datareader(reader_);
      rc != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "hector: deleting the monitor reader of %s failed (return code %d)\n",
                 type_.type_name.c_str(), static_cast<int>(rc()));
  }
}

bool MonitorReader::TakeNext(fdds::SampleInfo& info, OrderedJson* json) {
  for (;;) {
    auto rc = reader_->take_next_sample(sample_, &info);
    if (rc == ReturnCode_t::RETCODE_NO_DATA) return false;
    if (rc != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("take_next_sample on " +
                               reader_->get_topicdescription()->get_name() +
                               " failed (return code " + std::to_string(rc()) + ")");
    }
    if (!info.valid_data) continue;  // dispose / no-writers notification
    if (json != nullptr) *json = type_.to_json(sample_);
    return true;
  }
}

std::vector<std::uint8_t> MonitorReader::SerializeLast() { return Serialize(support_, sample_); }

BandwidthWindow::BandwidthWindow(double window_s)
    : window_ns_(static_cast<std::int64_t>(std::llround(window_s * 1e9))) {}

void BandwidthWindow::Add(std::int64_t source_timestamp_ns, std::size_t size_bytes) {
  ++messages_;
  auto entry = std::make_pair(source_timestamp_ns, size_bytes);
  samples_.insert(std::upper_bound(samples_.begin(), samples_.end(), entry,
                                   [](const auto& a, const auto& b) { return a.first < b.first; }),
                  entry);
  while (!samples_.empty() && samples_.back().first - samples_.front().first > window_ns_) {
    samples_.pop_front();
  }
}

std::optional<BandwidthWindow::Stats> BandwidthWindow::Compute() const {
  if (samples_.size() < 2 || samples_.back().first == samples_.front().first) return std::nullopt;
  Stats s;
  s.messages = samples_.size();
  s.span_s = static_cast<double>(samples_.back().first - samples_.front().first) * 1e-9;
  s.min_bytes = samples_.front().second;
  s.max_bytes = samples_.front().second;
  double total = 0.0;
  for (const auto& [t, size] : samples_) {
    (void)t;
    total += static_cast<double>(size);
    s.min_bytes = std::min(s.min_bytes, size);
    s.max_bytes = std::max(s.max_bytes, size);
  }
  s.mean_bytes = total / static_cast<double>(s.messages);
  s.messages_per_s = static_cast<double>(s.messages - 1) / s.span_s;
  s.bytes_per_s = s.mean_bytes * s.messages_per_s;
  return s;
}

}  // namespace hector::dds
