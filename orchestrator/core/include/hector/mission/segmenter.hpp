#pragma once
// The segmenter (methodology §0 step 2): each flight-path piece split into segments of dt (the last
// one of a piece shorter), with the flight state at the segment midpoint and the ambient state
// from ISA + dISA at its geometric altitude.

#include <map>
#include <string>
#include <vector>

#include "hector/mission/flight_path.hpp"
#include "hector/mission/mission.hpp"

namespace hector::mission {

/// One segment: the helicopter is taken as trimmed at the midpoint state.
struct Segment {
  int index = 0;
  int task_index = 0;
  std::string task_label;
  SegmentKind kind = SegmentKind::kGroundIdle;
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  GeoPosition start_position;
  GeoPosition end_position;
  GeoPosition position;             // at the midpoint
  double altitude_agl_m = 0.0;      // midpoint
  double altitude_msl_m = 0.0;      // geometric, AGL + ground elevation
  double ground_elevation_m = 0.0;
  double pressure_altitude_m = 0.0;
  double airspeed_m_per_s = 0.0;    // true airspeed along the path
  double ground_speed_m_per_s = 0.0;
  double climb_rate_m_per_s = 0.0;
  double turn_rate_deg_per_s = 0.0;  // + right
  double bank_deg = 0.0;             // coordinated-turn bank demand, + right
  double heading_deg = 0.0;
  double pressure_Pa = 0.0;
  double temperature_K = 0.0;
  double density_kg_per_m3 = 0.0;
  double intake_mach = 0.0;  // flight Mach number TAS / a (no intake duct model)
  double payload_kg = 0.0;
  bool in_ground_effect = false;
  double idle_power_fraction = 0.0;
  double distance_m = 0.0;  // horizontal track length in the segment

  double duration_s() const { return t_end_s - t_start_s; }
};

/// The segmented mission and its totals.
struct MissionProfile {
  std::vector<Segment> segments;
  double time_s = 0.0;
  double range_m = 0.0;
  std::map<std::string, double> time_by_kind_s;  // by segment kind name
  double idle_fraction = 0.0;                    // ground-idle time / mission time
};

/// Builds the flight path and segments it with `mission.time_step_s` (a piece whose task element
/// sets its own `time_step_s` is cut at that length). Throws hector::ModelError
/// for an impossible geometry.
MissionProfile SegmentMission(const Mission& mission);

/// Same on a flight path already built.
/// Same on a flight path already built; `time_step_s` for pieces without their own step.
MissionProfile SegmentFlightPath(const FlightPath& path, double time_step_s, double isa_deviation_K);

}  // namespace hector::mission
