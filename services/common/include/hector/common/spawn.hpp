#pragma once
// Child processes without fork() in a multi-threaded parent: posix_spawn with the child in its
// own process group, an empty signal mask, SIGINT/SIGTERM/SIGPIPE at their defaults, every
// descriptor above stderr closed, stdin from /dev/null and stdout/stderr to files. Used by
// `hector launch` and the private service sets of `hector run --services private|auto`.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hector {

struct SpawnOptions {
  std::vector<std::string> argv;                               // argv[0]: a path, or a name
  bool search_path = false;                                    // argv[0] looked up in PATH
  std::vector<std::pair<std::string, std::string>> environment;  // added to (or replacing in)
                                                                 // this process's environment
  std::string workdir;                                         // "" = this process's
  std::string stdout_path;                                     // "" = /dev/null
  std::string stderr_path;                                     // "" = /dev/null; appended to
  /// The child learns its parent's pid (HECTOR_PARENT_PID): hector services then ask for SIGTERM
  /// when that parent dies (prctl PR_SET_PDEATHSIG), which posix_spawn itself cannot set.
  bool stop_with_parent = true;
};

/// Starts the child; returns its pid (= its process group id). Throws std::runtime_error
/// naming argv[0] and the reason when it cannot.
pid_t Spawn(const SpawnOptions& options);

/// waitpid(pid) for up to `wait` (polling every 10 ms); the exit status when it ended.
std::optional<int> ReapWithin(pid_t pid, std::chrono::milliseconds wait);

/// "exit 0", "exit 3", "signal 9 (Killed)".
std::string DescribeExitStatus(int wait_status);

/// Ends a child's process group: SIGTERM, then SIGKILL after `grace`. Returns true when it had
/// to use SIGKILL. The child is reaped.
bool StopProcessGroup(pid_t pid, std::chrono::milliseconds grace);

/// In a hector executable at start-up: when HECTOR_PARENT_PID names this process's parent, ask
/// for SIGTERM at the parent's death (and exit at once when the parent has already gone).
void StopWithParentIfAsked();

}  // namespace hector
