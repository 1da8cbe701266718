#include "hector/dds/log_routing.hpp"

#include <spdlog/spdlog.h>

#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <mutex>

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {
class SpdlogConsumer final : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const char* category = entry.context.category ? entry.context.category : "";
    switch (entry.kind) {
      case fdds::Log::Kind::Error:
        spdlog::error("fastdds {}: {}", category, entry.message);
        break;
      case fdds::Log::Kind::Warning:
        // DDS Security: messages of a peer that arrive before its key tokens (during every
        // handshake, dozens per peer, harmless: reliable repair resends them) — debug only.
        if (entry.message == "No key material yet") {
          spdlog::debug("fastdds {}: {}", category, entry.message);
          break;
        }
        spdlog::warn("fastdds {}: {}", category, entry.message);
        break;
      default:
        spdlog::info("fastdds {}: {}", category, entry.message);
        break;
    }
  }
};
}  // namespace

void RouteMiddlewareLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    auto level = spdlog::get_level();
    fdds::Log::SetVerbosity(level <= spdlog::level::debug ? fdds::Log::Kind::Info
                                                          : fdds::Log::Kind::Warning);
  });
}

void FlushMiddlewareLog() { fdds::Log::Flush(); }

}  // namespace hector::dds
