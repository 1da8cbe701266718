#include "hector/mission/mission_loader.hpp"

#include <cmath>
#include <filesystem>

#include "hector/config/document.hpp"
#include "hector/proto/mission.pb.h"
#include "hector/common/units.hpp"

namespace hector::mission {

namespace {

Waypoint ToWaypoint(const doc::Waypoint& w) {
  return {w.name(), w.latitude_deg(), w.longitude_deg(), w.ground_elevation_m()};
}

double Or(double value, double fallback) { return value > 0.0 ? value : fallback; }

TaskData ToTask(const doc::TaskElement& t, const MissionDefaults& d) {
  using E = doc::TaskElement;
  switch (t.element_case()) {
    case E::kGroundIdle:
      return GroundIdleTask{t.ground_idle().duration_s(), Or(t.ground_idle().power_fraction(), 0.2)};
    case E::kHover:
      return HoverTask{t.hover().duration_s(), t.hover().height_agl_m(),
                       t.hover().in_ground_effect()};
    case E::kVerticalClimb: {
      const auto& v = t.vertical_climb();
      return VerticalClimbTask{v.target_height_agl_m(),
                               v.has_rate_m_per_s() ? v.rate_m_per_s() : d.vertical_rate_m_per_s};
    }
    case E::kVerticalDescent: {
      const auto& v = t.vertical_descent();
      return VerticalDescentTask{v.target_height_agl_m(),
                                 v.has_rate_m_per_s() ? v.rate_m_per_s() : d.vertical_rate_m_per_s};
    }
    case E::kClimbingFlight: {
      const auto& c = t.climbing_flight();
      return ClimbingFlightTask{c.airspeed_m_per_s(), c.target_altitude_agl_m(),
                                c.has_rate_m_per_s() ? c.rate_m_per_s() : d.climb_rate_m_per_s};
    }
    case E::kCruise:
      return CruiseTask{ToWaypoint(t.cruise().to()), t.cruise().altitude_agl_m(),
                        t.cruise().airspeed_m_per_s()};
    case E::kLoiter: {
      const auto& l = t.loiter();
      LoiterTask o;
      o.centre = ToWaypoint(l.centre());
      o.airspeed_m_per_s = l.airspeed_m_per_s();
      // Radius from airspeed and turn rate when only the turn rate is given (r = V / ω).
      o.radius_m = l.radius_m() > 0.0 ? l.radius_m()
                                      : l.airspeed_m_per_s() / (l.turn_rate_deg_per_s() * units::kRadPerDeg);
      o.altitude_agl_m = l.altitude_agl_m();
      o.duration_s = l.duration_s();
      if (l.has_racetrack()) {
        o.racetrack_straight_length_m = l.racetrack().straight_length_m();
        o.racetrack_orientation_deg = l.racetrack().orientation_deg();
      }
      o.counter_clockwise = l.counter_clockwise();
      return o;
    }
    case E::kDescent: {
      const auto& s = t.descent();
      return DescentTask{s.airspeed_m_per_s(), s.target_altitude_agl_m(),
                         s.has_rate_m_per_s() ? s.rate_m_per_s() : d.descent_rate_m_per_s};
    }
    case E::kLanding:
      return LandingTask{t.landing().duration_s()};
    case E::kPayloadChange:
      return PayloadChangeTask{t.payload_change().delta_kg(), t.payload_change().label()};
    case E::ELEMENT_NOT_SET:
      break;
  }
  return LandingTask{};  // unreachable for a validated document
}

LoadedMission Convert(const std::string& path, config::LoadedDocument doc);

}  // namespace

LoadedMission LoadMission(const std::string& path) {
  return Convert(path, config::LoadDocument(path));
}

LoadedMission ParseMission(const std::string& path, const std::string& text) {
  return Convert(path, config::ParseDocument(path, text));
}

namespace {

LoadedMission Convert(const std::string& path, config::LoadedDocument doc) {
  LoadedMission out;
  out.diagnostics = std::move(doc.diagnostics);
  if (doc.ok() && doc.type_name != doc::Mission::descriptor()->full_name()) {
    out.diagnostics.push_back({config::Diagnostic::Severity::kError, {path, 1, 1}, "proto-message",
                               "value " + doc.type_name + " violates: a mission document "
                               "(hector.doc.Mission)"});
  }
  if (!doc.ok() || config::HasErrors(out.diagnostics)) return out;
  const auto& m = dynamic_cast<const doc::Mission&>(*doc.message);
  Mission r;
  r.name = m.header().name();
  r.aircraft_path =
      (std::filesystem::path(path).parent_path() / m.aircraft()).lexically_normal().string();
  r.origin = ToWaypoint(m.origin());
  r.isa_deviation_K = m.ambient().isa_deviation_k();
  r.wind_speed_m_per_s = m.ambient().wind().speed_m_per_s();
  r.wind_from_direction_deg = m.ambient().wind().from_direction_deg();
  r.time_step_s = Or(m.time_step_s(), 5.0);
  r.defaults.climb_rate_m_per_s = Or(m.defaults().climb_rate_m_per_s(), 5.0);
  r.defaults.descent_rate_m_per_s = Or(m.defaults().descent_rate_m_per_s(), 5.0);
  r.defaults.vertical_rate_m_per_s = Or(m.defaults().vertical_rate_m_per_s(), 1.5);
  r.defaults.turn_rate_deg_per_s = Or(m.defaults().turn_rate_deg_per_s(), 5.0);
  r.initial_payload_kg = m.initial_payload_kg();
  r.mass_model = m.mass_model();
  {
    using R = ReservePolicy::Kind;
    switch (m.reserve().policy_case()) {
      case doc::ReservePolicy::kFixedKg: r.reserve = {R::kFixed, m.reserve().fixed_kg()}; break;
      case doc::ReservePolicy::kTimeS: r.reserve = {R::kTime, m.reserve().time_s()}; break;
      case doc::ReservePolicy::kFraction: r.reserve = {R::kFraction, m.reserve().fraction()}; break;
      case doc::ReservePolicy::POLICY_NOT_SET: break;
    }
  }
  for (const auto& t : m.tasks()) {
    r.tasks.push_back({t.label(), ToTask(t, r.defaults), t.time_step_s()});
  }
  out.mission = std::move(r);
  return out;
}

}  // namespace

}  // namespace hector::mission
