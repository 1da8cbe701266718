#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hector {

/// Reply and per-point status codes (architecture §1); mirrors hector::v1::StatusCode on the wire.
enum class StatusCode : std::uint8_t {
  kOk,
  kBadRequest,
  kUnknownModel,
  kIncompatible,
  kUnavailable,
  kNoConvergence,
  kInfeasible,
  kFailed,
  kShuttingDown,
  kTimeout,
};
inline constexpr int kStatusCodeCount = 10;

std::string_view ToString(StatusCode code);
std::optional<StatusCode> StatusCodeFromString(std::string_view name);

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;
  bool ok() const { return code == StatusCode::kOk; }
  friend bool operator==(const Status&, const Status&) = default;
};

/// Addressed request header (architecture §1). timeout_ms is relative.
struct RequestHeader {
  std::string run_id;
  std::string client_id;
  std::uint64_t request_id = 0;
  std::uint32_t attempt = 0;
  std::string target_instance;
  std::uint32_t timeout_ms = 0;
  friend bool operator==(const RequestHeader&, const RequestHeader&) = default;
};

struct ReplyHeader {
  RequestHeader request;
  std::string server_instance;
  friend bool operator==(const ReplyHeader&, const ReplyHeader&) = default;
};

/// True when a replica named `instance` must serve this request (empty target = anyone).
bool IsAddressedTo(const RequestHeader& header, std::string_view instance);

}  // namespace hector
