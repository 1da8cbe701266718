#pragma once
// The equilibrium adapter between the v1 wire types and the emissions core: used by
// hector-emissions (hector/v1/equilibrium/request) and by `hector equilibrium --in-process`, so
// both give bit-identical results for the same request and thermo data.
#include "emissions_msgs.h"
#include "hector/common/status.hpp"
#include "hector/emissions/nasa9.hpp"

namespace hector::emissions {

/// Solves every point of `request` with the thermo data `db` (fuel and the dry air of the
/// reference composition at t_in_K, HP or TP at p_atm) and fills `reply.points()`; returns the
/// reply status (kOk when every point converged, else the first point's problem with a count).
/// Per point, never thrown: kBadRequest for an invalid point (phi, temperatures, pressure, an
/// unknown fuel or species, a TP point without t_K), kNoConvergence / kFailed for solver
/// failures (the summary says why). options.max_iterations -> the iteration cap,
/// options.tolerance -> the composition tolerance (0 = the CEA defaults). A warm start is
/// {T_K, ln n, pi_i} of an earlier result with the same species (EquilibriumPointResult.warm_start);
/// a warm start that does not converge is retried cold, and the summary says so.
Status SolveEquilibriumBatch(const ThermoDatabase& db, const v1::EquilibriumRequest& request,
                             v1::EquilibriumReply& reply);

}  // namespace hector::emissions
