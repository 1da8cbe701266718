#include "service_launcher.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <filesystem>

#include <set>
#include <stdexcept>
#include <thread>

#include "hector/common/paths.hpp"
#include "hector/common/spawn.hpp"
#include "hector/dds/node_lister.hpp"

namespace hector::cli {

ServiceLauncher::ServiceLauncher(dds::CommonFlags flags, std::string log_dir, bool remove_logs)
    : flags_(std::move(flags)), log_dir_(std::move(log_dir)), remove_logs_(remove_logs) {}

ServiceLauncher::~ServiceLauncher() { Stop(); }

const LaunchedService& ServiceLauncher::Start(const LaunchSpec& spec) {
  const std::string exe = (ExecutableDir() / ("hector-" + spec.role)).string();
  if (access(exe.c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot start the " + spec.role + " service: " + exe +
                             " is not an executable file");
  }
  std::vector<std::string> argv = {exe,
                                   "--domain-id",
                                   std::to_string(flags_.domain_id),
                                   "--namespace",
                                   flags_.namespace_name,
                                   "--log-level",
                                   flags_.log_level};
  if (!flags_.profile.empty()) {
    argv.push_back("--profile");
    argv.push_back(flags_.profile);
  }
  if (!flags_.discovery_server.empty()) {
    argv.push_back("--discovery-server");
    argv.push_back(flags_.discovery_server);
  }
  argv.insert(argv.end(), spec.extra.begin(), spec.extra.end());
  LaunchedService s;
  s.role = spec.role;
  s.log_path = log_dir_ + "/" + spec.role + "-" + std::to_string(services_.size()) + ".log";
  SpawnOptions o;
  o.argv = std::move(argv);
  o.workdir = ExecutableDir().string();
  o.stderr_path = s.log_path;
  const pid_t pid = Spawn(o);
  s.pid = pid;
  services_.push_back(s);
  return services_.back();
}

std::string ServiceLauncher::WaitReady(dds::Participant& participant,
                                       std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::set<pid_t> ready;
  while (true) {
    dds::NodeListOptions o;
    o.timeout = std::chrono::milliseconds(1000);
    o.settle = std::chrono::milliseconds(200);
    o.min_wait = std::chrono::milliseconds(200);
    for (const auto& n : dds::ListNodes(participant, o)) {
      if (n.state == "ready" && n.compatible) ready.insert(static_cast<pid_t>(n.pid));
    }
    std::string missing;
    for (const auto& s : services_) {
      if (ready.count(s.pid) != 0) continue;
      int status = 0;
      const bool dead = waitpid(s.pid, &status, WNOHANG) == s.pid;
      missing += (missing.empty() ? "" : "; ") + std::string("hector-") + s.role + " (pid " +
                 std::to_string(s.pid) + (dead ? ", exited" : "") + ", log " + s.log_path + ")";
      if (dead) return "not ready: " + missing;
    }
    if (missing.empty()) return "";
    if (std::chrono::steady_clock::now() >= deadline) {
      return "not ready within " + std::to_string(timeout.count() / 1000) + " s: " + missing;
    }
  }
}

int ServiceLauncher::Stop() {
  int killed = 0;
  for (const auto& s : services_) kill(-s.pid, SIGINT);
  std::vector<pid_t> left;
  const auto grace_end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  bool clean = true;
  for (const auto& s : services_) {
    auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(
        grace_end - std::chrono::steady_clock::now());
    const auto status = ReapWithin(s.pid, std::max(remaining, std::chrono::milliseconds(0)));
    if (!status) {
      left.push_back(s.pid);
    } else if (!WIFEXITED(*status) || WEXITSTATUS(*status) != 0) {
      clean = false;
    }
  }
  for (pid_t p : left) {
    if (StopProcessGroup(p, std::chrono::seconds(2))) ++killed;
  }
  if (!services_.empty() && remove_logs_ && clean && left.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(log_dir_, ec);  // a clean run leaves nothing in /tmp
  }
  services_.clear();
  return killed;
}

}  // namespace hector::cli
