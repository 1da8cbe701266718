#include "orchestrator_session.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>

#include <chrono>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <thread>

#include "hector/common/identity.hpp"
#include "hector/common/sha256.hpp"
#include "hector/dds/node_lister.hpp"
#include "commands.hpp"
#include "hector/client/job_client.hpp"

namespace hector::cli {

namespace {

/// Roles with at least one ready, compatible node in the participant's namespace. A partial set
/// (some hector nodes found, a wanted role not yet) keeps listing until `partial_wait`: behind a
/// discovery server, participants arrive in batches and the first stable picture can lack one.
std::set<std::string> ReadyRoles(dds::Participant& participant, std::chrono::milliseconds wait,
                                 const std::vector<std::string>& wanted,
                                 std::chrono::milliseconds partial_wait) {
  const auto deadline = std::chrono::steady_clock::now() + partial_wait;
  dds::NodeListOptions o;
  o.timeout = wait;
  std::set<std::string> roles;
  while (true) {
    const auto nodes = dds::ListNodes(participant, o);
    for (const auto& n : nodes) {
      if (n.state == "ready" && n.compatible && !n.stale) roles.insert(n.role);
    }
    const bool all = std::all_of(wanted.begin(), wanted.end(),
                                 [&](const std::string& r) { return roles.count(r) != 0; });
    if (all || nodes.empty() || std::chrono::steady_clock::now() >= deadline) return roles;
    o.timeout = std::chrono::milliseconds(1000);
  }
}

}  // namespace

bool StderrIsTerminal() {
  static const bool tty = isatty(fileno(stderr)) != 0;
  return tty;
}

void ProgressLine(const std::string& tool, bool quiet, const std::string& text) {
  if (quiet) return;
  if (StderrIsTerminal()) {
    std::fprintf(stderr, "\r\033[K%s: %s", tool.c_str(), text.c_str());
  } else {
    static std::string last_key;
    std::string key = text.substr(0, text.find(" segment "));
    key = key.substr(0, key.find(" points "));
    if (key == last_key) return;
    last_key = key;
    std::fprintf(stderr, "%s: %s\n", tool.c_str(), text.c_str());
  }
  std::fflush(stderr);
}

int ServiceSession::Close() {
  participant.reset();
  if (!launcher) return 0;
  const int killed = launcher->Stop();
  launcher.reset();
  return killed;
}

ServiceSession OpenServices(const std::string& mode, int replicas, const dds::CommonFlags& flags,
                            const std::string& run_id, const std::vector<std::string>& roles,
                            const ProgressFn& progress) {
  ServiceSession s;
  s.use = flags;
  auto make_participant = [&] {
    s.participant = std::make_unique<dds::Participant>(
        dds::ToParticipantOptions(s.use, "cli", MakeInstanceId("cli", "")));
  };
  bool start_private = mode == "private";
  if (mode != "private") {
    make_participant();
    // DDS Security: every peer is authenticated (a PKI-DH handshake) before it appears — peers
    // one by one up to ~1.7 s apart for four services on two quiet cores, several seconds more
    // on a loaded machine (docs/security.md). The wait ends as soon as every role is ready;
    // `existing` (the user says they run) waits longer for the last than `auto`, which would
    // rather start its own.
    const bool secure = !s.use.identity.empty();
    const bool existing = mode == "existing";
    // On a secure bus, `existing` lists in three rounds of 10 s, each (after the first) from a new
    // participant (docs/security.md, quirk 8): a clean-clone suite's CLI saw three of four
    // services for 30 s, all four ready for 20 s; a new participant is discovered and
    // authenticated afresh (Fast DDS 2.9's handshake resends are a fixed number).
    const int rounds = existing && secure ? 3 : 1;
    const auto round_wait =
        std::chrono::milliseconds(existing ? 10000 : (secure ? 10000 : 6000));
    std::set<std::string> ready;
    auto missing_roles = [&] {
      std::string missing;
      for (const auto& r : roles) {
        if (ready.count(r) == 0) missing += " hector-" + r;
      }
      return missing;
    };
    for (int round = 0; round < rounds; ++round) {
      if (round > 0) {
        std::fprintf(stderr, "hector: --services existing: not ready after %d s:%s; listing again from a new participant\n",
                     10 * round, missing_roles().c_str());
        make_participant();
      }
      ready = ReadyRoles(*s.participant, std::chrono::milliseconds(secure ? 8000 : 2000), roles, round_wait);
      if (missing_roles().empty()) break;
    }
    const std::string missing = missing_roles();
    if (!missing.empty()) {
      if (mode == "existing") {
        throw std::runtime_error("--services existing: not ready and compatible in namespace '" +
                                 s.use.namespace_name + "' on domain " +
                                 std::to_string(s.use.domain_id) + ":" + missing);
      }
      start_private = true;  // auto: never a mix
    }
  }
  if (start_private && !s.use.identity.empty()) {
    throw std::runtime_error("--services " + mode + ": with --identity (a secure profile) hector cannot start "
                             "services: each needs its own role identity; start them with --identity "
                             "<dir>/<role> (docs/security.md) and use --services existing");
  }
  if (start_private) {
    s.participant.reset();
    s.use.namespace_name = "run-" + run_id.substr(0, 8);
    char tmpl[] = "/tmp/hector-run-XXXXXX";
    const char* dir = mkdtemp(tmpl);
    if (dir == nullptr) throw std::runtime_error("cannot create a run log directory in /tmp");
    s.launcher = std::make_unique<ServiceLauncher>(s.use, dir, /*remove_logs=*/true);
    for (const auto& role : roles) {
      const int n = role == "orchestrator" ? 1 : std::max(1, replicas);
      for (int i = 0; i < n; ++i) {
        // A private orchestrator keeps its job store with the run's logs, not in the user's
        // state directory.
        std::vector<std::string> extra;
        if (role == "orchestrator") {
          extra = {"--state-dir", std::string(dir) + "/orchestrator-state-" + std::to_string(i),
                   "--expect-replicas", std::to_string(std::max(1, replicas))};
        }
        s.launcher->Start({role, extra});
      }
    }
    make_participant();
    if (progress) progress("starting private services in namespace " + s.use.namespace_name);
    auto why = s.launcher->WaitReady(*s.participant, std::chrono::seconds(10));
    if (!why.empty()) throw std::runtime_error("private services " + why);
  }
  return s;
}

std::string SubmitAndFetch(dds::Participant& participant, const doc::MissionBundle& bundle,
                           double timeout_s, const ProgressFn& progress) {
  client::JobClient jobs(participant);
  std::string bytes;
  bundle.SerializeToString(&bytes);
  // The bundle's run id is the submission id: a resent submit never starts a second job.
  const auto submitted = jobs.Submit(bytes, 0, bundle.options().run_id());
  if (progress) progress("job " + submitted.job + " " + submitted.state);
  InterruptWatch interrupt;
  auto final_status = jobs.Watch(
      submitted.job,
      [&](const client::JobEvent& e) {
        if (!progress || e.point) return;
        const auto& m = e.status.message;
        progress(m.empty() ? e.status.state : m.rfind(e.status.state, 0) == 0 ? m : e.status.state + " " + m);
      },
      [&] { return interrupt.requested(); },
      std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)));
  if (!final_status.terminal()) {
    // Ctrl-C (or SIGTERM): the job this command submitted is cancelled, not left running.
    jobs.Cancel(submitted.job);
    throw Interrupted("interrupted: job " + submitted.job + " cancelled");
  }
  if (!final_status.has_result) {
    throw std::runtime_error("job " + submitted.job + " " + final_status.state + ": " + final_status.message);
  }
  return jobs.Result(submitted.job);
}

// ------------------------------------------------------------------------------ interrupts
namespace {
std::atomic<int> g_interrupts{0};
extern "C" void OnInterrupt(int) { g_interrupts.fetch_add(1); }
}  // namespace

InterruptWatch::InterruptWatch() : before_(g_interrupts.load()) {
  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptWatch::~InterruptWatch() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

bool InterruptWatch::requested() const { return g_interrupts.load() != before_; }

}  // namespace hector::cli
