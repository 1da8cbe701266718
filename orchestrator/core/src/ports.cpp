#include "hector/mission/ports.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace hector::mission {

std::string DescribeTrimFlags(std::uint32_t flags) {
  static const std::pair<std::uint32_t, const char*> kNames[] = {
      {trim_flags::kAboveMaxTakeoffMass, "above MTOW"},
      {trim_flags::kAboveVne, "above VNE"},
      {trim_flags::kPowerAboveAvailable, "power above available"},
      {trim_flags::kNoConvergence, "no convergence"},
      {trim_flags::kInvalidInput, "invalid input"},
      {trim_flags::kAdvancingTipSupersonic, "advancing tip supersonic"}};
  std::string names;
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kNames) {
    known |= bit;
    if (flags & bit) names += (names.empty() ? "" : ", ") + std::string(name);
  }
  if (flags & ~known) names += (names.empty() ? "" : ", ") + std::string("unknown bits");
  return "trim flags " + std::to_string(flags) + (names.empty() ? "" : " (" + names + ")");
}

std::future<std::vector<RatingAnswer>> EnginePort::SubmitRating(std::vector<RatingQuery> /*queries*/) {
  throw std::runtime_error("this engine port does not serve ratings (power available)");
}

}  // namespace hector::mission
