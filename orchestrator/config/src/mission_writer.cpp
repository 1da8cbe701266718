#include "hector/mission/mission_writer.hpp"

#include <google/protobuf/text_format.h>

#include <regex>
#include <variant>

#include "hector/common/errors.hpp"
#include "hector/proto/mission.pb.h"

namespace hector::mission {

namespace {

void SetWaypoint(const Waypoint& w, doc::Waypoint* out) {
  out->set_name(w.name);
  out->set_latitude_deg(w.latitude_deg);
  out->set_longitude_deg(w.longitude_deg);
  out->set_ground_elevation_m(w.ground_elevation_m);
}

struct TaskWriter {
  doc::TaskElement* t;
  void operator()(const GroundIdleTask& x) const {
    auto* e = t->mutable_ground_idle();
    e->set_duration_s(x.duration_s);
    e->set_power_fraction(x.power_fraction);
  }
  void operator()(const HoverTask& x) const {
    auto* e = t->mutable_hover();
    e->set_duration_s(x.duration_s);
    e->set_height_agl_m(x.height_agl_m);
    e->set_in_ground_effect(x.in_ground_effect);
  }
  void operator()(const VerticalClimbTask& x) const {
    auto* e = t->mutable_vertical_climb();
    e->set_target_height_agl_m(x.target_height_agl_m);
    e->set_rate_m_per_s(x.rate_m_per_s);
  }
  void operator()(const VerticalDescentTask& x) const {
    auto* e = t->mutable_vertical_descent();
    e->set_target_height_agl_m(x.target_height_agl_m);
    e->set_rate_m_per_s(x.rate_m_per_s);
  }
  void operator()(const ClimbingFlightTask& x) const {
    auto* e = t->mutable_climbing_flight();
    e->set_airspeed_m_per_s(x.airspeed_m_per_s);
    e->set_target_altitude_agl_m(x.target_altitude_agl_m);
    e->set_rate_m_per_s(x.rate_m_per_s);
  }
  void operator()(const CruiseTask& x) const {
    auto* e = t->mutable_cruise();
    SetWaypoint(x.to, e->mutable_to());
    e->set_altitude_agl_m(x.altitude_agl_m);
    e->set_airspeed_m_per_s(x.airspeed_m_per_s);
  }
  void operator()(const LoiterTask& x) const {
    auto* e = t->mutable_loiter();
    SetWaypoint(x.centre, e->mutable_centre());
    e->set_radius_m(x.radius_m);
    e->set_airspeed_m_per_s(x.airspeed_m_per_s);
    e->set_altitude_agl_m(x.altitude_agl_m);
    e->set_duration_s(x.duration_s);
    if (x.racetrack_straight_length_m > 0.0) {
      e->mutable_racetrack()->set_straight_length_m(x.racetrack_straight_length_m);
      e->mutable_racetrack()->set_orientation_deg(x.racetrack_orientation_deg);
    }
    e->set_counter_clockwise(x.counter_clockwise);
  }
  void operator()(const DescentTask& x) const {
    auto* e = t->mutable_descent();
    e->set_airspeed_m_per_s(x.airspeed_m_per_s);
    e->set_target_altitude_agl_m(x.target_altitude_agl_m);
    e->set_rate_m_per_s(x.rate_m_per_s);
  }
  void operator()(const LandingTask& x) const {
    t->mutable_landing()->set_duration_s(x.duration_s);
  }
  void operator()(const PayloadChangeTask& x) const {
    auto* e = t->mutable_payload_change();
    e->set_delta_kg(x.delta_kg);
    e->set_label(x.label);
  }
};

}  // namespace

std::string FormatMissionDocument(const Mission& m, const MissionDocumentInfo& info) {
  static const std::regex kName("[a-z0-9][a-z0-9._-]*");
  if (!std::regex_match(m.name, kName)) {
    throw ConfigError({}, "header.name", m.name, "name matches [a-z0-9][a-z0-9._-]*");
  }
  doc::Mission d;
  auto* h = d.mutable_header();
  h->set_kind("mission");
  h->set_name(m.name);
  h->set_version(1);
  h->set_description(info.description);
  for (const auto& [source, notes] : info.provenance) {
    auto* p = h->add_provenance();
    p->set_source(source);
    p->set_notes(notes);
  }
  d.set_aircraft(info.aircraft);
  d.mutable_ambient()->set_isa_deviation_k(m.isa_deviation_K);
  if (m.wind_speed_m_per_s > 0.0) {
    d.mutable_ambient()->mutable_wind()->set_speed_m_per_s(m.wind_speed_m_per_s);
    d.mutable_ambient()->mutable_wind()->set_from_direction_deg(m.wind_from_direction_deg);
  }
  d.set_time_step_s(m.time_step_s);
  auto* df = d.mutable_defaults();
  df->set_climb_rate_m_per_s(m.defaults.climb_rate_m_per_s);
  df->set_descent_rate_m_per_s(m.defaults.descent_rate_m_per_s);
  df->set_vertical_rate_m_per_s(m.defaults.vertical_rate_m_per_s);
  df->set_turn_rate_deg_per_s(m.defaults.turn_rate_deg_per_s);
  switch (m.reserve.kind) {
    case ReservePolicy::Kind::kFixed:
      d.mutable_reserve()->set_fixed_kg(m.reserve.value);
      break;
    case ReservePolicy::Kind::kTime:
      d.mutable_reserve()->set_time_s(m.reserve.value);
      break;
    case ReservePolicy::Kind::kFraction:
      d.mutable_reserve()->set_fraction(m.reserve.value);
      break;
  }
  d.set_initial_payload_kg(m.initial_payload_kg);
  SetWaypoint(m.origin, d.mutable_origin());
  d.set_mass_model(m.mass_model);
  for (const auto& t : m.tasks) {
    auto* e = d.add_tasks();
    e->set_label(t.label);
    e->set_time_step_s(t.time_step_s);
    std::visit(TaskWriter{e}, t.data);
  }
  std::string body;
  google::protobuf::TextFormat::Printer printer;
  printer.PrintToString(d, &body);
  std::string out = "# proto-message: hector.doc.Mission\n";
  for (const auto& c : info.comments) out += "# " + c + "\n";
  return out + body;
}

}  // namespace hector::mission
