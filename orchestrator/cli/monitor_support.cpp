#include "monitor_support.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include "hector/common/identity.hpp"

namespace hector::cli {

dds::ParticipantOptions CliParticipant(const dds::CommonFlags& flags) {
  auto o = dds::ToParticipantOptions(flags, "cli", MakeInstanceId("cli", ""));
  o.monitor = true;
  return o;
}

std::chrono::milliseconds Ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long>(std::llround(seconds * 1000.0)));
}

std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string Where(const dds::CommonFlags& flags) {
  return "namespace '" + flags.namespace_name + "' on domain " + std::to_string(flags.domain_id);
}

std::vector<dds::DiscoveredEndpoint> EndpointsIn(const dds::Participant& participant,
                                                 const dds::EndpointScope& scope) {
  std::vector<dds::DiscoveredEndpoint> out;
  for (auto& e : participant.graph().Endpoints()) {
    if (scope.Matches(e)) out.push_back(std::move(e));
  }
  return out;
}

std::vector<dds::DiscoveredEndpoint> WaitForWriters(const dds::Participant& participant,
                                                    const dds::EndpointScope& scope,
                                                    MonitorClock::time_point deadline,
                                                    const dds::ShutdownSignal& stop) {
  const auto& graph = participant.graph();
  std::optional<MonitorClock::time_point> first_seen;
  for (;;) {
    auto now = MonitorClock::now();
    auto found = EndpointsIn(participant, scope);
    if (!found.empty() && !first_seen) first_seen = now;
    if (stop.requested() || now >= deadline ||
        (first_seen && now - *first_seen >= std::chrono::milliseconds(300))) {
      return found;
    }
    graph.WaitForEndpointChange(graph.EndpointGeneration(),
                                std::min(deadline, now + std::chrono::milliseconds(50)));
  }
}

const dds::TopicType* TypeOfWriters(const char* verb, const std::string& topic,
                                    const std::vector<dds::DiscoveredEndpoint>& writers) {
  std::set<std::string> names;
  for (const auto& w : writers) names.insert(w.type_name);
  if (names.size() != 1) {
    std::fprintf(stderr, "hector %s: writers of '%s' disagree on the type: %s\n", verb,
                 topic.c_str(), Join({names.begin(), names.end()}).c_str());
    return nullptr;
  }
  const auto* type = dds::FindTopicType(*names.begin());
  if (type == nullptr) {
    std::vector<std::string> known;
    for (const auto& t : dds::TopicTypes()) known.push_back(t.type_name);
    std::fprintf(stderr,
                 "hector %s: topic '%s' has type '%s', which is not in the type registry "
                 "(registered: %s)\n",
                 verb, topic.c_str(), names.begin()->c_str(), Join(known).c_str());
  }
  return type;
}

}  // namespace hector::cli
