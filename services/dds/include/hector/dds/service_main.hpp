#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hector/dds/common_flags.hpp"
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
  /// True: the work queue takes as many requests at once as `--threads` (the handlers and their
  /// model caches are safe for that: trim, engine, emissions); false: one at a time, in order
  /// (the orchestrator, whose job handlers expect it). Either way a request's points spread over
  /// the compute threads.
  bool concurrent_requests = false;
  /// Optional extra flags of this executable (registered before parsing).
  std::function<void(CLI::App&)> add_flags;
  /// Optional, after parsing and before the participant exists: the instance id to use, given the
  /// flags and the proposed id (<role>-<host>-<pid>-<start> or --instance-name). A service with
  /// durable state (the orchestrator's job store) keeps its identity across restarts here. Throws
  /// ConfigError (exit 2) or another exception (exit 1) with the reason.
  std::function<std::string(const CommonFlags&, const std::string& proposed)> resolve_instance;
  /// Optional, on SIGINT/SIGTERM after the node status says `stopping` and before the work queue
  /// stops (requests are still served while it runs): e.g. the orchestrator stops intake and lets
  /// its running jobs finish or checkpoint within its grace period.
  std::function<void()> before_stop;
};

/// The whole life of a service process: flags, logging, participant, servers, NodeStatus
/// (starting → ready → stopping), wait for SIGINT/SIGTERM, ordered shutdown. Returns the exit
/// code: 0 after a signal, 2 on a usage or configuration error, 1 on any other start-up failure.
int RunService(int argc, char** argv, const ServiceSpec& spec);

}  // namespace hector::dds
