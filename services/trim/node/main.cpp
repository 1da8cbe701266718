// hector-trim: serves hector/v1/trim/request with the Bo 105 trim core. The aircraft travels as
// data: the request names it by {kind, name, sha256}; a missing document is fetched by hash from
// the document holder and cached (LRU, ModelCache), then parsed once per hash.
#include <map>
#include <memory>
#include <mutex>
#include <variant>

#include "hector/dds/model_store.hpp"
#include "hector/dds/service_main.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "trim_msgsPubSubTypes.h"
#include "trim_wire.hpp"

namespace hector {
namespace {

using AircraftPtr = std::shared_ptr<const trim::AircraftModel>;

/// Parsed aircraft models by document hash (bounded like the document cache).
dds::ParsedModelCache<trim::AircraftModel>::Parse ParseAircraft() {
  return [](const v1::ModelRef& ref, const dds::ModelDocument& doc) -> std::variant<AircraftPtr, Status> {
            auto loaded = trim::ParseAircraftModel(ref.name() + "@" + ref.sha256().substr(0, 12), doc.text);
            if (!loaded.aircraft) {
              std::string why;
              for (const auto& d : loaded.diagnostics) why += (why.empty() ? "" : "; ") + d.ToString();
              return Status{StatusCode::kBadRequest, "aircraft document does not load: " + why};
            }
            return std::make_shared<const trim::AircraftModel>(*loaded.aircraft);
          };
}

int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                                    v1::TrimReplyPubSubType>;
  dds::ServiceSpec spec;
  spec.role = "trim";
  spec.description = "hector trim service (Bo 105 blade-element rotor, 6-DOF trim)";
  spec.concurrent_requests = true;
  spec.make_servers = [](dds::Participant& participant, dds::WorkQueue& queue,
                         const std::string& instance) {
    auto cache = std::make_shared<dds::ParsedModelCache<trim::AircraftModel>>(participant, 32, ParseAircraft());
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kTrimRequest, dds::topics::kTrimReply, instance,
        [cache, pool = &queue.pool()](const v1::TrimRequest& request, v1::TrimReply& reply) -> Status {
          if (request.points().empty()) return {StatusCode::kOk, "ready"};
          auto got = request.aircraft().sha256().empty()
                         ? std::variant<AircraftPtr, Status>(
                               Status{StatusCode::kBadRequest,
                                      "the request names no aircraft (ModelRef.sha256 is empty)"})
                         : cache->Get(request.aircraft());
          if (auto* s = std::get_if<Status>(&got)) {
            reply.points().resize(request.points().size());
            for (auto& p : reply.points()) p.status(dds::ToWire(*s));
            return *s;
          }
          return trim::SolveTrimBatch(*std::get<AircraftPtr>(got),
                                      request, reply, pool);
        }));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
