// hector-emissions: serves hector/v1/emissions/request. Until the emissions physics lands every point is
// answered kUnavailable "model not implemented"; an empty batch is a readiness ping (kOk).
#include "emissions_msgsPubSubTypes.h"
#include "hector/dds/service_main.hpp"

namespace hector {
namespace {
int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::EmissionsRequest, v1::EmissionsRequestPubSubType, v1::EmissionsReply,
                                    v1::EmissionsReplyPubSubType>;
  dds::ServiceSpec spec;
  spec.role = "emissions";
  spec.description = "hector emissions service";
  spec.make_servers = [](dds::Participant& participant, dds::WorkQueue& queue,
                         const std::string& instance) {
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kEmissionsRequest, dds::topics::kEmissionsReply, instance,
        dds::MakeNotImplementedHandler<v1::EmissionsRequest, v1::EmissionsReply>("emissions")));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}
}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
