// hector-engine: serves hector/v1/engine/request. Until the engine physics lands every point is
// answered kUnavailable "model not implemented"; an empty batch is a readiness ping (kOk).
#include "engine_msgsPubSubTypes.h"
#include "hector/dds/service_main.hpp"

namespace hector {
namespace {
int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::EngineRequest, v1::EngineRequestPubSubType, v1::EngineReply,
                                    v1::EngineReplyPubSubType>;
  dds::ServiceSpec spec;
  spec.role = "engine";
  spec.description = "hector engine service";
  spec.make_servers = [](dds::Participant& participant, dds::WorkQueue& queue,
                         const std::string& instance) {
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kEngineRequest, dds::topics::kEngineReply, instance,
        dds::MakeNotImplementedHandler<v1::EngineRequest, v1::EngineReply>("engine")));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}
}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
