#pragma once
// The plan of a launch document (idl/hector/proto/launch.proto): every process `hector launch`
// starts, with its host, stage, full argv and environment. No DDS and no process handling here:
// `hector launch --check` prints this plan and `hector launch` runs it.
#include <string>
#include <utility>
#include <vector>

#include "hector/proto/launch.pb.h"

namespace hector::config {

/// trim | engine | emissions | orchestrator.
bool IsLaunchRole(const std::string& role);

/// Replica `index` (0-based) of `process` on `host`: its instance_names[index] when given, else
/// <role>-<host> for a single replica and <role>-<host>-<index+1> for several.
std::string LaunchInstanceName(const doc::LaunchProcess& process, const std::string& host,
                               int index);

/// Quotes `word` for a POSIX shell (single quotes; as is when it needs none).
std::string ShellQuote(const std::string& word);

struct LaunchHostPlan {
  std::string name;
  std::string address;
  std::string ssh;                    // "" unless reached by ssh
  std::vector<std::string> prefix;    // expanded command prefix (ssh: ssh -o BatchMode=yes …)
  std::string bin_dir;
  /// argv that runs `command` on this host (prefix or ssh applied; env only over ssh, where it
  /// cannot travel in the spawn environment).
  std::vector<std::string> Wrap(const std::vector<std::string>& command,
                                const std::vector<std::pair<std::string, std::string>>& env = {}) const;
};

struct LaunchPlanProcess {
  enum class Stage { kDiscoveryServer = 0, kService = 1, kOrchestrator = 2 };
  Stage stage = Stage::kService;
  std::string host;                   // LaunchHostPlan::name
  std::string role;                   // a launch role, or "discovery-server"
  std::string instance;               // its --instance-name (discovery server: "discovery-server")
  std::vector<std::string> argv;      // what is spawned (prefix / ssh included)
  std::vector<std::pair<std::string, std::string>> environment;  // added to the spawn env
  double grace_period_s = 10.0;
  /// The signal that asks it to stop: SIGTERM for hector services; SIGINT for
  /// fast-discovery-server, which dies on SIGTERM without removing its shared memory.
  int stop_signal = 15;
  std::string identity_dir;           // --identity given (security_dir/<role>), or ""
};

struct LaunchPlan {
  std::string name;                   // the document's header name
  int domain_id = 0;
  std::string namespace_name = "default";
  std::string profile;                // as passed to every process ("" = the default)
  std::string log_level = "info";
  std::string discovery_server;       // ID@ADDRESS:PORT, or ""
  std::string security_dir;           // absolute, or ""
  std::string restart_mode = "on-failure";
  int max_restarts = 5;
  double backoff_initial_s = 1.0;
  double backoff_max_s = 30.0;
  double ready_timeout_s = 60.0;
  std::vector<LaunchHostPlan> hosts;
  std::vector<LaunchPlanProcess> processes;  // in start order (stage, then document order)

  const LaunchHostPlan& host(const std::string& name) const;
};

/// Expands a validated document. `document_dir` resolves relative profile and security paths;
/// `local_bin_dir` is where this hector's executables are (hosts without ssh use it by default).
LaunchPlan PlanLaunch(const doc::Launch& launch, const std::string& document_dir,
                      const std::string& local_bin_dir);

}  // namespace hector::config
