#pragma once
// Private service sets for `hector run --services private|auto` (architecture §1 "How `hector
// run` gets services"): children start (posix_spawn, hector/common/spawn.hpp) from the directory
// of the `hector` executable, each in its own process group, asking for SIGTERM at the parent's
// death, stderr to a run log; they count as ready on NodeStatus.state == ready (timeout naming
// the service); they stop SIGINT → SIGTERM (3 s) → SIGKILL (2 s); a clean stop removes the logs.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "hector/dds/common_flags.hpp"
#include "hector/dds/participant.hpp"

namespace hector::cli {

struct LaunchSpec {
  std::string role;                 // trim | engine | emissions | orchestrator
  std::vector<std::string> extra;   // extra arguments (e.g. --test-crash-after N)
};

struct LaunchedService {
  std::string role;
  pid_t pid = -1;
  std::string log_path;
};

class ServiceLauncher {
 public:
  /// `flags` gives the domain, namespace and profile the children use; `log_dir` their stderr.
  /// With `remove_logs`, Stop() removes `log_dir` when every child stopped cleanly (exit 0 on
  /// SIGINT); otherwise it stays for the user to read.
  ServiceLauncher(dds::CommonFlags flags, std::string log_dir, bool remove_logs = false);
  ~ServiceLauncher();  // Stop()
  ServiceLauncher(const ServiceLauncher&) = delete;
  ServiceLauncher& operator=(const ServiceLauncher&) = delete;

  /// Starts one child; throws std::runtime_error naming the executable when it cannot.
  const LaunchedService& Start(const LaunchSpec& spec);
  /// Waits until every started child reports ready on hector/v1/node/status. Returns "" on
  /// success, else a message naming each service that is not ready (with its log path).
  std::string WaitReady(dds::Participant& participant, std::chrono::milliseconds timeout);
  /// Stops every child: SIGINT, then SIGTERM after 3 s, SIGKILL after 2 more. Returns the
  /// number of children that needed SIGKILL.
  int Stop();
  const std::vector<LaunchedService>& services() const { return services_; }
  const std::string& log_dir() const { return log_dir_; }

 private:
  dds::CommonFlags flags_;
  std::string log_dir_;
  bool remove_logs_ = false;
  std::vector<LaunchedService> services_;
};

}  // namespace hector::cli
