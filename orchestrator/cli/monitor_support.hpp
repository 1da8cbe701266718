#pragma once
// What the monitoring verbs share (`hector topic …`, `node …`, `record`, `replay`): the monitor
// participant, discovery waits for a topic's writers, and small text helpers.
#include <chrono>
#include <string>
#include <vector>

#include "hector/dds/common_flags.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/shutdown.hpp"
#include "hector/dds/topic_monitor.hpp"
#include "hector/dds/type_registry.hpp"

namespace hector::cli {

using MonitorClock = std::chrono::steady_clock;

/// A CLI participant that acts as a monitor (SUPER_CLIENT behind a discovery server,
/// deploy/profiles/discovery-server.xml).
dds::ParticipantOptions CliParticipant(const dds::CommonFlags& flags);

std::chrono::milliseconds Ms(double seconds);
std::string Join(const std::vector<std::string>& v, const char* sep = ", ");
/// "namespace 'N' on domain D".
std::string Where(const dds::CommonFlags& flags);

/// The discovered endpoints in `scope` now.
std::vector<dds::DiscoveredEndpoint> EndpointsIn(const dds::Participant& participant,
                                                 const dds::EndpointScope& scope);

/// Waits for a writer of `scope.topic` in the namespace (then 300 ms more, within the deadline,
/// for its siblings, so the reader QoS fits all of them).
std::vector<dds::DiscoveredEndpoint> WaitForWriters(const dds::Participant& participant,
                                                    const dds::EndpointScope& scope,
                                                    MonitorClock::time_point deadline,
                                                    const dds::ShutdownSignal& stop);

/// The registered type of a topic from its writers; prints the error (prefixed with `verb`) and
/// returns nullptr when they disagree or the type is not in the registry.
const dds::TopicType* TypeOfWriters(const char* verb, const std::string& topic,
                                    const std::vector<dds::DiscoveredEndpoint>& writers);

}  // namespace hector::cli
