#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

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
  kBusy,  // a replica's bounded work queue was full: nothing computed, another replica may serve
};
inline constexpr int kStatusCodeCount = 11;

std::string_view ToString(StatusCode code);
std::optional<StatusCode> StatusCodeFromString(std::string_view name);

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;
  bool ok() const { return code == StatusCode::kOk; }
  friend bool operator==(const Status&, const Status&) = default;
};

/// The reply status of a batch of points: kOk when every point is, else the first failed
/// point's code with "<n> of <total> point(s) <not done>; first: <its message>".
class BatchStatus {
 public:
  /// `not_done` says what did not happen to a failed point: "not trimmed", "not solved" ...
  explicit BatchStatus(std::string not_done) : not_done_(std::move(not_done)) {}
  void Add(const Status& point) {
    if (point.ok()) return;
    if (failed_ == 0) first_ = point;
    ++failed_;
  }
  Status Result(std::size_t total) const {
    if (failed_ == 0) return {StatusCode::kOk, ""};
    return {first_.code, std::to_string(failed_) + " of " + std::to_string(total) + " point(s) " +
                             not_done_ + "; first: " + first_.message};
  }

 private:
  std::string not_done_;
  std::size_t failed_ = 0;
  Status first_;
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
