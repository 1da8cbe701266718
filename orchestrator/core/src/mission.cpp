#include "hector/mission/mission.hpp"

namespace hector::mission {

std::string_view TaskKindName(const TaskData& data) {
  static constexpr std::string_view kNames[] = {
      "ground_idle",     "hover",  "vertical_climb", "vertical_descent", "climbing_flight",
      "cruise",          "loiter", "descent",        "landing",          "payload_change"};
  static_assert(std::size(kNames) == std::variant_size_v<TaskData>);
  return kNames[data.index()];
}

}  // namespace hector::mission
