#include "hector/engine/flow_station.hpp"

namespace hector::engine {

IsentropicResult IsentropicTemperature(const FlowStation& in, double pressure_ratio,
                                       const IsentropicOptions& options) {
  return IsentropicTemperature(in.Tt_K, in.FAR, pressure_ratio, options);
}

}  // namespace hector::engine
