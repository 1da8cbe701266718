#include "hector/common/spawn.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace hector {

namespace {

class Attributes {
 public:
  Attributes() {
    posix_spawnattr_init(&attr_);
    posix_spawn_file_actions_init(&actions_);
  }
  ~Attributes() {
    posix_spawnattr_destroy(&attr_);
    posix_spawn_file_actions_destroy(&actions_);
  }
  Attributes(const Attributes&) = delete;
  Attributes& operator=(const Attributes&) = delete;
  posix_spawnattr_t attr_;
  posix_spawn_file_actions_t actions_;
};

}  // namespace

pid_t Spawn(const SpawnOptions& options) {
  if (options.argv.empty()) throw std::runtime_error("spawn: empty command");
  const std::string& exe = options.argv.front();
  auto fail = [&](const std::string& what, int error) -> pid_t {
    throw std::runtime_error("cannot start " + exe + ": " + what + ": " + strerror(error));
  };
  Attributes a;
  sigset_t none;
  sigemptyset(&none);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  sigaddset(&defaults, SIGHUP);
  int rc = posix_spawnattr_setflags(&a.attr_, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK |
                                                   POSIX_SPAWN_SETSIGDEF);
  if (rc == 0) rc = posix_spawnattr_setpgroup(&a.attr_, 0);
  if (rc == 0) rc = posix_spawnattr_setsigmask(&a.attr_, &none);
  if (rc == 0) rc = posix_spawnattr_setsigdefault(&a.attr_, &defaults);
  if (rc != 0) return fail("spawn attributes", rc);
  auto& fa = a.actions_;
  rc = posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  const int out_flags = O_WRONLY | O_CREAT | O_APPEND;
  if (rc == 0) {
    rc = posix_spawn_file_actions_addopen(
        &fa, 1, options.stdout_path.empty() ? "/dev/null" : options.stdout_path.c_str(), out_flags,
        0644);
  }
  if (rc == 0) {
    rc = posix_spawn_file_actions_addopen(
        &fa, 2, options.stderr_path.empty() ? "/dev/null" : options.stderr_path.c_str(), out_flags,
        0644);
  }
  if (rc == 0) rc = posix_spawn_file_actions_addclosefrom_np(&fa, 3);
  if (rc == 0 && !options.workdir.empty()) {
    rc = posix_spawn_file_actions_addchdir_np(&fa, options.workdir.c_str());
  }
  if (rc != 0) return fail("spawn file actions", rc);

  // The environment: this process's, with the options' variables added or replaced.
  std::map<std::string, std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string kv = *e;
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : options.environment) env[k] = v;
  if (options.stop_with_parent) env["HECTOR_PARENT_PID"] = std::to_string(getpid());
  std::vector<std::string> env_text;
  env_text.reserve(env.size());
  for (const auto& [k, v] : env) env_text.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_text) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = options.argv;
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);

  pid_t pid = -1;
  rc = options.search_path ? posix_spawnp(&pid, exe.c_str(), &fa, &a.attr_, argv.data(), envp.data())
                           : posix_spawn(&pid, exe.c_str(), &fa, &a.attr_, argv.data(), envp.data());
  if (rc != 0) return fail("posix_spawn", rc);
  return pid;
}

std::optional<int> ReapWithin(pid_t pid, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno == ECHILD) return 0;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string DescribeExitStatus(int wait_status) {
  if (WIFEXITED(wait_status)) return "exit " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    const char* name = strsignal(sig);
    return "signal " + std::to_string(sig) + (name != nullptr ? std::string(" (") + name + ")" : "");
  }
  return "status " + std::to_string(wait_status);
}

bool StopProcessGroup(pid_t pid, std::chrono::milliseconds grace) {
  if (pid <= 0) return false;
  kill(-pid, SIGTERM);
  if (ReapWithin(pid, grace)) {
    kill(-pid, SIGKILL);  // anything the leader left behind in its group
    return false;
  }
  kill(-pid, SIGKILL);
  ReapWithin(pid, std::chrono::seconds(5));
  return true;
}

void StopWithParentIfAsked() {
  const char* text = std::getenv("HECTOR_PARENT_PID");
  if (text == nullptr) return;
  char* end = nullptr;
  const long parent = std::strtol(text, &end, 10);
  if (end == text || parent <= 1) return;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  // Exec chains (ip netns exec, nsenter, unshare) keep the spawned pid, so the parent is still
  // the launcher; a parent that is already gone means nobody is left to stop us.
  if (getppid() != static_cast<pid_t>(parent)) std::_Exit(0);
}

}  // namespace hector
