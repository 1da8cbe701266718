#include "service_launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>
#include <stdexcept>
#include <thread>

#include "hector/common/paths.hpp"
#include "hector/dds/node_lister.hpp"

namespace hector::cli {

namespace {

bool Reap(pid_t pid, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (true) {
    int status = 0;
    pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno == ECHILD)) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

ServiceLauncher::ServiceLauncher(dds::CommonFlags flags, std::string log_dir)
    : flags_(std::move(flags)), log_dir_(std::move(log_dir)) {}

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
  argv.insert(argv.end(), spec.extra.begin(), spec.extra.end());
  LaunchedService s;
  s.role = spec.role;
  s.log_path = log_dir_ + "/" + spec.role + "-" + std::to_string(services_.size()) + ".log";
  const std::string workdir = ExecutableDir().string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start the " + spec.role + " service: fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    if (chdir(workdir.c_str()) != 0) _exit(127);
    const int in = open("/dev/null", O_RDONLY);
    const int out = open("/dev/null", O_WRONLY);
    const int err = open(s.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) _exit(127);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);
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
  for (const auto& s : services_) {
    auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(
        grace_end - std::chrono::steady_clock::now());
    if (!Reap(s.pid, std::max(remaining, std::chrono::milliseconds(0)))) left.push_back(s.pid);
  }
  for (pid_t p : left) kill(-p, SIGTERM);
  for (pid_t p : left) {
    if (!Reap(p, std::chrono::seconds(2))) {
      kill(-p, SIGKILL);
      Reap(p, std::chrono::seconds(2));
      ++killed;
    }
  }
  services_.clear();
  return killed;
}

}  // namespace hector::cli
