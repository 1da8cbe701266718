#pragma once
// Performance charts (issue 14, methodology §7): level-flight power and fuel flow versus true
// airspeed at one (gross mass, altitude, ISA deviation), the best-endurance speed Vbe (minimum
// fuel flow) and the best-range speed Vbr (maximum specific air range V/Wf: the tangent from the
// origin to the fuel-flow curve), each refined by a golden-section search on the real trim +
// engine evaluation around the best grid point, and the hover fuel flow out of ground effect.
// Through the ports only (in-process or services alike; no DDS, no protobuf here).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hector/mission/level_flight.hpp"
#include "hector/mission/ports.hpp"

namespace hector::mission {

struct PerformanceCurveRequest {
  double gross_mass_kg = 0.0;
  double altitude_m = 0.0;  // geometric, above mean sea level
  double isa_dev_K = 0.0;
  std::vector<double> speeds_kt;   // the grid, increasing, > 0
  double search_tolerance_kt = 0.05;  // Vbe / Vbr bracket width at the end of the search
  int max_search_evaluations = 40;
  /// Maximum level speed and rate of climb at maximum continuous power: evaluated when set (the
  /// engine port must serve ratings). Transmission limit per engine; <= 0: the engine bounds.
  bool power_limits = false;
  double transmission_mcp_per_engine_W = 0.0;
  double max_speed_search_limit_kt = 250.0;  // the level-speed search stops here
  double climb_tolerance_m_per_s = 1e-3;
};

struct PerformancePoint {
  double airspeed_kt = 0.0;
  double total_power_kW = 0.0;
  double engine_power_hp = 0.0;           // one engine
  double fuel_flow_kg_per_h = 0.0;        // aircraft, all engines
  double specific_range_km_per_kg = 0.0;  // V / Wf (still air)
  bool feasible = false;  // evaluated, converged, no envelope flag, power margin >= 0
  std::uint32_t flags = 0;  // the trim model's flag bits
  std::string reason;       // why not feasible (empty when feasible)
};

struct SpeedOptimum {
  double airspeed_kt = 0.0;
  double value = 0.0;  // fuel flow kg/h (Vbe) or specific range km/kg (Vbr)
  int evaluations = 0;  // of the search
  /// No bracket: the best feasible point is at the end of the feasible grid (an infeasible
  /// neighbour, or still improving 10 grid steps past the grid's last speed).
  bool at_grid_edge = false;
};

/// Power available of the aircraft (all engines) at one flight state and rating: the lower of the
/// transmission limit and the engines' rating at that ambient state (methodology §7).
struct PowerAvailable {
  bool ok = false;
  std::string message;       // why not ok
  double total_W = 0.0;      // all engines
  std::string limited_by;    // "transmission" | "engine:tot" | "engine:n1" | "engine:tet" | "engine:torque"
};

struct PerformanceCurve {
  PerformanceCurveRequest request;
  std::vector<PerformancePoint> points;
  std::optional<SpeedOptimum> vbe;  // nullopt: no feasible point
  std::optional<SpeedOptimum> vbr;
  std::optional<double> hover_fuel_flow_kg_per_h;  // OGE, all engines
  std::string hover_reason;                         // why no hover value
  /// Maximum level speed at maximum continuous power, and what bound it: the power bound
  /// ("transmission" | "engine:tot" | ...), or "vne", "trim" (the trim fails before the power
  /// runs out: `max_speed_reason`) or "grid" (still below the power at the grid's last speed).
  std::optional<double> max_speed_kt;
  std::string max_speed_limited_by;
  std::string max_speed_reason;
  /// Maximum rate of climb at Vbe at maximum continuous power (a trimmed climb at that power).
  std::optional<double> max_rate_of_climb_m_per_s;
  std::string rate_of_climb_reason;
  std::optional<PowerAvailable> mcp_at_vbe;  // the power available the climb used
};

/// Hover ceiling at one (gross mass, ISA deviation): the highest altitude at which the power
/// required to hover (OGE; IGE at the skid height) equals the take-off power available.
struct HoverCeilingRequest {
  double gross_mass_kg = 0.0;
  double isa_dev_K = 0.0;
  double ige_skid_height_m = 1.0;  // the aircraft document's hover_ige_skid_height_m
  /// Search bound: about the Bo 105's 20,000 ft operating limit (public specifications,
  /// unverified); the engine model's maps run out near 7000 m ISA (its solve stops converging
  /// there below any limit, reported as such).
  double max_altitude_m = 6000.0;
  double grid_step_m = 500.0;      // the first pass: every grid altitude in one batch
  double tolerance_m = 1.0;
  int max_evaluations = 40;
};

struct CeilingValue {
  std::optional<double> altitude_m;  // nullopt: not hoverable at sea level, or failed (reason)
  std::string limited_by;  // the power bound at the ceiling, or "search-bound" (above max_altitude_m)
  std::string reason;
  int evaluations = 0;
};

struct HoverCeiling {
  HoverCeilingRequest request;
  CeilingValue oge, ige;
  /// The same ceilings with the hover power required scaled by 0.95 and 1.05 (sensitivity).
  CeilingValue oge_power_minus5, oge_power_plus5, ige_power_minus5, ige_power_plus5;
  std::string limited_by;  // of the OGE ceiling (the JSON's one `limited_by`)
};

/// The take-off (hover ceilings) or maximum-continuous power available of the aircraft at a flight
/// state: engine_count x min(transmission limit per engine, the engine's rating at that ambient).
/// `warm_start`: the engine unknowns of a nearby rating answer (RatedPower::warm_start), chosen by
/// a fixed rule so that the answer does not depend on the order of evaluation.
PowerAvailable EvaluatePowerAvailable(EnginePort& engine, int engine_count, const std::string& rating,
                                      double transmission_per_engine_W, double altitude_m,
                                      double mach, double isa_dev_K,
                                      const std::vector<double>& warm_start = {});

/// A power available with the engine unknowns at its limit (to warm-start a neighbour).
struct RatedPower {
  PowerAvailable power;
  std::vector<double> warm_start;
};
/// Every query in one rating request.
std::vector<RatedPower> RatePower(EnginePort& engine, int engine_count, double transmission_per_engine_W,
                                  std::vector<RatingQuery> queries);

struct PerformanceStudyRequest;
/// One hover ceiling (OGE, IGE and their +-5 % hover-power sensitivities).
HoverCeiling EvaluateHoverCeiling(TrimPort& trim, EnginePort& engine,
                                  const PerformanceStudyRequest& study,
                                  const HoverCeilingRequest& request);

/// A whole performance study: curves for every (mass, altitude) at one ISA deviation and hover
/// ceilings for every (mass, ceiling ISA deviation).
struct PerformanceStudyRequest {
  std::vector<double> gross_masses_kg;
  std::vector<double> altitudes_m = {0.0};
  double isa_dev_K = 0.0;
  std::vector<double> speeds_kt;
  std::vector<double> ceiling_isa_devs_K = {0.0};
  double ige_skid_height_m = 1.0;
  int engine_count = 2;
  /// Transmission limits per engine (all engines operating), from the aircraft document.
  double transmission_takeoff_per_engine_W = 0.0;
  double transmission_mcp_per_engine_W = 0.0;
  /// Curves (and ceilings) evaluated at the same time; each is a chain of dependent requests, so
  /// this is how many requests are in flight together (1 = one after the other).
  int concurrency = 8;
};

struct PerformanceStudy {
  PerformanceStudyRequest request;
  std::vector<PerformanceCurve> curves;    // altitude-major, then mass, as requested
  std::vector<HoverCeiling> ceilings;      // ISA-deviation-major, then mass
};

/// Progress of a study: tasks (curves + ceilings) done of the total. A callback that throws stops
/// the study (no further task starts) and RunPerformanceStudy rethrows it.
using StudyProgress = std::function<void(int done, int total)>;

/// Runs the study through the ports (thread-safe ports required when concurrency > 1). Every
/// point is a cold start, so the numbers do not depend on the concurrency or the batching.
PerformanceStudy RunPerformanceStudy(TrimPort& trim, EnginePort& engine,
                                     const PerformanceStudyRequest& request,
                                     const StudyProgress& progress = {});

/// Evaluates one point (a level-flight point, or hover when airspeed_kt = 0: out of ground
/// effect) into a PerformancePoint.
PerformancePoint ToPerformancePoint(const FlightPointAnswer& answer, double airspeed_kt);

/// The whole curve: the grid in one batch, then the two searches, then the hover point.
PerformanceCurve EvaluatePerformanceCurve(TrimPort& trim, EnginePort& engine, int engine_count,
                                          const PerformanceCurveRequest& request);

/// Golden-section search for the maximum of f on [lo, hi] to `tolerance` (f returns nullopt
/// where it cannot be evaluated: treated as -infinity). Returns (x, f(x), evaluations).
struct GoldenResult {
  double x = 0.0;
  double value = 0.0;
  int evaluations = 0;
  bool ok = false;
};
GoldenResult GoldenMaximum(const std::function<std::optional<double>(double)>& f, double lo, double hi,
                           double tolerance, int max_evaluations);

}  // namespace hector::mission
