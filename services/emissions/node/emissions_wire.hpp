#pragma once
// The emissions adapter between the v1 wire types and the emissions core: used by
// hector-emissions and by `hector emissions --in-process`, so both give bit-identical results
// for the same request.
#include "emissions_msgs.h"
#include "hector/common/compute_pool.hpp"
#include "hector/common/status.hpp"
#include "hector/emissions/reactor_chain.hpp"

namespace hector::emissions {

/// Evaluates the reactor chain of `model` at every point of `request` and fills
/// `reply.points()`; returns the reply status (kOk when every point converged, else the first
/// point's problem with a count). Bad points are answered per point (kBadRequest for an invalid
/// inlet state, kInfeasible when the zone air exceeds the liner air, kNoConvergence / kFailed for
/// solver failures), never thrown. Solver caps: options.max_iterations -> the equilibrium
/// iteration cap, options.tolerance -> the equilibrium composition tolerance (0 = defaults);
/// wall_time_cap_s is not used (one point takes about 1.5 ms).
Status SolveEmissionsBatch(const CombustorModel& model, const v1::EmissionsRequest& request,
                           v1::EmissionsReply& reply,
                        ComputePool* pool = nullptr);

}  // namespace hector::emissions
