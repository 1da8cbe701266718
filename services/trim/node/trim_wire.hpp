#pragma once
// The trim adapter between the v1 wire types and the trim core: used by hector-trim and by
// `hector trim --in-process`, so both give bit-identical results for the same request.
#include "hector/common/compute_pool.hpp"
#include "hector/common/status.hpp"
#include "hector/trim/aircraft_model.hpp"
#include "trim_msgs.h"

namespace hector::trim {

/// Solves every point of `request` with `aircraft` and fills `reply.points()`; returns the reply
/// status (kOk when every point converged, else the first point's problem with a count). Bad
/// points are answered per point (kBadRequest / kNoConvergence / kFailed), never thrown.
/// `pool`: the service's compute threads (null = this thread); the reply is bit-identical either way.
Status SolveTrimBatch(const AircraftModel& aircraft, const v1::TrimRequest& request,
                      v1::TrimReply& reply, ComputePool* pool = nullptr);

}  // namespace hector::trim
