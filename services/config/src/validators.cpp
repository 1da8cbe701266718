#include "hector/config/validators.hpp"

#include <regex>

#include "hector/proto/document.pb.h"
#include "hector/proto/mission.pb.h"

namespace hector::config {

namespace {

void ValidateWaypoint(const doc::Waypoint& w, Checker c) {
  c.InRange("latitude_deg", w.latitude_deg(), -90.0, 90.0);
  c.InRange("longitude_deg", w.longitude_deg(), -180.0, 180.0);
  // Dead Sea shore to the highest heliports: outside this a typo is far likelier than a site.
  c.InRange("ground_elevation_m", w.ground_elevation_m(), -500.0, 9000.0);
}

/// True airspeed limits of any helicopter mission element (VNE of the Bo 105 is ~ 75 m/s CAS).
void ValidateAirspeed(Checker& c, double v) { c.InRange("airspeed_m_per_s", v, 0.1, 100.0); }

void ValidateTask(const doc::TaskElement& t, Checker c) {
  using E = doc::TaskElement;
  switch (t.element_case()) {
    case E::ELEMENT_NOT_SET:
      c.Check(false, "element", "", "a task element must set exactly one of ground_idle, hover, "
                                    "vertical_climb, vertical_descent, climbing_flight, cruise, "
                                    "loiter, descent, landing, payload_change");
      break;
    case E::kGroundIdle: {
      auto s = c.Child("ground_idle");
      s.Positive("duration_s", t.ground_idle().duration_s());
      s.InRange("power_fraction", t.ground_idle().power_fraction(), 0.0, 1.0);
      break;
    }
    case E::kHover: {
      auto s = c.Child("hover");
      s.Positive("duration_s", t.hover().duration_s());
      s.InRange("height_agl_m", t.hover().height_agl_m(), 0.0, 3000.0);
      break;
    }
    case E::kVerticalClimb: {
      auto s = c.Child("vertical_climb");
      s.InRange("target_height_agl_m", t.vertical_climb().target_height_agl_m(), 0.0, 3000.0);
      s.InRange("rate_m_per_s", t.vertical_climb().rate_m_per_s(), 0.0, 10.0);
      break;
    }
    case E::kVerticalDescent: {
      auto s = c.Child("vertical_descent");
      s.InRange("target_height_agl_m", t.vertical_descent().target_height_agl_m(), 0.0, 3000.0);
      s.InRange("rate_m_per_s", t.vertical_descent().rate_m_per_s(), 0.0, 10.0);
      break;
    }
    case E::kClimbingFlight: {
      auto s = c.Child("climbing_flight");
      ValidateAirspeed(s, t.climbing_flight().airspeed_m_per_s());
      s.InRange("target_altitude_agl_m", t.climbing_flight().target_altitude_agl_m(), 0.0, 6000.0);
      s.InRange("rate_m_per_s", t.climbing_flight().rate_m_per_s(), 0.0, 15.0);
      break;
    }
    case E::kCruise: {
      auto s = c.Child("cruise");
      s.Check(t.cruise().has_to(), "to", "", "a cruise leg needs its destination waypoint `to`");
      if (t.cruise().has_to()) ValidateWaypoint(t.cruise().to(), s.Child("to"));
      s.InRange("altitude_agl_m", t.cruise().altitude_agl_m(), 0.0, 6000.0);
      ValidateAirspeed(s, t.cruise().airspeed_m_per_s());
      break;
    }
    case E::kLoiter: {
      auto s = c.Child("loiter");
      s.Check(t.loiter().has_centre(), "centre", "", "a loiter needs its centre waypoint");
      if (t.loiter().has_centre()) ValidateWaypoint(t.loiter().centre(), s.Child("centre"));
      s.Positive("radius_m", t.loiter().radius_m());
      ValidateAirspeed(s, t.loiter().airspeed_m_per_s());
      s.InRange("altitude_agl_m", t.loiter().altitude_agl_m(), 0.0, 6000.0);
      s.Positive("duration_s", t.loiter().duration_s());
      s.InRange("turn_rate_deg_per_s", t.loiter().turn_rate_deg_per_s(), 0.0, 20.0);
      break;
    }
    case E::kDescent: {
      auto s = c.Child("descent");
      ValidateAirspeed(s, t.descent().airspeed_m_per_s());
      s.InRange("target_altitude_agl_m", t.descent().target_altitude_agl_m(), 0.0, 6000.0);
      s.InRange("rate_m_per_s", t.descent().rate_m_per_s(), 0.0, 15.0);
      break;
    }
    case E::kLanding: {
      auto s = c.Child("landing");
      s.InRange("duration_s", t.landing().duration_s(), 0.0, 600.0);
      break;
    }
    case E::kPayloadChange: {
      auto s = c.Child("payload_change");
      s.Check(t.payload_change().delta_kg() != 0.0, "delta_kg", t.payload_change().delta_kg(),
              "delta_kg != 0 (+ pick-up, - drop-off)");
      s.InRange("delta_kg", t.payload_change().delta_kg(), -2000.0, 2000.0);
      break;
    }
  }
}

void ValidateMission(const google::protobuf::Message& message, Checker& c) {
  const auto& m = dynamic_cast<const doc::Mission&>(message);
  c.Check(!m.aircraft().empty(), "aircraft", "\"\"",
          "the mission must name its aircraft document (path relative to this file)");
  if (m.has_ambient()) {
    auto a = c.Child("ambient");
    a.InRange("isa_deviation_K", m.ambient().isa_deviation_k(), -60.0, 60.0);
    if (m.ambient().has_wind()) {
      auto w = a.Child("wind");
      w.InRange("speed_m_per_s", m.ambient().wind().speed_m_per_s(), 0.0, 50.0);
      w.Check(m.ambient().wind().from_direction_deg() >= 0.0 &&
                  m.ambient().wind().from_direction_deg() < 360.0,
              "from_direction_deg", m.ambient().wind().from_direction_deg(),
              "0 <= from_direction_deg < 360");
    }
  }
  c.InRange("time_step_s", m.time_step_s(), 0.0, 60.0);
  if (m.has_defaults()) {
    auto d = c.Child("defaults");
    d.InRange("climb_rate_m_per_s", m.defaults().climb_rate_m_per_s(), 0.0, 15.0);
    d.InRange("descent_rate_m_per_s", m.defaults().descent_rate_m_per_s(), 0.0, 15.0);
    d.InRange("vertical_rate_m_per_s", m.defaults().vertical_rate_m_per_s(), 0.0, 1.5);
    d.InRange("turn_rate_deg_per_s", m.defaults().turn_rate_deg_per_s(), 0.0, 20.0);
  }
  if (m.has_reserve()) {
    auto r = c.Child("reserve");
    switch (m.reserve().policy_case()) {
      case doc::ReservePolicy::kFixedKg:
        r.InRange("fixed_kg", m.reserve().fixed_kg(), 0.0, 2000.0);
        break;
      case doc::ReservePolicy::kTimeS:
        r.InRange("time_s", m.reserve().time_s(), 0.0, 7200.0);
        break;
      case doc::ReservePolicy::kFraction:
        r.InRange("fraction", m.reserve().fraction(), 0.0, 1.0);
        break;
      case doc::ReservePolicy::POLICY_NOT_SET:
        r.Check(false, "policy", "", "reserve must set one of fixed_kg, time_s, fraction");
        break;
    }
  }
  c.InRange("initial_payload_kg", m.initial_payload_kg(), 0.0, 2000.0);
  c.Check(m.has_origin(), "origin", "", "the mission needs its take-off waypoint `origin`");
  if (m.has_origin()) ValidateWaypoint(m.origin(), c.Child("origin"));
  c.Check(m.tasks_size() > 0, "tasks", "0 tasks", "a mission has at least one task element");
  for (int i = 0; i < m.tasks_size(); ++i) ValidateTask(m.tasks(i), c.Child("tasks", i));
}

}  // namespace

void ValidateHeader(const google::protobuf::Message& message, const std::string& expected_kind,
                    Checker& c) {
  const auto& h = dynamic_cast<const doc::DocumentHeader&>(message);
  c.Check(h.kind() == expected_kind, "kind", "\"" + h.kind() + "\"",
          "kind must be \"" + expected_kind + "\" for this document type");
  static const std::regex kName("[a-z0-9][a-z0-9._-]*");
  c.Check(std::regex_match(h.name(), kName), "name", "\"" + h.name() + "\"",
          "name matches [a-z0-9][a-z0-9._-]*");
  c.Check(h.version() >= 1, "version", std::to_string(h.version()), "version >= 1");
  for (int i = 0; i < h.provenance_size(); ++i) {
    auto p = c.Child("provenance", i);
    p.Check(!h.provenance(i).source().empty(), "source", "\"\"",
            "each provenance entry names its source (paper, report, data set or \"assumed\")");
  }
}

const std::map<std::string, DocumentType>& DocumentTypes() {
  static const std::map<std::string, DocumentType> kTypes = {
      {doc::Mission::descriptor()->full_name(),
       {"mission", doc::Mission::descriptor(), ValidateMission}},
  };
  return kTypes;
}

}  // namespace hector::config
