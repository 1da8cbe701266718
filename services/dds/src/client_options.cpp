#include "hector/common/errors.hpp"
#include "hector/dds/request_client.hpp"

namespace hector::dds {

void ClientOptions::Validate() const {
  if (window < 1 || window > 256) {
    throw ConfigError({"client"}, "window", std::to_string(window),
                      "1 <= window <= 256 (the rpc history depth)");
  }
  if (max_attempts < 1) {
    throw ConfigError({"client"}, "max_attempts", std::to_string(max_attempts), "max_attempts >= 1");
  }
  if (timeout.count() <= 0) {
    throw ConfigError({"client"}, "timeout_ms", std::to_string(timeout.count()), "timeout > 0");
  }
  if (attempt_timeout.count() < 0 || min_attempt_timeout.count() <= 0) {
    throw ConfigError({"client"}, "attempt_timeout_ms", std::to_string(attempt_timeout.count()),
                      "attempt_timeout >= 0 (0 = adaptive) and min_attempt_timeout > 0");
  }
  if (role.empty() || request_topic.empty() || reply_topic.empty()) {
    throw ConfigError({"client"}, "role/topics", role, "role and both topic names must be set");
  }
}

}  // namespace hector::dds
