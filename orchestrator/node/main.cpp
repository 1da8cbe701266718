// hector-orchestrator: serves hector/v1/orchestrator/command. Until the mission loop lands, a
// ping is answered kOk and every other verb kUnavailable "mission loop not implemented".
#include "hector/dds/service_main.hpp"
#include "orchestrator_msgsPubSubTypes.h"

namespace hector {
namespace {
int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::OrchestratorCommand, v1::OrchestratorCommandPubSubType,
                                    v1::OrchestratorCommandReply,
                                    v1::OrchestratorCommandReplyPubSubType>;
  dds::ServiceSpec spec;
  spec.role = "orchestrator";
  spec.description = "hector orchestrator (mission segments and the fuel-burn loop)";
  spec.make_servers = [](dds::Participant& participant, dds::WorkQueue& queue,
                         const std::string& instance) {
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kOrchestratorCommand,
        dds::topics::kOrchestratorCommandReply, instance,
        [](const v1::OrchestratorCommand& command, v1::OrchestratorCommandReply& reply) {
          reply.run(command.run());
          reply.chunk_count(0);
          if (command.verb() == v1::kCommandPing) return Status{StatusCode::kOk, "ready"};
          return Status{StatusCode::kUnavailable, "mission loop not implemented"};
        }));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}
}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
