#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hector/dds/participant.hpp"
#include "hector/dds/request_server.hpp"
#include "hector/dds/work_queue.hpp"

namespace hector::dds {

/// What distinguishes one hector service executable from another.
struct ServiceSpec {
  std::string role;          // trim | engine | emissions | orchestrator
  std::string description;   // one line for --help
  /// Creates the request servers of this service (called once, after the participant exists).
  std::function<std::vector<std::unique_ptr<ServerBase>>(Participant&, WorkQueue&,
                                                         const std::string& instance_id)>
      make_servers;
  /// Optional extra flags of this executable (registered before parsing).
  std::function<void(CLI::App&)> add_flags;
};

/// The whole life of a service process: flags, logging, participant, servers, NodeStatus
/// (starting → ready → stopping), wait for SIGINT/SIGTERM, ordered shutdown. Returns the exit
/// code: 0 after a signal, 2 on a usage or configuration error, 1 on any other start-up failure.
int RunService(int argc, char** argv, const ServiceSpec& spec);

}  // namespace hector::dds
