// `hector launch FILE [--check] [--log-dir DIR]` (issue 16 item 1): starts the processes of a
// launch document (idl/hector/proto/launch.proto) on their hosts in order — the discovery server,
// the services, then the orchestrators — waits for each stage's readiness heartbeats, prints a
// table like `node list`, restarts what fails under the document's policy, and on Ctrl-C/SIGTERM
// stops everything in reverse order (SIGTERM, the process's grace period, SIGKILL) and cleans
// each host's Fast DDS shared memory.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/paths.hpp"
#include "hector/common/spawn.hpp"
#include "hector/config/document.hpp"
#include "hector/config/launch.hpp"
#include "hector/dds/node_lister.hpp"
#include "hector/dds/participant.hpp"
#include "hector/dds/shutdown.hpp"

namespace hector::cli {

namespace {

using Clock = std::chrono::steady_clock;
using config::LaunchPlan;
using config::LaunchPlanProcess;

std::string ShellLine(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : " ") + config::ShellQuote(w);
  return out;
}

const char* StageName(LaunchPlanProcess::Stage s) {
  switch (s) {
    case LaunchPlanProcess::Stage::kDiscoveryServer: return "discovery";
    case LaunchPlanProcess::Stage::kService: return "services";
    case LaunchPlanProcess::Stage::kOrchestrator: return "orchestrators";
  }
  return "?";
}

void PrintPlan(const LaunchPlan& plan) {
  std::printf("launch %s: domain %d, namespace %s, profile %s%s%s\n", plan.name.c_str(),
              plan.domain_id, plan.namespace_name.c_str(),
              plan.profile.empty() ? "(default localhost)" : plan.profile.c_str(),
              plan.discovery_server.empty() ? "" : ", discovery server ",
              plan.discovery_server.c_str());
  std::printf("restart %s (at most %d per process, back-off %.3g s doubling to %.3g s); ready "
              "within %.3g s\n",
              plan.restart_mode.c_str(), plan.max_restarts, plan.backoff_initial_s,
              plan.backoff_max_s, plan.ready_timeout_s);
  std::printf("%-3s %-13s %-12s %-16s %-30s %6s  %s\n", "#", "STAGE", "HOST", "ROLE", "INSTANCE",
              "GRACE", "COMMAND");
  int i = 0;
  for (const auto& p : plan.processes) {
    std::string env;
    for (const auto& [k, v] : p.environment) env += k + "=" + config::ShellQuote(v) + " ";
    std::printf("%-3d %-13s %-12s %-16s %-30s %5.3gs  %s%s\n", ++i, StageName(p.stage),
                p.host.c_str(), p.role.c_str(), p.instance.c_str(), p.grace_period_s, env.c_str(),
                ShellLine(p.argv).c_str());
  }
}

/// One planned process and its life under `hector launch`.
struct Running {
  const LaunchPlanProcess* plan = nullptr;
  enum class State { kPending, kStarting, kReady, kBackoff, kExited, kFailed } state = State::kPending;
  pid_t pid = -1;               // the spawned child (the process itself through exec chains)
  long node_pid = 0;            // the pid its heartbeat reports (differs only over ssh)
  std::string node_host;
  int restarts = 0;
  Clock::time_point started{};
  Clock::time_point restart_at{};
  std::string last_exit;
  std::string log_path;
};

const char* StateText(Running::State s) {
  switch (s) {
    case Running::State::kPending: return "pending";
    case Running::State::kStarting: return "starting";
    case Running::State::kReady: return "ready";
    case Running::State::kBackoff: return "back-off";
    case Running::State::kExited: return "exited";
    case Running::State::kFailed: return "failed";
  }
  return "?";
}

class Launcher {
 public:
  Launcher(const LaunchPlan& plan, std::string log_dir, dds::ShutdownSignal& shutdown)
      : plan_(plan), log_dir_(std::move(log_dir)), shutdown_(shutdown) {
    for (const auto& p : plan_.processes) {
      Running r;
      r.plan = &p;
      r.log_path = log_dir_ + "/" + p.host + "-" + p.instance + ".log";
      running_.push_back(r);
    }
  }

  int Run() {
    const auto begin = Clock::now();
    int code = kExitOk;
    std::string why = DistributeIdentities();
    for (auto stage : {LaunchPlanProcess::Stage::kDiscoveryServer, LaunchPlanProcess::Stage::kService,
                       LaunchPlanProcess::Stage::kOrchestrator}) {
      if (!why.empty() || shutdown_.requested()) break;
      why = StartStage(stage);
      if (!why.empty() || shutdown_.requested()) break;
    }
    if (why.empty() && !shutdown_.requested()) {
      PrintTable();
      std::fprintf(stderr, "launch: %zu processes ready in %.2f s; logs in %s; Ctrl-C stops them\n",
                   running_.size(), std::chrono::duration<double>(Clock::now() - begin).count(),
                   log_dir_.c_str());
      why = Supervise();
    }
    if (!why.empty()) {
      std::fprintf(stderr, "launch: %s\n", why.c_str());
      code = kExitInvalid;
    } else if (shutdown_.signal_number() != 0) {
      std::fprintf(stderr, "launch: signal %d: stopping\n", shutdown_.signal_number());
    }
    const int failed = static_cast<int>(std::count_if(running_.begin(), running_.end(), [](const Running& r) {
      return r.state == Running::State::kFailed;
    }));
    const int unclean = StopAll() + failed;
    if (unclean > 0) {
      std::fprintf(stderr,
                   "launch: %d process(es) failed or did not stop cleanly (see above and their logs)\n",
                   unclean);
      if (code == kExitOk) code = kExitInvalid;
    }
    return code;
  }

 private:
  /// With a security directory: each ssh host gets the CA, the governance and the identity of
  /// each role it runs, at the same path (`scp -rp` keeps the key's mode 0600); local and
  /// prefixed hosts read the directory in place. Returns "" or why it failed.
  std::string DistributeIdentities() {
    if (plan_.security_dir.empty()) return "";
    for (const auto& host : plan_.hosts) {
      if (host.ssh.empty()) continue;
      std::vector<std::string> sources = {plan_.security_dir + "/ca",
                                          plan_.security_dir + "/governance.p7s"};
      for (const auto& p : plan_.processes) {
        if (p.host == host.name && !p.identity_dir.empty() &&
            std::find(sources.begin(), sources.end(), p.identity_dir) == sources.end()) {
          sources.push_back(p.identity_dir);
        }
      }
      if (sources.size() == 2) continue;
      std::vector<std::vector<std::string>> steps = {
          host.Wrap({"mkdir", "-p", "-m", "0700", plan_.security_dir})};
      std::vector<std::string> scp = {"scp", "-o", "BatchMode=yes", "-rpq"};
      scp.insert(scp.end(), sources.begin(), sources.end());
      scp.push_back(host.ssh + ":" + plan_.security_dir + "/");
      steps.push_back(scp);
      for (const auto& argv : steps) {
        SpawnOptions o;
        o.argv = argv;
        o.search_path = true;
        o.stderr_path = log_dir_ + "/" + host.name + "-identities.log";
        o.stop_with_parent = false;
        const auto status = ReapWithin(Spawn(o), std::chrono::seconds(60));
        if (!status || !WIFEXITED(*status) || WEXITSTATUS(*status) != 0) {
          return "cannot copy the identities to " + host.name + " (" + ShellLine(argv) + "): see " +
                 o.stderr_path;
        }
      }
      std::fprintf(stderr, "launch: identities copied to %s:%s\n", host.ssh.c_str(),
                   plan_.security_dir.c_str());
    }
    return "";
  }

  bool Spawned(const Running& r) const {
    return r.state == Running::State::kStarting || r.state == Running::State::kReady;
  }

  void SpawnOne(Running& r) {
    SpawnOptions o;
    o.argv = r.plan->argv;
    o.search_path = true;  // fast-discovery-server, ssh and prefixes come from PATH
    o.environment = r.plan->environment;
    o.stdout_path = r.log_path;
    o.stderr_path = r.log_path;
    r.pid = Spawn(o);
    r.state = Running::State::kStarting;
    r.started = Clock::now();
    r.node_pid = 0;
  }

  /// The bus participant of this command, created once the discovery server runs.
  dds::Participant& Bus() {
    if (!bus_) {
      dds::ParticipantOptions o;
      o.domain_id = plan_.domain_id;
      o.namespace_name = plan_.namespace_name;
      o.profile = plan_.profile;
      o.discovery_server = plan_.discovery_server;
      o.role = "cli";
      o.instance_id = MakeInstanceId("cli", "");
      o.monitor = true;  // SUPER_CLIENT behind a discovery server: sees every process
      if (!plan_.security_dir.empty()) {
        // A secured bus: the launcher only reads node status, so it takes the observer identity
        // (least privilege), or the operator's when the directory has no observer.
        const std::string observer = plan_.security_dir + "/observer";
        o.identity = std::filesystem::exists(observer) ? observer : plan_.security_dir + "/operator";
      }
      bus_ = std::make_unique<dds::Participant>(o);
    }
    return *bus_;
  }

  /// Marks processes ready from their heartbeats (instance name, and pid where it is ours).
  void PollReadiness(std::chrono::milliseconds wait) {
    dds::NodeListOptions o;
    o.timeout = wait;
    o.settle = std::chrono::milliseconds(200);
    o.min_wait = std::chrono::milliseconds(200);
    std::map<std::string, dds::NodeEntry> ready;
    for (auto& n : dds::ListNodes(Bus(), o)) {
      if (n.state == "ready" && n.compatible && !n.stale) ready[n.instance_id] = n;
    }
    for (auto& r : running_) {
      if (r.state != Running::State::kStarting || r.plan->role == "discovery-server") continue;
      auto it = ready.find(r.plan->instance);
      if (it == ready.end()) continue;
      // Through spawn and exec chains the heartbeat's pid is our child's own, except over ssh
      // (a remote pid): a heartbeat of a previous, killed incarnation must not count.
      const bool remote = !plan_.host(r.plan->host).ssh.empty();
      if (!remote && it->second.pid != r.pid) continue;
      r.state = Running::State::kReady;
      r.node_pid = it->second.pid;
      r.node_host = it->second.host;
      if (r.restarts > 0) {
        std::fprintf(stderr, "launch: %s on %s ready again (pid %ld, restart %d)\n",
                     r.plan->instance.c_str(), r.plan->host.c_str(), r.node_pid, r.restarts);
      }
    }
  }

  /// Reaps exited children; returns a message when one ended while it had to be running.
  void ReapExited() {
    for (auto& r : running_) {
      if (!Spawned(r) || r.pid <= 0) continue;
      int status = 0;
      if (waitpid(r.pid, &status, WNOHANG) != r.pid) continue;
      kill(-r.pid, SIGKILL);  // whatever it left in its process group
      r.last_exit = DescribeExitStatus(status);
      r.pid = -1;
      const bool failure = !WIFEXITED(status) || WEXITSTATUS(status) != 0;
      std::fprintf(stderr, "launch: %s on %s ended (%s; log %s)\n", r.plan->instance.c_str(),
                   r.plan->host.c_str(), r.last_exit.c_str(), r.log_path.c_str());
      const bool restart = plan_.restart_mode == "always" ||
                           (plan_.restart_mode == "on-failure" && failure);
      if (!restart) {
        r.state = failure ? Running::State::kFailed : Running::State::kExited;
        continue;
      }
      if (r.restarts >= plan_.max_restarts) {
        r.state = Running::State::kFailed;
        std::fprintf(stderr, "launch: %s: not restarted again (%d restarts, the policy's maximum)\n",
                     r.plan->instance.c_str(), r.restarts);
        continue;
      }
      // A killed process leaves its shared-memory segments on its host (fastdds-notes #16).
      if (!WIFEXITED(status)) CleanSharedMemory(plan_.host(r.plan->host));
      const double delay_s =
          std::min(plan_.backoff_max_s, plan_.backoff_initial_s * std::pow(2.0, r.restarts));
      r.state = Running::State::kBackoff;
      r.restart_at = Clock::now() + std::chrono::milliseconds(static_cast<long long>(delay_s * 1000));
      std::fprintf(stderr, "launch: restarting %s in %.3g s\n", r.plan->instance.c_str(), delay_s);
    }
  }

  void RestartDue() {
    for (auto& r : running_) {
      if (r.state != Running::State::kBackoff || Clock::now() < r.restart_at) continue;
      ++r.restarts;
      try {
        SpawnOne(r);
      } catch (const std::exception& e) {
        r.state = Running::State::kFailed;
        std::fprintf(stderr, "launch: %s\n", e.what());
      }
    }
  }

  std::string StartStage(LaunchPlanProcess::Stage stage) {
    bool any = false;
    for (auto& r : running_) {
      if (r.plan->stage != stage) continue;
      any = true;
      try {
        SpawnOne(r);
      } catch (const std::exception& e) {
        return e.what();
      }
    }
    if (!any) return "";
    const auto deadline =
        Clock::now() + std::chrono::milliseconds(static_cast<long long>(plan_.ready_timeout_s * 1000));
    while (!shutdown_.requested()) {
      for (auto& r : running_) {
        if (r.plan->stage != stage || !Spawned(r) || r.pid <= 0) continue;
        int status = 0;
        if (waitpid(r.pid, &status, WNOHANG) == r.pid) {
          r.pid = -1;
          r.state = Running::State::kFailed;
          return r.plan->instance + " on " + r.plan->host + " ended while starting (" +
                 DescribeExitStatus(status) + "); its log " + r.log_path + ":\n" + Tail(r.log_path);
        }
      }
      if (stage == LaunchPlanProcess::Stage::kDiscoveryServer) {
        // The server has no heartbeat: still alive after a short wait (checked on the next pass
        // of the loop above) is ready; it binds its port at once.
        if (!waited_server_) {
          waited_server_ = true;
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          continue;
        }
        for (auto& r : running_) {
          if (r.plan->stage == stage) r.state = Running::State::kReady;
        }
        std::fprintf(stderr, "launch: discovery server ready\n");
        return "";
      }
      PollReadiness(std::chrono::milliseconds(1000));
      std::string missing;
      for (const auto& r : running_) {
        if (r.plan->stage == stage && r.state != Running::State::kReady) {
          missing += (missing.empty() ? "" : ", ") + r.plan->instance + " on " + r.plan->host +
                     " (log " + r.log_path + ")";
        }
      }
      if (missing.empty()) {
        std::fprintf(stderr, "launch: %s ready\n", StageName(stage));
        return "";
      }
      if (Clock::now() >= deadline) {
        return std::string("not ready within ") + std::to_string(plan_.ready_timeout_s) +
               " s (ready_timeout_s): " + missing;
      }
    }
    return "";
  }

  std::string Supervise() {
    auto last_poll = Clock::now();
    while (!shutdown_.requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      ReapExited();
      RestartDue();
      const bool starting = std::any_of(running_.begin(), running_.end(), [](const Running& r) {
        return r.state == Running::State::kStarting;
      });
      if (starting && Clock::now() - last_poll > std::chrono::milliseconds(500)) {
        PollReadiness(std::chrono::milliseconds(600));
        last_poll = Clock::now();
        const bool all = std::all_of(running_.begin(), running_.end(), [](const Running& r) {
          return r.state != Running::State::kStarting;
        });
        if (all) PrintTable();
      }
      const bool alive = std::any_of(running_.begin(), running_.end(), [](const Running& r) {
        return r.state != Running::State::kFailed && r.state != Running::State::kExited;
      });
      if (!alive) return "every process has ended";
    }
    return "";
  }

  /// Returns how many processes did not end with exit 0 within their grace period.
  int StopAll() {
    int unclean = 0;
    bus_.reset();
    for (auto stage : {LaunchPlanProcess::Stage::kOrchestrator, LaunchPlanProcess::Stage::kService,
                       LaunchPlanProcess::Stage::kDiscoveryServer}) {
      // The stage's processes stop together, each within its own grace period.
      std::vector<Running*> stopping;
      for (auto& r : running_) {
        if (r.plan->stage != stage || r.pid <= 0) continue;
        const auto& host = plan_.host(r.plan->host);
        if (!host.ssh.empty() && r.node_pid > 0) {
          // Over ssh the local child is the ssh client: signal the remote process itself.
          SpawnOptions o;
          o.argv = host.Wrap({"kill", "-TERM", std::to_string(r.node_pid)});
          o.search_path = true;
          try {
            ReapWithin(Spawn(o), std::chrono::seconds(10));
          } catch (const std::exception& e) {
            std::fprintf(stderr, "launch: %s\n", e.what());
          }
        }
        kill(-r.pid, r.plan->stop_signal);
        stopping.push_back(&r);
      }
      const auto start = Clock::now();
      for (auto* r : stopping) {
        const auto grace = std::chrono::milliseconds(static_cast<long long>(r->plan->grace_period_s * 1000));
        const auto left = std::max(std::chrono::milliseconds(0),
                                   std::chrono::duration_cast<std::chrono::milliseconds>(start + grace - Clock::now()));
        if (auto status = ReapWithin(r->pid, left)) {
          kill(-r->pid, SIGKILL);
          r->last_exit = DescribeExitStatus(*status);
          if (!WIFEXITED(*status) || WEXITSTATUS(*status) != 0) ++unclean;
        } else {
          ++unclean;
          StopProcessGroup(r->pid, std::chrono::milliseconds(0));
          r->last_exit = "SIGKILL after its grace period";
        }
        std::fprintf(stderr, "launch: stopped %s on %s (%s)\n", r->plan->instance.c_str(),
                     r->plan->host.c_str(), r->last_exit.c_str());
        r->pid = -1;
        r->state = Running::State::kExited;
      }
    }
    for (const auto& h : plan_.hosts) CleanSharedMemory(h, /*final=*/true);
    return unclean;
  }

  /// `fastdds shm clean` on the host (it leaves the segments of live processes alone). When
  /// every process of the launch on the host has stopped (`final`), also the port files of the
  /// launch's domain that have no listener lock (`_el`): a process that sent to a port and was
  /// SIGKILLed keeps it referenced, so the port outlives its listener and `shm clean` (which
  /// judges ports by that lock) leaves it (measured with Fast DDS 2.9.1).
  void CleanSharedMemory(const config::LaunchHostPlan& host, bool final = false) {
    SpawnOptions o;
    std::string script = "fastdds shm clean";
    if (final) {
      const int first = 7400 + 250 * plan_.domain_id;
      script += "; cd /dev/shm && for f in fastrtps_port*; do n=${f#fastrtps_port}; "
                "case $n in *[!0-9]*|'') continue;; esac; "
                "if [ \"$n\" -ge " + std::to_string(first) + " ] && [ \"$n\" -le " +
                std::to_string(first + 249) + " ] && [ ! -e \"${f}_el\" ]; then "
                "rm -f \"$f\" \"sem.${f}_mutex\" && echo \"orphan port $n removed\"; fi; done";
    }
    o.argv = host.Wrap({"sh", "-c", script});
    o.search_path = true;
    o.stdout_path = log_dir_ + "/" + host.name + "-shm-clean.log";
    o.stderr_path = o.stdout_path;
    o.stop_with_parent = false;
    try {
      if (!ReapWithin(Spawn(o), std::chrono::seconds(20))) {
        std::fprintf(stderr, "launch: fastdds shm clean on %s did not finish within 20 s\n",
                     host.name.c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "launch: shared memory of %s not cleaned: %s\n", host.name.c_str(), e.what());
    }
  }

  void PrintTable() {
    std::printf("%-30s %-16s %-12s %-16s %8s %-9s %8s  %s\n", "INSTANCE", "ROLE", "HOST",
                "NODE HOST", "PID", "STATE", "RESTARTS", "LAST EXIT");
    for (const auto& r : running_) {
      const long pid = r.node_pid > 0 ? r.node_pid : static_cast<long>(r.pid);
      std::printf("%-30s %-16s %-12s %-16s %8ld %-9s %8d  %s\n", r.plan->instance.c_str(),
                  r.plan->role.c_str(), r.plan->host.c_str(),
                  r.node_host.empty() ? "-" : r.node_host.c_str(), pid, StateText(r.state),
                  r.restarts, r.last_exit.empty() ? "-" : r.last_exit.c_str());
    }
    std::fflush(stdout);
  }

  static std::string Tail(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "r");
    if (f == nullptr) return "(no log)";
    std::string text;
    char buf[4096];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
    if (text.size() > 2000) text = "…" + text.substr(text.size() - 2000);
    return text;
  }

  const LaunchPlan& plan_;
  std::string log_dir_;
  dds::ShutdownSignal& shutdown_;
  std::vector<Running> running_;
  std::unique_ptr<dds::Participant> bus_;
  bool waited_server_ = false;
};

std::string DefaultLogDir(const std::string& name) {
  const char* state = std::getenv("XDG_STATE_HOME");
  const char* home = std::getenv("HOME");
  std::filesystem::path base = state != nullptr && *state != '\0' ? std::filesystem::path(state)
                               : home != nullptr ? std::filesystem::path(home) / ".local" / "state"
                                                 : std::filesystem::path("/tmp");
  return (base / "hector" / "launch" / name).string();
}

}  // namespace

void AddLaunchCommand(CLI::App& app, std::function<int()>& run) {
  struct Args {
    std::string file;
    bool check = false;
    std::string log_dir;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "launch", "start the processes of a launch document on their hosts, restart what fails, "
                "stop them all on Ctrl-C (--check: validate and print the plan only)");
  cmd->add_option("FILE", args->file, "launch document (hector.doc.Launch)")->required();
  cmd->add_flag("--check", args->check, "validate and print the plan; start nothing");
  cmd->add_option("--log-dir", args->log_dir,
                  "each process's output (default $XDG_STATE_HOME/hector/launch/<name>)");
  cmd->callback([&run, args] {
    run = [args] {
      auto doc = config::LoadDocument(args->file, std::string("hector.doc.Launch"));
      for (const auto& d : doc.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
      if (!doc.ok()) return kExitInvalid;
      const auto& launch = dynamic_cast<const doc::Launch&>(*doc.message);
      const auto plan = config::PlanLaunch(
          launch, std::filesystem::path(args->file).parent_path().string(), ExecutableDir().string());
      if (args->check) {
        PrintPlan(plan);
        return kExitOk;
      }
      dds::ShutdownSignal shutdown;  // before any thread: every later thread inherits the mask
      const std::string log_dir = args->log_dir.empty() ? DefaultLogDir(plan.name) : args->log_dir;
      std::error_code ec;
      std::filesystem::create_directories(log_dir, ec);
      if (ec) throw std::runtime_error("cannot create the log directory " + log_dir + ": " + ec.message());
      PrintPlan(plan);
      std::fflush(stdout);
      Launcher launcher(plan, log_dir, shutdown);
      return launcher.Run();
    };
  });
}

}  // namespace hector::cli
