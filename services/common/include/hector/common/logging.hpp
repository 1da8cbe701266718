#pragma once
#include <string>

namespace hector {

/// Sets up the process logger: spdlog on stderr (stdout carries only data), each line tagged with
/// the instance id. `level` is trace|debug|info|warn|error|critical|off; throws ConfigError on an
/// unknown level.
void SetupLogging(const std::string& instance_id, const std::string& level);

/// Checks a --log-level value without changing anything.
bool IsValidLogLevel(const std::string& level);

}  // namespace hector
