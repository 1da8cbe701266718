#pragma once
// Off-design solve of a designed turboshaft (methodology §3.1): simultaneous Newton on the matching
// unknowns
//   x = [N1/N1_DP, R-line of each compressor, Wf/Wf_DP, PRmap of the GG turbine, PRmap of the PT]
// (the inlet flow follows from the first compressor's map) against the residuals
//   [corrected-flow compatibility at the second compressor (if any), GG-turbine flow capacity,
//    GG work balance, PT flow capacity, exhaust flow through the design area, shaft power demand],
// each normalised by its design value. Forward-difference Jacobian, step limits and bounds,
// backtracking on the residual norm, iteration and wall-time caps; when the start from the design
// point fails, continuation from the design point in power and ambient state. A warm start is
// taken only from the caller (the unknown vector of a previous result).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hector/engine/engine_model.hpp"

namespace hector::engine {

/// Limit / quality flags of a result (bit values are part of the wire interface: flags field).
enum EngineFlag : std::uint32_t {
  kFlagTetLimit = 1u << 0,        // T4 above limits.t4_max_K
  kFlagTotLimit = 1u << 1,        // T45 above the TOT limit in use
  kFlagN1Limit = 1u << 2,         // N1 above limits.n1_max_pct
  kFlagTorqueLimit = 1u << 3,     // output-shaft torque above limits.torque_max_N_m
  kFlagSurgeMargin = 1u << 4,     // a compressor's surge margin below limits.surge_margin_min
  kFlagMapExtrapolated = 1u << 5, // a component operates outside its map grid
  kFlagContinuation = 1u << 6,    // converged only through continuation from the design point
  kFlagPastSurgeLine = 1u << 7,   // a compressor map read below its surge (stall) R-line: the
                                  // point is an extrapolation past surge, not a valid state
};

struct Options {
  int max_iterations = 60;               // Newton iterations per solve (each continuation step)
  double tolerance = 1e-9;               // max |normalised residual|
  double max_wall_time_s = 1.0;          // whole point, continuation included
  int continuation_steps = 4;            // initial number of steps when continuation is needed
  int max_continuation_halvings = 4;
  bool IsValid(std::string* why = nullptr) const;
};

struct Summary {
  enum class Status { kConverged, kNoConvergence, kFailure };
  Status status = Status::kFailure;
  std::string message;
  int iterations = 0;
  double final_residual = 0.0;
  std::string BriefReport() const;
};

/// Distance to each limit (positive = inside).
struct Margins {
  double t4_K = 0.0;
  double tot_K = 0.0;
  double n1_pct = 0.0;
  double torque_N_m = 0.0;     // +inf without a torque limit
  double surge_margin = 0.0;   // smallest compressor surge margin minus the minimum
};

struct EngineResult {
  Summary summary;
  CycleState state;
  std::vector<double> unknowns;   // the warm start for a neighbouring point
  std::uint32_t flags = 0;
  Margins margins;
  double torque_N_m = 0.0;
  double sfc_kg_per_J = 0.0;
  std::string reasons;            // human-readable list of the flags (with the components named)
  bool converged() const { return summary.status == Summary::Status::kConverged; }
};

/// One off-design point: demanded output-shaft power at an ambient state, N2 governed at
/// n2_fraction of its design speed (1 = the governed 100 %; other values only for studies such
/// as the corrected-parameter similarity test). `warm_start` must have model.unknown_count()
/// entries.
/// Never throws for a failed solve (the Summary says why); throws hector::ModelError for an
/// invalid option set, a non-finite input or a warm start of the wrong size.
EngineResult SolveOffDesign(const EngineModel& model, const AmbientCondition& ambient,
                            double shaft_power_W, const Options& options = {},
                            const std::optional<std::vector<double>>& warm_start = std::nullopt,
                            double n2_fraction = 1.0);

/// Evaluates the residuals at given unknowns (exposed for tests: the balance checks recompute
/// the state independently). Returns false when the state is outside the gas-model range.
bool EvaluateResiduals(const EngineModel& model, const AmbientCondition& ambient,
                       double shaft_power_W, const std::vector<double>& unknowns,
                       std::vector<double>* residuals, CycleState* state,
                       double n2_fraction = 1.0);

/// Fills flags, margins, torque and SFC of a converged state.
void AssessLimits(const EngineModel& model, EngineResult* result);

/// Power available at a limit: the largest output-shaft power with TOT and N1 (and TET) at or
/// below their limits, at an ambient state. `limiting` names the limit reached ("tot", "n1",
/// "tet", "torque").
struct PowerAvailable {
  Summary summary;
  double shaft_power_W = 0.0;
  std::string limiting;
  EngineResult point;
  bool converged() const { return summary.status == Summary::Status::kConverged; }
};
/// The limits a power-available search stops at. TOT is the limit in use (model-relative when the
/// model's design TOT is far from the red line); infinity = no limit.
struct RatingLimits {
  std::string rating;  // name, for messages
  double tot_K = 0.0;
  double n1_pct = 0.0;
  double t4_K = 0.0;
  double torque_N_m = 0.0;
};
/// The limits of the model's default check (limits.tot_max_K in use, N1, TET, torque).
RatingLimits DefaultRatingLimits(const EngineModel& model);
/// The limits of a named rating of the document; nullopt (and `why`) for an unknown name.
std::optional<RatingLimits> LimitsForRating(const EngineModel& model, const std::string& rating,
                                            std::string* why);

PowerAvailable SolvePowerAvailable(const EngineModel& model, const AmbientCondition& ambient,
                                   const Options& options = {});
PowerAvailable SolvePowerAvailable(const EngineModel& model, const AmbientCondition& ambient,
                                   const RatingLimits& limits, const Options& options = {});

}  // namespace hector::engine
