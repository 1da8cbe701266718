#pragma once
// Flight-path model (methodology §1): the mission as a sequence of kinematic pieces on the WGS 84
// ellipsoid — stationary (ground idle, hover, vertical climb/descent, landing), straight
// (geodesic legs, climbs, descents) and arcs (coordinated turns, orbits). Coordinated turns at the
// mission turn rate are generated wherever the heading changes in forward flight; in hover or on
// the ground the helicopter turns on the spot. Airspeed is true airspeed along the path; the
// horizontal speed is V cos γ; range is the horizontal ground-track length.

#include <GeographicLib/GeodesicLine.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hector/mission/geodesy.hpp"
#include "hector/mission/mission.hpp"

namespace hector::mission {

enum class SegmentKind {
  kGroundIdle,
  kHover,
  kVerticalClimb,
  kVerticalDescent,
  kClimb,
  kCruise,
  kTurn,
  kLoiter,
  kDescent,
  kLanding,
};
/// "ground_idle", "hover", "vertical_climb", "vertical_descent", "climb", "cruise", "turn",
/// "loiter", "descent", "landing".
std::string_view SegmentKindName(SegmentKind kind);

/// The kinematic state at one instant.
struct PathState {
  GeoPosition position;
  double altitude_agl_m = 0.0;
  double ground_elevation_m = 0.0;
  double heading_deg = 0.0;              // true heading (track corrected for the crab angle)
  double track_deg = 0.0;                // ground-track azimuth
  double airspeed_m_per_s = 0.0;         // true airspeed along the path
  double horizontal_airspeed_m_per_s = 0.0;  // V cos γ
  double ground_speed_m_per_s = 0.0;
  double climb_rate_m_per_s = 0.0;       // d(altitude above MSL)/dt
  double turn_rate_deg_per_s = 0.0;      // + right (clockwise), - left
  double distance_m = 0.0;               // horizontal track length from the piece start
};

/// One kinematic primitive of the flight path.
struct PathPiece {
  enum class Geometry { kStationary, kStraight, kArc };
  SegmentKind kind = SegmentKind::kGroundIdle;
  Geometry geometry = Geometry::kStationary;
  int task_index = -1;
  std::string task_label;
  double t_start_s = 0.0;
  double duration_s = 0.0;
  double payload_kg = 0.0;
  bool in_ground_effect = false;
  double idle_power_fraction = 0.0;  // ground idle only
  double time_step_s = 0.0;  // segment length of this piece's task; 0 = the mission's

  double airspeed_m_per_s = 0.0;
  double horizontal_airspeed_m_per_s = 0.0;
  double ground_speed_m_per_s = 0.0;
  double agl_start_m = 0.0;
  double agl_rate_m_per_s = 0.0;
  double elevation_start_m = 0.0;
  double elevation_end_m = 0.0;
  GeoPosition start;
  double heading_deg = 0.0;  // stationary: heading; straight: initial track azimuth
  double crab_deg = 0.0;     // straight: heading - track
  double length_m = 0.0;     // horizontal track length
  std::optional<GeographicLib::GeodesicLine> line;  // straight
  GeoPosition centre;                               // arc
  double radius_m = 0.0;
  double start_bearing_deg = 0.0;  // from the arc centre to the start point
  double direction = 1.0;          // +1 clockwise (right turn), -1 counter-clockwise

  double t_end_s() const { return t_start_s + duration_s; }
  /// State `t_local_s` seconds after the piece start, 0 <= t_local_s <= duration_s.
  PathState At(double t_local_s) const;
};

/// Builds the flight path of a mission. Throws hector::ModelError for a geometrically
/// impossible mission (ground idle while airborne, a descent longer than its leg, …).
class FlightPath {
 public:
  static FlightPath Build(const Mission& mission);

  const std::vector<PathPiece>& pieces() const { return pieces_; }
  double duration_s() const;
  /// Horizontal ground-track length, metres (climb, descent and turn arcs included).
  double range_m() const;

 private:
  std::vector<PathPiece> pieces_;
};

/// Coordinated-turn bank angle φ = atan(V ω / g0), degrees (V true airspeed, ω turn rate).
double CoordinatedBank_deg(double airspeed_m_per_s, double turn_rate_deg_per_s);

}  // namespace hector::mission
