#include "hector/common/status.hpp"

#include <array>

namespace hector {
namespace {
constexpr std::array<std::string_view, kStatusCodeCount> kNames = {
    "kOk",          "kBadRequest", "kUnknownModel", "kIncompatible", "kUnavailable",
    "kNoConvergence", "kInfeasible", "kFailed",     "kShuttingDown", "kTimeout", "kBusy"};
}  // namespace

std::string_view ToString(StatusCode code) {
  auto i = static_cast<std::size_t>(code);
  return i < kNames.size() ? kNames[i] : std::string_view("kUnknownStatus");
}

std::optional<StatusCode> StatusCodeFromString(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<StatusCode>(i);
  }
  return std::nullopt;
}

bool IsAddressedTo(const RequestHeader& header, std::string_view instance) {
  return header.target_instance.empty() || header.target_instance == instance;
}

}  // namespace hector
