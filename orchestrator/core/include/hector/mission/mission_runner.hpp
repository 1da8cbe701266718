#pragma once
// The mission loop (methodology §0 steps 3–6) against the three ports, with the outer fixed point
// on take-off fuel.
//
// Per segment k (midpoint time tau_k): trim at the all-up mass AUM_k -> per-engine shaft power and
// margin -> engine point -> fuel flow. Ground-idle segments skip the trim: each engine delivers
// idle_power_fraction x design_power_per_engine_W / engine_count (the paper: 20 % of the
// design-point power of one engine shared by the two engines, ~10 % each).
//
// Integration (trapezoidal, the same for fuel and every emission rate): the rate r_k sampled at
// tau_k; between consecutive midpoints the trapezoid 0.5 (r_{k-1} + r_k)(tau_k - tau_{k-1}); the
// half segments before the first and after the last midpoint at the end rates:
//   F = r_0 (tau_0 - t_0) + sum_k 0.5 (r_{k-1} + r_k)(tau_k - tau_{k-1}) + r_{N-1} (t_N -
//   tau_{N-1}).
// Cumulative values of a record are this integral up to its tau_k.
//
// Mass: AUM_k = OW + payload_k + takeoff_fuel - B_k, with B_k the fuel burnt up to the start of
// segment k estimated from the rates before it: B_0 = 0, B_k = F(tau_{k-1}) + r_{k-1} (t_k -
// tau_{k-1}) — an explicit function of r_0..r_{k-1}, so both schedules share one fixed point.
// `sequential` (Gauss–Seidel in time, the paper) takes r_0..r_{k-2} from the current iteration
// and r_{k-1} from the previous one — in the first iteration r_{k-2} in its place (r_0: the FOCA
// guess) — so that trim k is sent beside engine k - 1 instead of after it and only the trims'
// round trips are in series; r_{k-1} moves B_k by ~dt x its change between iterations (~1e-5 kg
// once converged), the fixed point is the same. A run of one iteration (max_iterations 1, the
// payload-range study's passes) is its own result and keeps the strict order (r_{k-1} of the
// iteration). `parallel` takes every rate from the previous iteration (Jacobi; the first
// iteration uses the FOCA guess rates) and submits every segment of the iteration before
// awaiting any reply; a one-iteration run has no previous iteration and runs the strict
// sequential order (provenance.schedule says so). A first iteration's masses come from predicted
// rates: it closes the fixed point only in a one-iteration run (else one more iteration follows).
//
// Fixed point: takeoff_fuel_1 = guess (FOCA fuel flow per segment, or Options), then
// takeoff_fuel_{n+1} = F_n + reserve(F_n); residual_n = (F_n + R_n - takeoff_fuel_n) /
// (F_n + R_n); converged when |residual_n| <= tolerance (the trajectory of iteration n is the
// result, its take-off fuel equals burn + reserve within the tolerance).
//
// Limits (AUM <= MTOW, take-off fuel <= usable, power margin >= 0) are checked on the final
// trajectory; a mass limit is exceeded only beyond 2 x tolerance x take-off fuel, the accuracy
// to which the fixed point determines the take-off fuel (CheckLimits).
//
// Emissions do not feed back: evaluated once on the converged trajectory, every segment x every
// calibration, batched, all requests submitted before any is awaited.
//
// Determinism: warm starts are chosen by rule (sequential: the previous segment of the same
// iteration; parallel: the same segment of the previous iteration; emissions: none), answers are
// stored by index and every total is summed in segment order, so the reply order never matters.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hector/mission/mission_result.hpp"
#include "hector/mission/ports.hpp"
#include "hector/mission/segmenter.hpp"

namespace hector::mission {

enum class Schedule { kSequential, kParallel };
/// "sequential" | "parallel".
const char* ScheduleName(Schedule schedule);
/// Parses "sequential" | "parallel"; throws hector::ConfigError otherwise.
Schedule ParseSchedule(const std::string& name);

/// The aircraft figures the loop checks (from the aircraft document).
struct AircraftLimits {
  double operating_mass_kg = 0.0;  // OW: empty, crew, unusable fuel and oil, equipment
  double max_takeoff_mass_kg = 0.0;
  double usable_fuel_kg = 0.0;
  int engine_count = 2;
  /// Power available per engine (transmission limit, all engines operating). The loop uses
  /// min(this, the trim model's power_available_W / engine_count when it reports one).
  double power_available_per_engine_W = 0.0;
  /// Design-point (maximum contingency) shaft power of ONE engine: idle power reference.
  double design_power_per_engine_W = 0.0;
  /// Maximum shaft power of one engine for the FOCA polynomial choice; <= 0: design power.
  double foca_max_power_per_engine_W = 0.0;
};

/// Progress of a run (for the node's progress topic and the CLI's progress line).
struct MissionProgress {
  enum class Stage { kFlight, kEmissions, kMean, kDone };
  Stage stage = Stage::kFlight;
  int iteration = 0;  // 1-based fuel iteration (emissions/mean: the converged one)
  int segment = 0;    // last segment completed in this stage
  int segment_count = 0;
  double fraction = 0.0;  // of this stage, [0, 1]
  double last_residual = 0.0;
};
const char* StageName(MissionProgress::Stage stage);

struct MissionRunOptions {
  Schedule schedule = Schedule::kSequential;
  double tolerance = 1.0e-4;  // relative, on the take-off fuel fixed point
  int max_iterations = 30;
  ReservePolicy reserve;  // normally Mission::reserve
  AircraftLimits aircraft;
  double isa_deviation_K = 0.0;  // passed to every port
  std::vector<std::string> calibrations = DefaultCalibrations();
  /// false: no emissions stage and no mean point (CO2, H2O, NOx, the FOCA comparison stay 0;
  /// the emissions port may be null). For studies that need only fuel and range (payload-range).
  bool evaluate_emissions = true;
  /// Take-off fuel of the first iteration; absent: the FOCA guess (each segment at its idle
  /// power or at `foca_guess_power_fraction` of the FOCA maximum power per engine).
  std::optional<double> initial_takeoff_fuel_kg;
  double foca_guess_power_fraction = 0.65;  // FOCA light-twin LTO mean setting (methodology §5)
  /// Points per request in the parallel schedule and for emissions (architecture §1: bounded
  /// batches). Sequential sends one point per request.
  int batch_points = 16;
  /// Checked between requests; when set the run stops with kCancelled and partial results.
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const MissionProgress&)> on_progress;
  /// Called with each segment record as it is computed (flight stage: every iteration; emissions
  /// stage: the final record). Must not throw.
  std::function<void(int iteration, const SegmentRecord&)> on_segment;

  bool IsValid(std::string* why = nullptr) const;
};

/// The one function wiring segment state into a trim request (architecture §2).
TrimQuery MakeTrimQuery(const Segment& segment, double gross_mass_kg, double isa_deviation_K,
                        std::vector<double> warm_start);
/// Same for an engine request: one engine at `shaft_power_W`.
EngineQuery MakeEngineQuery(const Segment& segment, double shaft_power_W, double isa_deviation_K,
                            std::vector<double> warm_start);

/// Runs the mission on `profile` (from SegmentMission). Never throws for a model outcome
/// (non-convergence, infeasibility, port failure are results); throws hector::ConfigError for
/// invalid options or missing ports. The caller fills result.provenance models/strings/services
/// afterwards (the runner fills schedule, tolerance, wall and stage times, port counters).
/// `ports.emissions` may be null when options.evaluate_emissions is false.
MissionResult RunMission(const std::string& mission_name, const MissionProfile& profile,
                         const MissionPorts& ports, const MissionRunOptions& options);

}  // namespace hector::mission
