#pragma once
// Conversions between the plain hector types (services/common) and the generated v1 wire types.
#include "hector/common/status.hpp"
#include <string>

#include "hector_common.h"

namespace hector::dds {

v1::StatusCode ToWire(StatusCode code);
/// Unknown wire values (a peer with another interface) map to kIncompatible.
StatusCode FromWire(v1::StatusCode code);

v1::Status ToWire(const Status& status);
Status FromWire(const v1::Status& status);

v1::RequestHeader ToWire(const RequestHeader& header);
RequestHeader FromWire(const v1::RequestHeader& header);

v1::ReplyHeader ToWire(const ReplyHeader& header);
ReplyHeader FromWire(const v1::ReplyHeader& header);

/// A core solver's termination on the wire: any enum with kConverged, kNoConvergence and
/// kFailure (trim and engine Summary::Status, emissions Termination).
template <class CoreTermination>
v1::Termination TerminationToWire(CoreTermination t) {
  switch (t) {
    case CoreTermination::kConverged: return v1::kTerminationConverged;
    case CoreTermination::kNoConvergence: return v1::kTerminationNoConvergence;
    case CoreTermination::kFailure: return v1::kTerminationFailure;
  }
  return v1::kTerminationFailure;
}

/// The solver caps of a request (0 = keep the core's default) applied to a core's Options with
/// max_iterations, max_wall_time_s and tolerance (trim, engine).
template <class CoreOptions>
void ApplySolverCaps(const v1::SolverOptions& caps, CoreOptions* options) {
  if (caps.max_iterations() > 0) options->max_iterations = static_cast<int>(caps.max_iterations());
  if (caps.wall_time_cap_s() > 0.0) options->max_wall_time_s = caps.wall_time_cap_s();
  if (caps.tolerance() > 0.0) options->tolerance = caps.tolerance();
}

/// The wire summary of one solve (architecture §3 Summary).
v1::SolverSummary SummaryToWire(v1::Termination termination, int iterations, double final_residual,
                                double wall_time_s, const std::string& message);

}  // namespace hector::dds
