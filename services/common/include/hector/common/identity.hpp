#pragma once
#include <string>

namespace hector {

/// Host name of this machine.
std::string HostName();
/// instance_id = <role>-<host>-<pid>-<start time, ms since epoch, base 36>, or
/// <instance_name> when one is given (architecture §1, "Identity").
std::string MakeInstanceId(const std::string& role, const std::string& instance_name);
/// When this process started: wall-clock ms since the epoch, taken once (at the first call,
/// which hector executables make at start-up through their participant).
long long ProcessStartUnixMs();
/// A random RFC 4122 version-4 UUID (client_id, run_id).
std::string RandomUuid();

}  // namespace hector
