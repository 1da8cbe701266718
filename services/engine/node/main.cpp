// hector-engine: serves hector/v1/engine/request (operating points) and
// hector/v1/engine/rating/request (power available at a rating) with the turboshaft engine core. The engine
// travels as data: the request names it by {kind, name, sha256} of its resolved text (document +
// calibration + maps in one text); a missing text is fetched by hash from the document holder and
// cached (LRU, ModelCache), then parsed and designed once per hash.
#include <map>
#include <memory>
#include <variant>

#include "engine_msgsPubSubTypes.h"
#include "engine_wire.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/service_main.hpp"
#include "hector/engine/engine_loader.hpp"

namespace hector {
namespace {

using EnginePtr = std::shared_ptr<const engine::EngineModel>;

/// Designed engine models by document hash (bounded like the document cache).
using EngineCache = dds::ParsedModelCache<engine::EngineModel>;

dds::ParsedModelCache<engine::EngineModel>::Parse ParseEngine() {
  return [](const v1::ModelRef& ref, const dds::ModelDocument& doc) -> std::variant<EnginePtr, Status> {
            auto loaded = engine::ParseEngineModel(ref.name() + "@" + ref.sha256().substr(0, 12), doc.text);
            if (!loaded.engine) {
              std::string why;
              for (const auto& d : loaded.diagnostics) why += (why.empty() ? "" : "; ") + d.ToString();
              return Status{StatusCode::kBadRequest, "engine document does not load: " + why};
            }
            return std::make_shared<const engine::EngineModel>(std::move(*loaded.engine));
          };
}

template <class Reply>
EnginePtr EngineFor(EngineCache& cache, const v1::ModelRef& ref, std::size_t points, Reply& reply,
                    Status& status) {
  auto got = ref.sha256().empty()
                 ? std::variant<EnginePtr, Status>(Status{
                       StatusCode::kBadRequest, "the request names no engine (ModelRef.sha256 is empty)"})
                 : cache.Get(ref);
  if (auto* s = std::get_if<Status>(&got)) {
    reply.points().resize(points);
    for (auto& p : reply.points()) p.status(dds::ToWire(*s));
    status = *s;
    return nullptr;
  }
  return std::get<EnginePtr>(got);
}

int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::EngineRequest, v1::EngineRequestPubSubType, v1::EngineReply,
                                    v1::EngineReplyPubSubType>;
  using RatingServer =
      dds::RequestServer<v1::EngineRatingRequest, v1::EngineRatingRequestPubSubType,
                         v1::EngineRatingReply, v1::EngineRatingReplyPubSubType>;
  dds::ServiceSpec spec;
  spec.role = "engine";
  spec.description = "hector engine service (turboshaft gas path with component maps)";
  spec.concurrent_requests = true;
  spec.make_servers = [](dds::Participant& participant, dds::WorkQueue& queue,
                         const std::string& instance) {
    auto cache = std::make_shared<EngineCache>(participant, 32, ParseEngine());
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kEngineRequest, dds::topics::kEngineReply, instance,
        [cache, pool = &queue.pool()](const v1::EngineRequest& request, v1::EngineReply& reply) -> Status {
          if (request.points().empty()) return {StatusCode::kOk, "ready"};
          Status status;
          const auto engine = EngineFor(*cache, request.engine(), request.points().size(), reply, status);
          return engine ? engine::SolveEngineBatch(*engine, request, reply, pool) : status;
        }));
    servers.push_back(std::make_unique<RatingServer>(
        participant, queue, dds::topics::kEngineRatingRequest, dds::topics::kEngineRatingReply,
        instance,
        [cache, pool = &queue.pool()](const v1::EngineRatingRequest& request, v1::EngineRatingReply& reply) -> Status {
          if (request.points().empty()) return {StatusCode::kOk, "ready"};
          Status status;
          const auto engine = EngineFor(*cache, request.engine(), request.points().size(), reply, status);
          return engine ? engine::SolveRatingBatch(*engine, request, reply, pool) : status;
        }));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
