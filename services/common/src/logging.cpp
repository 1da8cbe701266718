#include "hector/common/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "hector/common/errors.hpp"

namespace hector {

bool IsValidLogLevel(const std::string& level) {
  return spdlog::level::from_str(level) != spdlog::level::off || level == "off";
}

void SetupLogging(const std::string& instance_id, const std::string& level) {
  if (!IsValidLogLevel(level)) {
    throw ConfigError({"--log-level"}, "log-level", level,
                      "one of trace, debug, info, warn, error, critical, off");
  }
  spdlog::drop("hector");  // a second call (a service that resolves its identity late) replaces it
  auto logger = spdlog::stderr_color_mt("hector");
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ [" + instance_id + "] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

}  // namespace hector
