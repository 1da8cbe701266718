#include "hector/mission/flight_path.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <variant>

#include "hector/common/errors.hpp"
#include "hector/common/isa.hpp"
#include "hector/common/units.hpp"

namespace hector::mission {

namespace {

using units::kDegPerRad;
constexpr double kAltitudeTolerance_m = 1e-6;
constexpr double kHeadingTolerance_deg = 1e-6;

std::string Num(double v) { return std::to_string(v); }

/// Horizontal airspeed V cos γ for true airspeed V and vertical speed vz (sin γ = vz / V).
double HorizontalAirspeed(double airspeed_m_per_s, double vertical_m_per_s, int task) {
  if (std::abs(vertical_m_per_s) >= airspeed_m_per_s) {
    throw ModelError("flight_path", "tasks[" + std::to_string(task) + "].rate_m_per_s",
                     Num(vertical_m_per_s), "|climb rate| < airspeed " + Num(airspeed_m_per_s));
  }
  return std::sqrt(airspeed_m_per_s * airspeed_m_per_s - vertical_m_per_s * vertical_m_per_s);
}

/// Builds pieces task by task, carrying the aircraft state.
class Builder {
 public:
  explicit Builder(const Mission& m) : m_(m) {
    pos_ = {m.origin.latitude_deg, m.origin.longitude_deg};
    elevation_m_ = m.origin.ground_elevation_m;
    payload_kg_ = m.initial_payload_kg;
  }

  std::vector<PathPiece> Run() {
    for (task_ = 0; task_ < static_cast<int>(m_.tasks.size()); ++task_) {
      label_ = m_.tasks[task_].label;
      std::visit([this](const auto& t) { Do(t); }, m_.tasks[task_].data);
    }
    return std::move(pieces_);
  }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& value,
                         const std::string& rule) const {
    throw ModelError("flight_path", "tasks[" + std::to_string(task_) + "]." + field, value, rule);
  }

  PathPiece NewPiece(SegmentKind kind, PathPiece::Geometry geometry) const {
    PathPiece p;
    p.kind = kind;
    p.geometry = geometry;
    p.task_index = task_;
    p.task_label = label_;
    if (task_ >= 0 && static_cast<size_t>(task_) < m_.tasks.size()) {
      p.time_step_s = m_.tasks[static_cast<size_t>(task_)].time_step_s;
    }
    p.t_start_s = t_s_;
    p.payload_kg = payload_kg_;
    p.start = pos_;
    p.heading_deg = heading_deg_;
    p.agl_start_m = agl_m_;
    p.elevation_start_m = elevation_m_;
    p.elevation_end_m = elevation_m_;
    return p;
  }

  void Push(PathPiece p) {
    if (p.duration_s <= 0.0) return;
    PathState end = p.At(p.duration_s);
    pos_ = end.position;
    agl_m_ = end.altitude_agl_m;
    elevation_m_ = end.ground_elevation_m;
    heading_deg_ = end.heading_deg;
    track_deg_ = end.track_deg;
    t_s_ = p.t_end_s();
    forward_ = p.geometry != PathPiece::Geometry::kStationary;
    pieces_.push_back(std::move(p));
  }

  void Stationary(SegmentKind kind, double duration_s, double agl_rate_m_per_s, bool ige = false,
                  double idle_fraction = 0.0) {
    auto p = NewPiece(kind, PathPiece::Geometry::kStationary);
    p.duration_s = duration_s;
    p.agl_rate_m_per_s = agl_rate_m_per_s;
    p.in_ground_effect = ige;
    p.idle_power_fraction = idle_fraction;
    Push(std::move(p));
  }

  /// Vertical move to `height_m` at `rate_m_per_s` (> 0).
  void Vertical(SegmentKind kind, double height_m, double rate_m_per_s, bool ige = false) {
    const double dh = height_m - agl_m_;
    if (std::abs(dh) <= kAltitudeTolerance_m) return;
    Stationary(kind, std::abs(dh) / rate_m_per_s, dh > 0 ? rate_m_per_s : -rate_m_per_s, ige);
  }

  /// Wind triangle on a straight track: ground speed and crab angle (heading - track).
  void WindTriangle(double track_deg, double horizontal_airspeed, double* ground_speed,
                    double* crab_deg) const {
    *ground_speed = horizontal_airspeed;
    *crab_deg = 0.0;
    if (m_.wind_speed_m_per_s <= 0.0) return;
    const double rel = (m_.wind_from_direction_deg - track_deg) / kDegPerRad;
    const double cross = -m_.wind_speed_m_per_s * std::sin(rel);  // + toward the right of track
    const double along = -m_.wind_speed_m_per_s * std::cos(rel);  // + tailwind
    if (std::abs(cross) >= horizontal_airspeed) {
      Fail("airspeed_m_per_s", Num(horizontal_airspeed), "airspeed above the cross-wind component");
    }
    const double crab = -std::asin(cross / horizontal_airspeed);
    *crab_deg = crab * kDegPerRad;
    *ground_speed = horizontal_airspeed * std::cos(crab) + along;
    if (*ground_speed <= 0.0) Fail("airspeed_m_per_s", Num(horizontal_airspeed), "airspeed above the headwind");
  }

  /// Straight piece along the geodesic from here at `track_deg`, for `duration_s`, climbing at
  /// `vz` (AGL rate); ground elevation goes linearly to `elevation_end_m`.
  void Straight(SegmentKind kind, double track_deg, double duration_s, double airspeed, double vz,
                double elevation_end_m) {
    if (duration_s <= 0.0) return;
    auto p = NewPiece(kind, PathPiece::Geometry::kStraight);
    p.airspeed_m_per_s = airspeed;
    p.horizontal_airspeed_m_per_s = HorizontalAirspeed(airspeed, vz, task_);
    WindTriangle(track_deg, p.horizontal_airspeed_m_per_s, &p.ground_speed_m_per_s, &p.crab_deg);
    p.duration_s = duration_s;
    p.agl_rate_m_per_s = vz;
    p.heading_deg = track_deg;
    p.length_m = p.ground_speed_m_per_s * duration_s;
    p.elevation_end_m = elevation_end_m;
    p.line = GeographicLib::Geodesic::WGS84().Line(pos_.latitude_deg, pos_.longitude_deg,
                                                    track_deg);
    Push(std::move(p));
  }

  /// Arc from here at the current track, turning by `angle_deg` (> 0) in `direction`, radius from
  /// the turn rate.
  void Arc(SegmentKind kind, double direction, double airspeed, double radius_m, double duration_s) {
    if (duration_s <= 0.0) return;
    auto p = NewPiece(kind, PathPiece::Geometry::kArc);
    p.airspeed_m_per_s = airspeed;
    p.horizontal_airspeed_m_per_s = airspeed;
    p.ground_speed_m_per_s = airspeed;  // wind drift in turns and orbits neglected
    p.radius_m = radius_m;
    p.direction = direction;
    p.duration_s = duration_s;
    p.length_m = airspeed * duration_s;
    p.heading_deg = track_deg_;
    auto c = SolveDirect(pos_, track_deg_ + 90.0 * direction, radius_m);
    p.centre = c.position;
    p.start_bearing_deg = SolveInverse(p.centre, pos_).initial_azimuth_deg;
    Push(std::move(p));
  }

  double TurnRadius(double airspeed) const {
    return airspeed / (m_.defaults.turn_rate_deg_per_s / kDegPerRad);
  }

  /// A coordinated turn (when in forward flight) so that the track points at `target`; on the
  /// ground or in hover the helicopter turns on the spot.
  void TurnToward(const GeoPosition& target, double airspeed) {
    const double course = SolveInverse(pos_, target).initial_azimuth_deg;
    if (!forward_) {
      heading_deg_ = track_deg_ = course;
      return;
    }
    const double r = TurnRadius(airspeed);
    double delta = AngleDifference_deg(track_deg_, course);
    if (std::abs(delta) <= kHeadingTolerance_deg) return;
    const double direction = delta > 0 ? 1.0 : -1.0;
    double angle = std::abs(delta);
    // Fixed point: the course is re-aimed from the turn's exit point.
    for (int i = 0; i < 8; ++i) {
      auto c = SolveDirect(pos_, track_deg_ + 90.0 * direction, r);
      double b0 = SolveInverse(c.position, pos_).initial_azimuth_deg;
      auto exit = SolveDirect(c.position, b0 + direction * angle, r);
      double course_exit = SolveInverse(exit.position, target).initial_azimuth_deg;
      double next = NormalizeAzimuth_deg(direction * AngleDifference_deg(track_deg_, course_exit));
      if (std::abs(next - angle) < 1e-9) break;
      angle = next;
    }
    Arc(SegmentKind::kTurn, direction, airspeed, r, angle / m_.defaults.turn_rate_deg_per_s);
  }

  /// Level leg (after any altitude transition at the default rate) to `to` at `agl_m`, stopping
  /// `stop_short_m` before it (top of descent).
  void Leg(const Waypoint& to, double agl_m, double airspeed, double stop_short_m) {
    const GeoPosition target{to.latitude_deg, to.longitude_deg};
    TurnToward(target, airspeed);
    auto inv = SolveInverse(pos_, target);
    const double e0 = elevation_m_;
    const double total = inv.distance_m;
    auto elevation_at = [&](double s) {
      return total > 0.0 ? e0 + (to.ground_elevation_m - e0) * std::min(1.0, s / total) : e0;
    };
    double flown = 0.0;
    const double dh = agl_m - agl_m_;
    if (std::abs(dh) > kAltitudeTolerance_m) {
      const double rate = dh > 0 ? m_.defaults.climb_rate_m_per_s : m_.defaults.descent_rate_m_per_s;
      const double duration = std::abs(dh) / rate;
      double vg = 0.0, crab = 0.0;
      WindTriangle(inv.initial_azimuth_deg, HorizontalAirspeed(airspeed, rate, task_), &vg, &crab);
      flown = vg * duration;
      Straight(dh > 0 ? SegmentKind::kClimb : SegmentKind::kDescent, inv.initial_azimuth_deg,
               duration, airspeed, dh > 0 ? rate : -rate, elevation_at(flown));
      inv = SolveInverse(pos_, target);
    }
    const double remaining = total - flown - stop_short_m;
    if (remaining < -1e-3) {
      Fail("cruise.to", to.name, "the leg (" + Num(total) + " m) must be longer than its "
                                 "altitude transition and descent (" + Num(flown + stop_short_m) + " m)");
    }
    double vg = 0.0, crab = 0.0;
    WindTriangle(inv.initial_azimuth_deg, airspeed, &vg, &crab);
    Straight(SegmentKind::kCruise, inv.initial_azimuth_deg, std::max(0.0, remaining) / vg,
             airspeed, 0.0, elevation_at(total - stop_short_m));
  }

  /// The next task element after the current one, skipping payload changes.
  const TaskData* NextFlying() const {
    for (int i = task_ + 1; i < static_cast<int>(m_.tasks.size()); ++i) {
      if (!std::holds_alternative<PayloadChangeTask>(m_.tasks[i].data)) return &m_.tasks[i].data;
    }
    return nullptr;
  }

  /// The next waypoint of the mission (a cruise destination or a loiter centre).
  std::optional<Waypoint> NextWaypoint() const {
    for (int i = task_ + 1; i < static_cast<int>(m_.tasks.size()); ++i) {
      if (const auto* c = std::get_if<CruiseTask>(&m_.tasks[i].data)) return c->to;
      if (const auto* l = std::get_if<LoiterTask>(&m_.tasks[i].data)) return l->centre;
    }
    return std::nullopt;
  }

  void RequireOnGround(const std::string& what) const {
    if (agl_m_ > kAltitudeTolerance_m) {
      Fail(what, Num(agl_m_) + " m AGL", "needs the helicopter on the ground (land first)");
    }
  }
  void RequireAirborne(const std::string& what) const {
    if (agl_m_ <= kAltitudeTolerance_m) {
      Fail(what, "0 m AGL", "forward flight needs the helicopter airborne (take off first)");
    }
  }

  void Do(const GroundIdleTask& t) {
    RequireOnGround("ground_idle");
    Stationary(SegmentKind::kGroundIdle, t.duration_s, 0.0, true, t.power_fraction);
  }
  void Do(const HoverTask& t) {
    Vertical(t.height_agl_m > agl_m_ ? SegmentKind::kVerticalClimb : SegmentKind::kVerticalDescent,
             t.height_agl_m, m_.defaults.vertical_rate_m_per_s, t.in_ground_effect);
    Stationary(SegmentKind::kHover, t.duration_s, 0.0, t.in_ground_effect);
  }
  void Do(const VerticalClimbTask& t) {
    if (t.target_height_agl_m < agl_m_) {
      Fail("vertical_climb.target_height_agl_m", Num(t.target_height_agl_m),
           "above the current height " + Num(agl_m_) + " m");
    }
    Vertical(SegmentKind::kVerticalClimb, t.target_height_agl_m, t.rate_m_per_s);
  }
  void Do(const VerticalDescentTask& t) {
    if (t.target_height_agl_m > agl_m_) {
      Fail("vertical_descent.target_height_agl_m", Num(t.target_height_agl_m),
           "below the current height " + Num(agl_m_) + " m");
    }
    Vertical(SegmentKind::kVerticalDescent, t.target_height_agl_m, t.rate_m_per_s);
  }
  void Do(const ClimbingFlightTask& t) {
    const double dh = t.target_altitude_agl_m - agl_m_;
    if (dh <= 0.0) {
      Fail("climbing_flight.target_altitude_agl_m", Num(t.target_altitude_agl_m),
           "above the current altitude " + Num(agl_m_) + " m AGL");
    }
    auto next = NextWaypoint();
    double elevation_end = elevation_m_;
    const double duration = dh / t.rate_m_per_s;
    if (next) {
      const GeoPosition target{next->latitude_deg, next->longitude_deg};
      TurnToward(target, t.airspeed_m_per_s);
      auto inv = SolveInverse(pos_, target);
      double vg = 0.0, crab = 0.0;
      WindTriangle(inv.initial_azimuth_deg, HorizontalAirspeed(t.airspeed_m_per_s, t.rate_m_per_s, task_),
                   &vg, &crab);
      const double s = vg * duration;
      if (s > inv.distance_m) {
        Fail("climbing_flight.target_altitude_agl_m", Num(t.target_altitude_agl_m),
             "reached before the next waypoint " + next->name + " (" + Num(inv.distance_m) + " m away)");
      }
      elevation_end = elevation_m_ + (next->ground_elevation_m - elevation_m_) * s / inv.distance_m;
      track_deg_ = inv.initial_azimuth_deg;
    }
    Straight(SegmentKind::kClimb, track_deg_, duration, t.airspeed_m_per_s, t.rate_m_per_s,
             elevation_end);
  }
  void Do(const CruiseTask& t) {
    RequireAirborne("cruise");
    double stop_short = 0.0;
    const auto* next = NextFlying();
    if (const auto* d = next ? std::get_if<DescentTask>(next) : nullptr) {
      const double dh = t.altitude_agl_m - d->target_altitude_agl_m;
      if (dh <= 0.0) {
        Fail("cruise.altitude_agl_m", Num(t.altitude_agl_m),
             "above the following descent's target " + Num(d->target_altitude_agl_m) + " m");
      }
      const double vh = HorizontalAirspeed(d->airspeed_m_per_s, d->rate_m_per_s, task_ + 1);
      const GeoPosition target{t.to.latitude_deg, t.to.longitude_deg};
      double vg = 0.0, crab = 0.0;
      WindTriangle(SolveInverse(pos_, target).final_azimuth_deg, vh, &vg, &crab);
      stop_short = vg * dh / d->rate_m_per_s;
    }
    Leg(t.to, t.altitude_agl_m, t.airspeed_m_per_s, stop_short);
    destination_ = stop_short > 0.0 ? std::optional<Waypoint>(t.to) : std::nullopt;
  }
  void Do(const DescentTask& t) {
    RequireAirborne("descent");
    const double dh = agl_m_ - t.target_altitude_agl_m;
    if (dh <= 0.0) {
      Fail("descent.target_altitude_agl_m", Num(t.target_altitude_agl_m),
           "below the current altitude " + Num(agl_m_) + " m AGL");
    }
    const double duration = dh / t.rate_m_per_s;
    double elevation_end = elevation_m_;
    if (destination_) {
      const GeoPosition target{destination_->latitude_deg, destination_->longitude_deg};
      track_deg_ = SolveInverse(pos_, target).initial_azimuth_deg;
      elevation_end = destination_->ground_elevation_m;
    }
    Straight(SegmentKind::kDescent, track_deg_, duration, t.airspeed_m_per_s, -t.rate_m_per_s,
             elevation_end);
    destination_.reset();
  }
  void Do(const LoiterTask& t) {
    RequireAirborne("loiter");
    const double v = t.airspeed_m_per_s;
    const double dir = t.counter_clockwise ? -1.0 : 1.0;
    const double r = t.radius_m;
    const GeoPosition centre{t.centre.latitude_deg, t.centre.longitude_deg};
    const double turn_rate_deg_per_s = v / r * kDegPerRad;
    if (t.racetrack_straight_length_m <= 0.0) {
      // Circle: straight ingress to the tangent point, then the orbit (no heading jump).
      auto from_centre = SolveInverse(centre, pos_);
      if (from_centre.distance_m < r) {
        Fail("loiter.centre", t.centre.name, "the helicopter must start outside the orbit (" +
                                                 Num(from_centre.distance_m) + " m < radius " +
                                                 Num(r) + " m)");
      }
      const double bearing = from_centre.initial_azimuth_deg +
                             dir * std::acos(r / from_centre.distance_m) * kDegPerRad;
      auto tangent = SolveDirect(centre, bearing, r);
      Waypoint entry{t.centre.name + " orbit entry", tangent.position.latitude_deg,
                     tangent.position.longitude_deg, t.centre.ground_elevation_m};
      Leg(entry, t.altitude_agl_m, v, 0.0);
      track_deg_ = NormalizeAzimuth_deg(bearing + 90.0 * dir);
      Arc(SegmentKind::kLoiter, dir, v, r, t.duration_s);
      return;
    }
    // Racetrack: fly to the start of the inbound straight (on the pattern's outer side), turn onto
    // it, then alternate straights and semicircles from where the helicopter actually is.
    const double l = t.racetrack_straight_length_m;
    const double a = t.racetrack_orientation_deg;
    auto side = SolveDirect(centre, a - 90.0 * dir, r);
    auto start = SolveDirect(side.position, a + 180.0, l / 2.0);
    Waypoint entry{t.centre.name + " racetrack entry", start.position.latitude_deg,
                   start.position.longitude_deg, t.centre.ground_elevation_m};
    Leg(entry, t.altitude_agl_m, v, 0.0);
    auto end_inbound = SolveDirect(start.position, a, l);
    TurnToward(end_inbound.position, v);
    double left = t.duration_s;
    const double straight_s = l / v;
    const double semicircle_s = 180.0 / turn_rate_deg_per_s;
    while (left > 1e-9) {
      const double s = std::min(left, straight_s);
      Straight(SegmentKind::kLoiter, track_deg_, s, v, 0.0, elevation_m_);
      left -= s;
      if (left <= 1e-9) break;
      const double c = std::min(left, semicircle_s);
      Arc(SegmentKind::kLoiter, dir, v, r, c);
      left -= c;
    }
  }
  void Do(const LandingTask& t) {
    if (agl_m_ > kAltitudeTolerance_m) {
      const double rate = t.duration_s > 0.0 ? agl_m_ / t.duration_s : m_.defaults.vertical_rate_m_per_s;
      Vertical(SegmentKind::kLanding, 0.0, rate, true);
    } else {
      Stationary(SegmentKind::kLanding, t.duration_s, 0.0, true);
    }
    agl_m_ = 0.0;
  }
  void Do(const PayloadChangeTask& t) {
    payload_kg_ += t.delta_kg;
    if (payload_kg_ < -1e-9) {
      Fail("payload_change.delta_kg", Num(t.delta_kg), "payload in effect >= 0");
    }
  }

  const Mission& m_;
  std::vector<PathPiece> pieces_;
  int task_ = 0;
  std::string label_;
  GeoPosition pos_;
  double agl_m_ = 0.0;
  double elevation_m_ = 0.0;
  double heading_deg_ = 0.0;
  double track_deg_ = 0.0;
  double t_s_ = 0.0;
  double payload_kg_ = 0.0;
  bool forward_ = false;
  std::optional<Waypoint> destination_;
};

}  // namespace

std::string_view SegmentKindName(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::kGroundIdle: return "ground_idle";
    case SegmentKind::kHover: return "hover";
    case SegmentKind::kVerticalClimb: return "vertical_climb";
    case SegmentKind::kVerticalDescent: return "vertical_descent";
    case SegmentKind::kClimb: return "climb";
    case SegmentKind::kCruise: return "cruise";
    case SegmentKind::kTurn: return "turn";
    case SegmentKind::kLoiter: return "loiter";
    case SegmentKind::kDescent: return "descent";
    case SegmentKind::kLanding: return "landing";
  }
  return "unknown";
}

PathState PathPiece::At(double t_local_s) const {
  PathState s;
  const double t = std::clamp(t_local_s, 0.0, duration_s);
  s.altitude_agl_m = agl_start_m + agl_rate_m_per_s * t;
  s.airspeed_m_per_s = airspeed_m_per_s;
  s.horizontal_airspeed_m_per_s = horizontal_airspeed_m_per_s;
  s.ground_speed_m_per_s = ground_speed_m_per_s;
  const double fraction = duration_s > 0.0 ? t / duration_s : 0.0;
  s.ground_elevation_m = elevation_start_m + (elevation_end_m - elevation_start_m) * fraction;
  s.climb_rate_m_per_s =
      agl_rate_m_per_s + (duration_s > 0.0 ? (elevation_end_m - elevation_start_m) / duration_s : 0.0);
  s.distance_m = ground_speed_m_per_s * t;
  switch (geometry) {
    case Geometry::kStationary:
      s.position = start;
      s.heading_deg = s.track_deg = heading_deg;
      s.climb_rate_m_per_s = agl_rate_m_per_s;
      break;
    case Geometry::kStraight: {
      double azi = 0.0;
      line->Position(s.distance_m, s.position.latitude_deg, s.position.longitude_deg, azi);
      s.track_deg = NormalizeAzimuth_deg(azi);
      s.heading_deg = NormalizeAzimuth_deg(azi + crab_deg);
      break;
    }
    case Geometry::kArc: {
      const double rate_deg_per_s = horizontal_airspeed_m_per_s / radius_m * kDegPerRad;
      const double bearing = start_bearing_deg + direction * rate_deg_per_s * t;
      auto p = SolveDirect(centre, bearing, radius_m);
      s.position = p.position;
      // The forward azimuth at the point of the radial geodesic, turned by 90 deg.
      s.track_deg = s.heading_deg = NormalizeAzimuth_deg(p.azimuth_deg + 90.0 * direction);
      s.turn_rate_deg_per_s = direction * rate_deg_per_s;
      break;
    }
  }
  return s;
}

FlightPath FlightPath::Build(const Mission& mission) {
  if (!(mission.defaults.turn_rate_deg_per_s > 0.0)) {
    throw ModelError("flight_path", "defaults.turn_rate_deg_per_s",
                     Num(mission.defaults.turn_rate_deg_per_s), "turn rate > 0");
  }
  FlightPath path;
  path.pieces_ = Builder(mission).Run();
  return path;
}

double FlightPath::duration_s() const { return pieces_.empty() ? 0.0 : pieces_.back().t_end_s(); }

double FlightPath::range_m() const {
  double r = 0.0;
  for (const auto& p : pieces_) r += p.length_m;
  return r;
}

double CoordinatedBank_deg(double airspeed_m_per_s, double turn_rate_deg_per_s) {
  return std::atan(airspeed_m_per_s * turn_rate_deg_per_s / kDegPerRad / isa::kGravity_m_per_s2) *
         kDegPerRad;
}

}  // namespace hector::mission
