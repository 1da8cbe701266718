// hector-emissions: serves hector/v1/emissions/request with the stirred-reactor chain of the
// emissions core. The combustor travels as data: the request names the resolved combustor model
// (combustor + calibration + thermo text, hector.doc.ResolvedCombustor) by {kind, name, sha256};
// a missing document is fetched by hash from the document holder and cached (LRU, ModelCache),
// then parsed once per hash. An empty batch is a readiness ping (kOk).
// It also serves hector/v1/equilibrium/request (chemical equilibrium of a fuel with dry air): the
// thermo data travel the same way, as a document of kind "thermo" named by its hash.
#include <map>
#include <memory>
#include <mutex>
#include <variant>

#include "emissions_msgsPubSubTypes.h"
#include "emissions_wire.hpp"
#include "equilibrium_wire.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/service_main.hpp"
#include "hector/emissions/combustor_loader.hpp"

namespace hector {
namespace {

using CombustorPtr = std::shared_ptr<const emissions::CombustorModel>;

/// Parsed combustor models by document hash (bounded like the document cache).
using CombustorCache = dds::ParsedModelCache<emissions::CombustorModel>;

dds::ParsedModelCache<emissions::CombustorModel>::Parse ParseCombustor() {
  return [](const v1::ModelRef& ref, const dds::ModelDocument& doc) -> std::variant<CombustorPtr, Status> {
            auto loaded =
                emissions::ParseResolvedCombustor(ref.name() + "@" + ref.sha256().substr(0, 12), doc.text);
            if (!loaded.ok()) {
              std::string why;
              for (const auto& d : loaded.diagnostics) why += (why.empty() ? "" : "; ") + d.ToString();
              return Status{StatusCode::kBadRequest, "combustor model does not load: " + why};
            }
            return std::make_shared<const emissions::CombustorModel>(*loaded.model);
          };
}

using ThermoPtr = std::shared_ptr<const emissions::ThermoDatabase>;

/// Thermo data by hash: the reference is checked before the cache is asked.
class ThermoCache {
 public:
  explicit ThermoCache(dds::Participant& participant)
      : parsed_(participant, 8,
                [](const v1::ModelRef& ref, const dds::ModelDocument& doc) -> std::variant<ThermoPtr, Status> {
                  try {
                    return std::make_shared<const emissions::ThermoDatabase>(emissions::ThermoDatabase::Parse(
                        doc.text, ref.name() + "@" + ref.sha256().substr(0, 12)));
                  } catch (const std::exception& e) {
                    return Status{StatusCode::kBadRequest, std::string("thermo data do not parse: ") + e.what()};
                  }
                }) {}
  std::variant<ThermoPtr, Status> Get(const v1::ModelRef& ref) {
    if (ref.sha256().empty()) {
      return Status{StatusCode::kBadRequest,
                    "the request names no thermo data (ModelRef.sha256 is empty)"};
    }
    if (ref.kind() != "thermo") {
      return Status{StatusCode::kBadRequest,
                    "the thermo model reference has kind '" + ref.kind() + "' (expected 'thermo')"};
    }
    return parsed_.Get(ref);
  }

 private:
  dds::ParsedModelCache<emissions::ThermoDatabase> parsed_;
};

int Main(int argc, char** argv) {
  using EquilibriumServer =
      dds::RequestServer<v1::EquilibriumRequest, v1::EquilibriumRequestPubSubType,
                         v1::EquilibriumReply, v1::EquilibriumReplyPubSubType>;
  using Server = dds::RequestServer<v1::EmissionsRequest, v1::EmissionsRequestPubSubType,
                                    v1::EmissionsReply, v1::EmissionsReplyPubSubType>;
  dds::ServiceSpec spec;
  spec.role = "emissions";
  spec.description =
      "hector emissions service (four-zone stirred-reactor chain, NOx kinetics; equilibrium)";
  spec.concurrent_requests = true;
  spec.make_servers = [](dds::Participant& participant, dds::WorkQueue& queue,
                         const std::string& instance) {
    auto cache = std::make_shared<CombustorCache>(participant, 32, ParseCombustor());
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    servers.push_back(std::make_unique<Server>(
        participant, queue, dds::topics::kEmissionsRequest, dds::topics::kEmissionsReply, instance,
        [cache, pool = &queue.pool()](const v1::EmissionsRequest& request, v1::EmissionsReply& reply) -> Status {
          if (request.points().empty()) return {StatusCode::kOk, "ready"};
          auto got = request.combustor().sha256().empty()
                         ? std::variant<CombustorPtr, Status>(Status{
                               StatusCode::kBadRequest,
                               "the request names no combustor model (ModelRef.sha256 is empty)"})
                         : cache->Get(request.combustor());
          if (auto* s = std::get_if<Status>(&got)) {
            reply.points().resize(request.points().size());
            for (auto& p : reply.points()) p.status(dds::ToWire(*s));
            return *s;
          }
          return emissions::SolveEmissionsBatch(*std::get<CombustorPtr>(got), request, reply, pool);
        }));
    auto thermo = std::make_shared<ThermoCache>(participant);
    servers.push_back(std::make_unique<EquilibriumServer>(
        participant, queue, dds::topics::kEquilibriumRequest, dds::topics::kEquilibriumReply,
        instance,
        [thermo](const v1::EquilibriumRequest& request, v1::EquilibriumReply& reply) -> Status {
          if (request.points().empty()) return {StatusCode::kOk, "ready"};
          auto got = thermo->Get(request.thermo());
          if (auto* s = std::get_if<Status>(&got)) {
            reply.points().resize(request.points().size());
            for (auto& p : reply.points()) p.status(dds::ToWire(*s));
            return *s;
          }
          return emissions::SolveEquilibriumBatch(*std::get<ThermoPtr>(got), request, reply);
        }));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
