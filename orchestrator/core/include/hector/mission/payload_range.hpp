#pragma once
// The payload–range study (issue 14 item 3, methodology §7). Every point is a real mission run by
// the mission loop (RunMission: time-dependent AUM, the take-off fuel fixed point):
//   ground idle (5 min, 20 %) -> lift-off to the hover height -> hover IGE -> climbing flight at
//   Vbe to the cruise altitude -> cruise along a geodesic at the Vbr of the point's mean AUM ->
//   descent to the hover height (ending over the cruise waypoint) -> approach hover IGE -> landing
//   -> ground idle (1 min, 20 %), the reserve as given.
// Take-off fuel F = min(usable capacity, MTOW - OW - payload) ("fuel_capacity" | "mtow" limited).
// The cruise distance D (origin to the cruise waypoint; = the mission's range) is solved by a
// secant so that the mission burns F - reserve.
//
// How the loop's fixed point is used (mission_runner.hpp): each secant iterate is one pass of
// RunMission over the whole mission with the take-off fuel fixed at F (initial_takeoff_fuel_kg =
// F, max_iterations = 1, tolerance = the study's tolerance, reserve fixed at the study's reserve).
// The loop's fixed-point residual (burn + reserve - F) / (burn + reserve) is then exactly the
// secant's function, so the solved point is a mission whose fixed point closes at F by the loop's
// own test (status converged in its first iteration); the intermediate iterates are passes at
// the wrong D (status not_converged by design, never reported as a result). Re-running the
// point's mission as an ordinary mission (`hector run` on the document the study writes, reserve
// fixed at the study's reserve) converges to the same take-off fuel from the loop's own guess.
// Emissions are not evaluated (MissionRunOptions::evaluate_emissions = false). The passes use the
// sequential schedule: the parallel schedule's first iteration takes its AUM from the FOCA guess
// rates, so a single parallel pass would not be the mission at take-off fuel F.
//
// Corners (always added to the payload list): zero payload; the fuel-capacity corner at payload
// MTOW - OW - usable fuel when that is > 0 (only then does the diagram have a fuel-capacity
// line); the maximum payload, where the shortest mission (a cruise leg of
// `min_cruise_leg_m`) burns all of F - reserve at take-off mass MTOW (a secant on payload).
// Payloads above the maximum are reported as not converged with the reason.
//
// Core target: ports only, no DDS, no protobuf.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hector/mission/mission.hpp"
#include "hector/mission/mission_runner.hpp"
#include "hector/mission/ports.hpp"

namespace hector::mission {

struct PayloadRangeRequest {
  /// Mass model name (for the result and the missions: Mission::mass_model).
  std::string mass_model;
  /// Operating mass of that mass model, MTOW, usable fuel, engines, power available, idle power
  /// reference (AircraftLimits as for a mission).
  AircraftLimits aircraft;
  std::string aircraft_path;  // written into the missions (Mission::aircraft_path)

  /// Payloads, kg (each >= 0). Empty: every `payload_step_kg` from 0 below the maximum payload, or,
  /// without a step, 11 payloads evenly from 0 to the maximum payload. The corners are added.
  std::vector<double> payloads_kg;
  double payload_step_kg = 0.0;

  double cruise_altitude_agl_m = 200.0;
  double reserve_kg = 0.0;                   // fixed reserve (methodology §7: 0 as the paper)
  Waypoint origin{"origin", 0.0, 0.0, 0.0};  // sea level, ISA by default
  double course_deg = 0.0;                   // true azimuth of the cruise leg
  double isa_deviation_K = 0.0;

  // The mission's fixed elements (methodology §7; *assumed* where the paper is silent: the hover
  // height, the hover and landing durations, the climb at the Vbe of the same curve — the
  // minimum-power speed, where a 5 m/s climb at MTOW stays inside the transmission limit, which
  // it does not at Vbr — and the descent at the cruise airspeed).
  double start_idle_s = 300.0;
  double end_idle_s = 60.0;
  double idle_power_fraction = 0.2;
  double hover_height_agl_m = 3.0;
  double takeoff_hover_s = 30.0;
  double approach_hover_s = 30.0;
  double landing_s = 2.0;
  MissionDefaults defaults;           // climb and descent 5 m/s (the paper)
  double time_step_s = 5.0;           // every element but the cruise leg
  double cruise_time_step_s = 120.0;  // the cruise leg's own step (TaskElement::time_step_s)

  /// The Vbr source: mission::EvaluatePerformanceCurve at the mean AUM (take-off mass - (F -
  /// reserve) / 2) and the cruise altitude, on this grid (kt), refined by its golden search.
  std::vector<double> vbr_speed_grid_kt;  // empty: 40:5:140
  double vbr_search_tolerance_kt = 0.05;

  double tolerance = 1.0e-6;       // relative, on the fuel (burn + reserve = F)
  int max_secant_iterations = 12;  // per point (and for the maximum payload)
  double min_cruise_leg_m = 1.0;   // the shortest mission's cruise leg

  /// Payload points solved together, each on its own worker thread with its own chain of
  /// missions (the maximum-payload search before them is one chain). The ports must then be
  /// thread-safe. Results are stored by point, so they do not depend on the concurrency.
  int concurrency = 1;

  bool IsValid(std::string* why = nullptr) const;
};

struct PayloadRangePoint {
  double payload_kg = 0.0;
  double fuel_kg = 0.0;  // take-off fuel F
  double takeoff_mass_kg = 0.0;
  double range_km = 0.0;
  double cruise_speed_kt = 0.0;  // Vbr at the mean AUM
  double climb_speed_kt = 0.0;   // Vbe at the mean AUM
  double fuel_burn_kg = 0.0;
  double reserve_kg = 0.0;
  double time_s = 0.0;
  std::string limited_by;  // "mtow" | "fuel_capacity"
  /// "" | "zero_payload" | "fuel_capacity" | "max_payload" (a point may be one corner).
  std::string corner;
  bool converged = false;
  std::string reason;         // why not converged; the solution's loop message when converged
  int secant_iterations = 0;  // missions run for this point (the fixed passes included)
  double residual = 0.0;      // (burn + reserve - F) / (burn + reserve) of the last mission
  double mean_aum_kg = 0.0;   // the mass Vbr was taken at
  int segments = 0;           // of the point's mission
  int trim_points = 0;  // all missions of the point (its own requests, whatever runs beside it)
  int engine_points = 0;
  double wall_time_s = 0.0;
  Mission mission;  // the point's mission (reserve fixed, mass model named): runs as any mission
};

struct PayloadRangeProgress {
  bool point_done = false;  // a point has just been finished (else: a mission of the search)
  int point = 0;            // points finished
  int point_count = 0;
  int secant_iteration = 0;
  double payload_kg = 0.0;
  double residual = 0.0;
};

struct PayloadRange {
  std::string mass_model;
  double operating_mass_kg = 0.0;
  double max_takeoff_mass_kg = 0.0;
  double usable_fuel_kg = 0.0;
  double reserve_kg = 0.0;
  std::vector<PayloadRangePoint> points;  // by increasing payload
  double max_payload_kg = 0.0;            // the max-payload corner (0 when it could not be found)
  double max_range_km = 0.0;              // the largest range among the converged points
  /// Payload of the fuel-capacity corner (MTOW - OW - usable); nullopt: the mass model has none.
  std::optional<double> fuel_capacity_corner_payload_kg;
  bool converged = false;  // every point converged
  std::string message;
  double wall_time_s = 0.0;
  int missions = 0;  // RunMission calls
  int trim_points = 0;
  int engine_points = 0;
};

/// The study's mission for one payload: climb at `climb_speed_m_per_s`, cruise (and descent) at
/// `cruise_speed_m_per_s`, `cruise_distance_m` from the origin to the cruise waypoint (the end
/// of the descent).
Mission BuildPayloadRangeMission(const PayloadRangeRequest& request, double payload_kg,
                                 double climb_speed_m_per_s, double cruise_speed_m_per_s,
                                 double cruise_distance_m, const std::string& name);

/// The shortest cruise distance of the study's mission: the climb's and the descent's horizontal
/// tracks plus min_cruise_leg_m.
double MinimumCruiseDistance_m(const PayloadRangeRequest& request, double climb_speed_m_per_s,
                               double cruise_speed_m_per_s);

/// Take-off fuel of a payload: min(usable, MTOW - OW - payload), never making OW + payload + F
/// exceed MTOW by rounding; `limited_by` "mtow" | "fuel_capacity".
double PayloadRangeFuel_kg(const PayloadRangeRequest& request, double payload_kg,
                           std::string* limited_by = nullptr);

/// Runs the study. Throws hector::ConfigError for an invalid request or missing trim/engine
/// ports (the emissions port is not used); every model outcome is a point result with a reason.
PayloadRange RunPayloadRange(
    const MissionPorts& ports, const PayloadRangeRequest& request,
    const std::function<void(const PayloadRangeProgress&)>& on_progress = {});

}  // namespace hector::mission
