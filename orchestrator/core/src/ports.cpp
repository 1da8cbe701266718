#include "hector/mission/ports.hpp"

#include <stdexcept>

namespace hector::mission {

std::future<std::vector<RatingAnswer>> EnginePort::SubmitRating(std::vector<RatingQuery> /*queries*/) {
  throw std::runtime_error("this engine port does not serve ratings (power available)");
}

}  // namespace hector::mission
