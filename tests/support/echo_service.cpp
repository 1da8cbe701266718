// hector-test-echo: a test-only service (not installed) on hector/v1/test/echo/{request,reply}
// with the TrimRequest/TrimReply types. Its reply is a function of the request payload and id:
//   point i: airspeed_m_per_s = request airspeed, total_power_W = 2 * airspeed + request_id,
//            iterations = i, status kOk.
// With `aircraft.sha256` set it fetches that model by hash (cached) and puts the document's
// length in every point's `flags` and its name in the reply message.
// Test flags: --test-delay-max-ms D (uniform random delay per request), --test-delay-ms D (a
// fixed delay per request), --test-drop-request K (never answer request id K, on any attempt),
// --test-drop-first-attempt K (drop attempt 0 of request id K, answer its resends), --test-crash-after N (SIGKILL itself when a
// request arrives after N answered ones).
#include <signal.h>

#include <chrono>
#include <random>
#include <thread>
#include <variant>

#include "hector/dds/model_store.hpp"
#include "hector/dds/service_main.hpp"
#include "trim_msgsPubSubTypes.h"

namespace hector {
namespace {

struct EchoFlags {
  int delay_max_ms = 0;
  int delay_ms = 0;
  long long drop_request = -1;
  long long drop_first_attempt = -1;
  long long crash_after = -1;
};

int Main(int argc, char** argv) {
  using Server = dds::RequestServer<v1::TrimRequest, v1::TrimRequestPubSubType, v1::TrimReply,
                                    v1::TrimReplyPubSubType>;
  auto flags = std::make_shared<EchoFlags>();
  dds::ServiceSpec spec;
  spec.role = "echo";
  spec.description = "hector test echo service (not shipped)";
  spec.add_flags = [flags](CLI::App& app) {
    app.add_option("--test-delay-max-ms", flags->delay_max_ms, "random delay per request");
    app.add_option("--test-delay-ms", flags->delay_ms, "fixed delay per request");
    app.add_option("--test-drop-request", flags->drop_request, "never answer this request id");
    app.add_option("--test-drop-first-attempt", flags->drop_first_attempt,
                   "drop the first attempt of this request id (answer its resends)");
    app.add_option("--test-crash-after", flags->crash_after,
                   "SIGKILL itself on the request after N answered");
  };
  spec.make_servers = [flags](dds::Participant& participant, dds::WorkQueue& queue,
                              const std::string& instance) {
    auto cache = std::make_shared<dds::ModelCache>(participant);
    auto rng = std::make_shared<std::mt19937>(std::hash<std::string>{}(instance));
    auto served = std::make_shared<long long>(0);
    std::vector<std::unique_ptr<dds::ServerBase>> servers;
    auto server = std::make_unique<Server>(
        participant, queue, "hector/v1/test/echo/request", "hector/v1/test/echo/reply", instance,
        [flags, cache, rng, served](const v1::TrimRequest& req, v1::TrimReply& reply) -> Status {
          if (req.points().empty()) return {StatusCode::kOk, "ready"};
          auto id = static_cast<long long>(req.header().request_id());
          if (flags->crash_after >= 0 && *served >= flags->crash_after) raise(SIGKILL);
          if (flags->delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(flags->delay_ms));
          if (flags->delay_max_ms > 0) {
            std::uniform_int_distribution<int> d(0, flags->delay_max_ms);
            std::this_thread::sleep_for(std::chrono::milliseconds(d(*rng)));
          }
          std::uint32_t model_len = 0;
          std::string message = "echo";
          if (!req.aircraft().sha256().empty()) {
            auto got = cache->Get(req.aircraft());
            if (auto* s = std::get_if<Status>(&got)) return *s;
            auto doc = std::get<std::shared_ptr<const dds::ModelDocument>>(got);
            model_len = static_cast<std::uint32_t>(doc->text.size());
            message = "model " + doc->name + " (" + std::to_string(cache->fetches()) +
                      " fetch(es), " + std::to_string(cache->hits()) + " hit(s))";
          }
          reply.points().resize(req.points().size());
          for (std::size_t i = 0; i < req.points().size(); ++i) {
            auto& p = reply.points()[i];
            p.airspeed_m_per_s(req.points()[i].airspeed_m_per_s());
            p.total_power_W(2.0 * req.points()[i].airspeed_m_per_s() + static_cast<double>(id));
            p.iterations(static_cast<std::uint32_t>(i));
            p.flags(model_len);
            p.status(dds::ToWire(Status{StatusCode::kOk, ""}));
          }
          ++*served;
          return {StatusCode::kOk, message};
        });
    server->SetIntakeFilter([flags](const v1::TrimRequest& req) {
      const auto id = static_cast<long long>(req.header().request_id());
      if (id == flags->drop_first_attempt && req.header().attempt() == 0) return false;
      return id != flags->drop_request;
    });
    servers.push_back(std::move(server));
    return servers;
  };
  return dds::RunService(argc, argv, spec);
}

}  // namespace
}  // namespace hector

int main(int argc, char** argv) { return hector::Main(argc, argv); }
