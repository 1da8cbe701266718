// hector-trim: serves hector/v1/trim/request. Until the trim physics lands every point is
// answered kUnavailable "model not implemented"; an empty batch is a readiness ping (kOk).
#include "trim_msgsPubSubTypes.h"
#include "hector/dds/service_main.hpp"

namespace hector {
namespace {
int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                                    v1::TrimReplyPubSubType>;
  dds::ServiceSpec spec;
  spec.role = "trim";
  spec.description = "hector trim service";
  spec.make_servers = [](dds::Participant& participant, dds::WorkQueue& queue,
                         const std::string& instance) {
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kTrimRequest, dds::topics::kTrimReply, instance,
        dds::MakeNotImplementedHandler<v1::TrimRequest, v1::TrimReply>("trim")));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}
}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
