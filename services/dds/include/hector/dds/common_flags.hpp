#pragma once
// Light on purpose: no CLI11 and no Fast DDS headers, so a command that only reads these flags
// (or passes them on) does not compile either (issue 18 item 5). AddCommonFlags and
// ToParticipantOptions are defined in service_main.cpp; callers include <CLI/CLI.hpp> and
// hector/dds/participant.hpp themselves where they use the results.
#include <string>

namespace CLI {
class App;
}

namespace hector::dds {

struct ParticipantOptions;

/// Flags every hector executable takes (architecture §5), with HECTOR_* environment fallbacks.
struct CommonFlags {
  int domain_id = 42;
  std::string namespace_name = "default";
  std::string profile;      // empty = <share>/profiles/localhost.xml
  std::string log_level = "info";
  /// `[ID@]HOST[:PORT]` of a Fast DDS discovery server (fast-discovery-server -i ID, default
  /// port 11811); empty = the profile's discovery (ParticipantOptions::discovery_server).
  std::string discovery_server;
  std::string identity;     // --identity: DDS Security identity directory (secure profiles)
};

/// Adds --domain-id --namespace --profile --log-level --discovery-server --identity to `app`
/// (and, through fallthrough, accepts them after any subcommand).
void AddCommonFlags(CLI::App& app, CommonFlags& flags);

/// The participant identity of a process started with `flags`.
ParticipantOptions ToParticipantOptions(const CommonFlags& flags, std::string role,
                                        std::string instance_id);

}  // namespace hector::dds
