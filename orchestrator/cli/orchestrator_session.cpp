#include "orchestrator_session.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <thread>

#include "hector/common/identity.hpp"
#include "hector/common/sha256.hpp"
#include "hector/dds/node_lister.hpp"
#include "hector/dds/request_client.hpp"
#include "orchestrator_msgsPubSubTypes.h"

namespace hector::cli {

namespace {

using CommandClient =
    dds::RequestClient<v1::OrchestratorCommand, v1::OrchestratorCommandPubSubType,
                       v1::OrchestratorCommandReply, v1::OrchestratorCommandReplyPubSubType>;

/// Roles with at least one ready, compatible node in the participant's namespace.
std::set<std::string> ReadyRoles(dds::Participant& participant, std::chrono::milliseconds wait) {
  dds::NodeListOptions o;
  o.timeout = wait;
  std::set<std::string> roles;
  for (const auto& n : dds::ListNodes(participant, o)) {
    if (n.state == "ready" && n.compatible && !n.stale) roles.insert(n.role);
  }
  return roles;
}

v1::OrchestratorCommand Command(v1::CommandVerb verb, const std::string& run) {
  v1::OrchestratorCommand c;
  c.verb(verb);
  c.run(run);
  return c;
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
    auto ready = ReadyRoles(*s.participant, std::chrono::milliseconds(2000));
    std::string missing;
    for (const auto& r : roles) {
      if (ready.count(r) == 0) missing += " hector-" + r;
    }
    if (!missing.empty()) {
      if (mode == "existing") {
        throw std::runtime_error("--services existing: not ready and compatible in namespace '" +
                                 s.use.namespace_name + "' on domain " +
                                 std::to_string(s.use.domain_id) + ":" + missing);
      }
      start_private = true;  // auto: never a mix
    }
  }
  if (start_private) {
    s.participant.reset();
    s.use.namespace_name = "run-" + run_id.substr(0, 8);
    char tmpl[] = "/tmp/hector-run-XXXXXX";
    const char* dir = mkdtemp(tmpl);
    if (dir == nullptr) throw std::runtime_error("cannot create a run log directory in /tmp");
    s.launcher = std::make_unique<ServiceLauncher>(s.use, dir);
    for (const auto& role : roles) {
      const int n = role == "orchestrator" ? 1 : std::max(1, replicas);
      for (int i = 0; i < n; ++i) s.launcher->Start({role, {}});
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
  dds::ClientOptions o;
  o.role = "orchestrator";
  o.request_topic = dds::topics::kOrchestratorCommand;
  o.reply_topic = dds::topics::kOrchestratorCommandReply;
  o.run_id = bundle.options().run_id();
  o.timeout = std::chrono::seconds(20);
  o.max_attempts = 4;
  o.window = 8;
  CommandClient client(participant, o);
  if (!client.WaitForReplicas(1, std::chrono::seconds(10))) {
    throw std::runtime_error("no hector-orchestrator answered in namespace '" +
                             participant.options().namespace_name + "' within 10 s");
  }
  auto submit = Command(v1::kCommandSubmit, bundle.options().run_id());
  std::string bytes;
  bundle.SerializeToString(&bytes);
  submit.bundle().assign(bytes.begin(), bytes.end());
  auto submitted = client.Submit(std::move(submit)).get();
  if (!submitted.reply || !submitted.status.ok()) {
    throw std::runtime_error("submit failed: " + submitted.status.message);
  }
  const std::string run = submitted.reply->run();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  std::string state = submitted.reply->state();
  while (state == "queued" || state == "running") {
    if (std::chrono::steady_clock::now() > deadline) {
      client.Submit(Command(v1::kCommandCancel, run)).get();
      throw std::runtime_error("run " + run + " did not finish within --timeout " +
                               std::to_string(static_cast<int>(timeout_s)) + " s (cancelled)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    auto status = client.Submit(Command(v1::kCommandStatus, run)).get();
    if (!status.reply) throw std::runtime_error("status failed: " + status.status.message);
    state = status.reply->state();
    const std::string& message = status.status.message;
    if (progress) {
      progress(message.empty()                ? state
               : message.rfind(state, 0) == 0 ? message
                                              : state + " " + message);
    }
  }
  if (state != "done") {
    auto status = client.Submit(Command(v1::kCommandStatus, run)).get();
    throw std::runtime_error("run " + run + " " + state + ": " + status.status.message);
  }
  std::string result;
  std::string sha;
  std::uint32_t count = 1;
  for (std::uint32_t i = 0; i < count; ++i) {
    auto cmd = Command(v1::kCommandResults, run);
    cmd.chunk_index(i);
    auto chunk = client.Submit(std::move(cmd)).get();
    if (!chunk.reply || !chunk.status.ok()) {
      throw std::runtime_error("results chunk " + std::to_string(i) + ": " + chunk.status.message);
    }
    count = chunk.reply->chunk_count();
    sha = chunk.reply->result_sha256();
    result.append(chunk.reply->chunk().begin(), chunk.reply->chunk().end());
  }
  if (Sha256Hex(result) != sha) {
    throw std::runtime_error("the result of run " + run + " does not match its sha256 " + sha);
  }
  return result;
}

}  // namespace hector::cli
