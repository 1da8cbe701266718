#pragma once
// The mission as plain SI structs (methodology §0, §1): an ordered list of mission task elements.
// Built from a mission document by hector_mission_config; validated there with file:line:column.

#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hector::mission {

/// A WGS 84 point with the ground elevation above mean sea level.
struct Waypoint {
  std::string name;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double ground_elevation_m = 0.0;
};

struct GroundIdleTask {
  double duration_s = 0.0;
  double power_fraction = 0.2;  // of design-point power, shared by the engines (methodology §0)
};
struct HoverTask {
  double duration_s = 0.0;
  double height_agl_m = 0.0;
  bool in_ground_effect = false;
};
struct VerticalClimbTask {
  double target_height_agl_m = 0.0;
  double rate_m_per_s = 1.5;
};
struct VerticalDescentTask {
  double target_height_agl_m = 0.0;
  double rate_m_per_s = 1.5;
};
/// Climbing forward flight toward the next waypoint of the mission.
struct ClimbingFlightTask {
  double airspeed_m_per_s = 0.0;  // true airspeed along the path
  double target_altitude_agl_m = 0.0;
  double rate_m_per_s = 5.0;
};
/// Level leg along the geodesic to `to`.
struct CruiseTask {
  Waypoint to;
  double altitude_agl_m = 0.0;
  double airspeed_m_per_s = 0.0;
};
/// Surveillance pattern around `centre`: a circle, or a racetrack when
/// `racetrack_straight_length_m` > 0 (straights along `racetrack_orientation_deg`).
struct LoiterTask {
  Waypoint centre;
  double radius_m = 0.0;
  double airspeed_m_per_s = 0.0;
  double altitude_agl_m = 0.0;
  double duration_s = 0.0;  // in the pattern, ingress excluded
  double racetrack_straight_length_m = 0.0;
  double racetrack_orientation_deg = 0.0;
  bool counter_clockwise = false;
};
/// Descending forward flight; after a cruise leg it ends over that leg's waypoint.
struct DescentTask {
  double airspeed_m_per_s = 0.0;
  double target_altitude_agl_m = 0.0;
  double rate_m_per_s = 5.0;
};
struct LandingTask {
  double duration_s = 0.0;
};
struct PayloadChangeTask {
  double delta_kg = 0.0;
  std::string label;
};

using TaskData = std::variant<GroundIdleTask, HoverTask, VerticalClimbTask, VerticalDescentTask,
                              ClimbingFlightTask, CruiseTask, LoiterTask, DescentTask, LandingTask,
                              PayloadChangeTask>;

/// The snake_case name of a task element kind ("ground_idle", "cruise", …).
std::string_view TaskKindName(const TaskData& data);

struct TaskElement {
  std::string label;
  TaskData data;
  /// Segment length of this element's pieces; 0 = Mission::time_step_s (mission.proto).
  double time_step_s = 0.0;
};

/// Paper settings (methodology §0): forward-flight climb/descent 5 m/s, vertical 1.5 m/s,
/// coordinated turns 5 deg/s, dt 5 s.
struct MissionDefaults {
  double climb_rate_m_per_s = 5.0;
  double descent_rate_m_per_s = 5.0;
  double vertical_rate_m_per_s = 1.5;
  double turn_rate_deg_per_s = 5.0;
};

/// Reserve fuel policy (mission.proto ReservePolicy; default 0 kg as the paper, methodology §0).
struct ReservePolicy {
  enum class Kind { kFixed, kTime, kFraction };
  Kind kind = Kind::kFixed;
  double value = 0.0;  // kg | s (at the mission-mean fuel flow of all engines) | fraction of burn
  /// Reserve for a mission fuel burn `fuel_burn_kg` over `time_s`.
  double Reserve_kg(double fuel_burn_kg, double time_s) const;
  /// "fixed 0 kg", "time 1200 s", "fraction 0.1".
  std::string Describe() const;
};

struct Mission {
  std::string name;
  std::string aircraft_path;  // resolved path of the aircraft document
  Waypoint origin;
  double isa_deviation_K = 0.0;
  double wind_speed_m_per_s = 0.0;
  double wind_from_direction_deg = 0.0;  // meteorological convention
  double time_step_s = 5.0;  // default segment length; a task element may set its own
  MissionDefaults defaults;
  double initial_payload_kg = 0.0;
  ReservePolicy reserve;  // take-off fuel = mission fuel burn + reserve
  /// Mass model of the aircraft's mass block whose operating mass the mission uses; empty = the
  /// aircraft's operating_mass_kg (mission.proto `mass_model`).
  std::string mass_model;
  std::vector<TaskElement> tasks;
};

}  // namespace hector::mission
