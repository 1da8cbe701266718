#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "hector/dds/participant.hpp"

namespace hector::dds {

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
