#pragma once
// The engine adapter between the v1 wire types and the engine core: used by hector-engine and by
// `hector engine --in-process`, so both give bit-identical results for the same request.
#include "engine_msgs.h"
#include "hector/common/compute_pool.hpp"
#include "hector/common/status.hpp"
#include "hector/engine/engine_model.hpp"

namespace hector::engine {

/// Solves every point of `request` with `engine` and fills `reply.points()`; returns the reply
/// status (kOk when every point converged, else the first point's problem with a count). Bad
/// points are answered per point (kBadRequest / kNoConvergence / kFailed), never thrown.
/// Per point: shaft_power_W of one engine, altitude_m (geometric), mach (= intake Mach),
/// isa_dev_K, warm_start (the `warm_start` of a previous result, or empty for a cold start).
Status SolveEngineBatch(const EngineModel& engine, const v1::EngineRequest& request,
                        v1::EngineReply& reply,
                        ComputePool* pool = nullptr);

/// Power available at a rating for every point of `request` (the rating names one of the engine
/// document's ratings), the same way: per-point status, never thrown.
Status SolveRatingBatch(const EngineModel& engine, const v1::EngineRatingRequest& request,
                        v1::EngineRatingReply& reply,
                        ComputePool* pool = nullptr);

}  // namespace hector::engine
