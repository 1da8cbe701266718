#pragma once
// One request from the CLI to a service role over DDS, shared by `hector trim|engine|emissions|
// equilibrium` without --in-process: this process holds the model documents the request names
// (ModelHolder; the service fetches them by hash — models travel as data), waits up to 5 s for a
// ready replica of the role in the flags' namespace, submits the request (one resend) and reports
// what went wrong with the command's name.
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

#include "commands.hpp"
#include "hector/common/identity.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"

namespace hector::cli {

struct ServiceCall {
  std::string command;        // for messages: "hector trim"
  std::string role;           // the service role: "trim"
  std::string executable;     // what to start when none is ready: "hector-trim"
  const char* request_topic = nullptr;
  const char* reply_topic = nullptr;
  double timeout_s = 30.0;    // reply timeout
};

/// Sends `request` through the service. `attach` adds the request's model documents to the
/// holder and sets their references in the request; `print` renders the reply and returns the
/// exit code. kExitTimeout when no replica is ready within 5 s or the reply times out,
/// kExitInvalid when the request failed without a reply.
template <class Req, class ReqPubSub, class Rep, class RepPubSub>
int CallService(const dds::CommonFlags& flags, const ServiceCall& call, Req request,
                const std::function<void(dds::ModelHolder&, Req&)>& attach,
                const std::function<int(const Rep&)>& print) {
  dds::Participant participant(dds::ToParticipantOptions(flags, "cli", MakeInstanceId("cli", "")));
  dds::WorkQueue queue;
  dds::ModelHolder holder(participant, queue, participant.options().instance_id);
  attach(holder, request);
  dds::ClientOptions o;
  o.role = call.role;
  o.request_topic = call.request_topic;
  o.reply_topic = call.reply_topic;
  o.timeout = std::chrono::milliseconds(static_cast<long>(call.timeout_s * 1000.0));
  o.max_attempts = 2;
  dds::RequestClient<Req, ReqPubSub, Rep, RepPubSub> client(participant, o);
  if (!client.WaitForReplicas(1, std::chrono::seconds(5))) {
    std::fprintf(stderr,
                 "%s: no %s service ready in namespace '%s' on domain %d within 5 s (start %s, or "
                 "use --in-process)\n",
                 call.command.c_str(), call.role.c_str(), flags.namespace_name.c_str(),
                 flags.domain_id, call.executable.c_str());
    queue.Stop();
    return kExitTimeout;
  }
  auto result = client.Submit(request).get();
  queue.Stop();
  if (!result.reply) {
    std::fprintf(stderr, "%s: %s\n", call.command.c_str(), result.status.message.c_str());
    return result.status.code == StatusCode::kTimeout ? kExitTimeout : kExitInvalid;
  }
  return print(*result.reply);
}

}  // namespace hector::cli
