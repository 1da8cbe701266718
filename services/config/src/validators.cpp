#include "hector/config/validators.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <regex>
#include <set>

#include "hector/common/isa.hpp"
#include "hector/common/vne.hpp"
#include "hector/config/document.hpp"
#include "hector/config/mass_model.hpp"
#include "hector/proto/aircraft.pb.h"
#include "hector/proto/document.pb.h"
#include "hector/proto/mission.pb.h"
#include "hector/proto/launch.pb.h"
#include "hector/proto/study.pb.h"
#include "study_validators.hpp"
#include "hector/common/units.hpp"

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
  c.InRange("time_step_s", t.time_step_s(), 0.0, 600.0);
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
      const auto& l = t.loiter();
      s.Check(l.radius_m() > 0.0 || l.turn_rate_deg_per_s() > 0.0, "radius_m", l.radius_m(),
              "radius_m > 0 or turn_rate_deg_per_s > 0 (radius = airspeed / turn rate)");
      s.Check(l.radius_m() >= 0.0, "radius_m", l.radius_m(), "radius_m >= 0");
      if (l.radius_m() > 0.0 && l.turn_rate_deg_per_s() > 0.0 && l.airspeed_m_per_s() > 0.0) {
        const double implied = l.airspeed_m_per_s() / (l.turn_rate_deg_per_s() * units::kRadPerDeg);
        s.Check(std::abs(implied / l.radius_m() - 1.0) <= 0.01, "turn_rate_deg_per_s",
                l.turn_rate_deg_per_s(),
                "radius_m and turn_rate_deg_per_s agree within 1 % (airspeed / turn rate = " +
                    FormatValue(implied) + " m)");
      }
      if (l.has_racetrack()) {
        auto r = s.Child("racetrack");
        r.Positive("straight_length_m", l.racetrack().straight_length_m());
        r.Check(l.racetrack().orientation_deg() >= 0.0 && l.racetrack().orientation_deg() < 360.0,
                "orientation_deg", l.racetrack().orientation_deg(), "0 <= orientation_deg < 360");
      }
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

/// The trim-model blocks (methodology §2.2). Optional as a whole (a mission-only aircraft has
/// none); once `main_rotor` is present every block must be. Ranges are physical plausibility
/// bounds for a helicopter, wide enough for any real type.
void ValidateTrimModel(const doc::Aircraft& a, Checker& c) {
  if (!a.has_main_rotor()) return;
  c.Check(a.has_tail_rotor(), "tail_rotor", "", "a trim model needs tail_rotor");
  c.Check(a.has_fuselage(), "fuselage", "", "a trim model needs fuselage");
  c.Check(a.has_horizontal_stabiliser(), "horizontal_stabiliser", "",
          "a trim model needs horizontal_stabiliser");
  c.Check(a.has_fin(), "fin", "", "a trim model needs fin");
  c.Check(a.has_mass_properties(), "mass_properties", "", "a trim model needs mass_properties");
  c.Check(a.has_power_budget(), "power_budget", "", "a trim model needs power_budget");
  c.Check(a.has_drag_area_calibration(), "drag_area_calibration", "",
          "a trim model declares its drag-area calibration (methodology §2.1)");
  {
    const auto& m = a.main_rotor();
    auto s = c.Child("main_rotor");
    s.InRange("blade_count", m.blade_count(), 2, 8);
    s.InRange("chord_m", m.chord_m(), 0.01, 0.25 * a.rotor_radius_m());
    s.InRange("twist_deg", m.twist_deg(), -20.0, 5.0);
    s.InRange("rotor_speed_rad_per_s", m.rotor_speed_rad_per_s(), 5.0, 200.0);
    const double tip_speed = m.rotor_speed_rad_per_s() * a.rotor_radius_m();
    s.Check(tip_speed > 100.0 && tip_speed < 260.0, "rotor_speed_rad_per_s",
            m.rotor_speed_rad_per_s(),
            "tip speed rotor_speed_rad_per_s x rotor_radius_m in (100, 260) m/s (is " +
                FormatValue(tip_speed) + ")");
    s.InRange("lift_curve_slope_per_rad", m.lift_curve_slope_per_rad(), 4.0, 7.0);
    s.InRange("profile_drag_delta0", m.profile_drag_delta0(), 0.004, 0.03);
    s.InRange("profile_drag_delta2", m.profile_drag_delta2(), 0.0, 200.0);
    s.Positive("flap_inertia_kg_m2", m.flap_inertia_kg_m2());
    s.InRange("hub_stiffness_n_m_per_rad", m.hub_stiffness_n_m_per_rad(), 0.0, 1.0e7);
    if (m.flap_inertia_kg_m2() > 0.0) {
      const double ratio = 1.0 + m.hub_stiffness_n_m_per_rad() /
                                     (m.flap_inertia_kg_m2() * m.rotor_speed_rad_per_s() *
                                      m.rotor_speed_rad_per_s());
      s.Check(ratio < 2.0, "hub_stiffness_n_m_per_rad", m.hub_stiffness_n_m_per_rad(),
              "flap frequency ratio squared 1 + K_beta / (I_beta Omega^2) < 2 (is " +
                  FormatValue(ratio) + ")");
    }
    s.InRange("shaft_tilt_forward_deg", m.shaft_tilt_forward_deg(), -5.0, 15.0);
    s.InRange("hub_above_cg_m", m.hub_above_cg_m(), 0.0, 5.0);
    s.InRange("hub_aft_of_cg_m", m.hub_aft_of_cg_m(), -1.0, 1.0);
    s.InRange("hub_height_above_skids_m", m.hub_height_above_skids_m(), 0.5, 10.0);
    s.InRange("download_fraction", m.download_fraction(), 0.0, 0.15);
    s.InRange("download_clear_skew_deg", m.download_clear_skew_deg(), 5.0, 90.0);
    s.InRange("drag_divergence_mach", m.drag_divergence_mach(), 0.5, 0.95);
    s.InRange("drag_rise_coefficient", m.drag_rise_coefficient(), 0.0, 100.0);
    s.InRange("drag_rise_exponent", m.drag_rise_exponent(), 1.0, 6.0);
    s.InRange("stall_angle_deg", m.stall_angle_deg(), 8.0, 30.0);
    s.InRange("root_cutout_fraction", m.root_cutout_fraction(), 0.0, 0.5);
  }
  {
    const auto& t = a.tail_rotor();
    auto s = c.Child("tail_rotor");
    s.InRange("radius_m", t.radius_m(), 0.1, 0.5 * a.rotor_radius_m());
    s.InRange("blade_count", t.blade_count(), 2, 13);
    s.InRange("solidity", t.solidity(), 0.02, 0.5);
    s.InRange("rotor_speed_rad_per_s", t.rotor_speed_rad_per_s(), 10.0, 1000.0);
    s.InRange("lift_curve_slope_per_rad", t.lift_curve_slope_per_rad(), 4.0, 7.0);
    s.InRange("profile_drag_delta0", t.profile_drag_delta0(), 0.004, 0.03);
    s.InRange("profile_drag_delta2", t.profile_drag_delta2(), 0.0, 200.0);
    s.InRange("delta3_deg", t.delta3_deg(), 0.0, 60.0);
    s.InRange("twist_deg", t.twist_deg(), -20.0, 5.0);
    s.InRange("aft_of_hub_m", t.aft_of_hub_m(), 0.5 * a.rotor_radius_m(), 3.0 * a.rotor_radius_m());
    s.InRange("above_cg_m", t.above_cg_m(), -2.0, 5.0);
  }
  {
    const auto& f = a.fuselage();
    auto s = c.Child("fuselage");
    s.InRange("reference_speed_m_per_s", f.reference_speed_m_per_s(), 5.0, 100.0);
    s.Check(f.x_force_n_size() == 4, "x_force_n", f.x_force_n_size(), "4 cubic-fit coefficients");
    s.Check(f.z_force_n_size() == 4, "z_force_n", f.z_force_n_size(), "4 cubic-fit coefficients");
    s.Check(f.pitch_moment_n_m_size() == 4, "pitch_moment_n_m", f.pitch_moment_n_m_size(),
            "4 cubic-fit coefficients");
    s.Check(f.y_force_n_size() == 4, "y_force_n", f.y_force_n_size(), "4 cubic-fit coefficients");
    s.Check(f.yaw_moment_n_m_size() == 4, "yaw_moment_n_m", f.yaw_moment_n_m_size(),
            "4 cubic-fit coefficients");
    if (f.x_force_n_size() == 4) {
      s.Check(f.x_force_n(0) < 0.0, "x_force_n", f.x_force_n(0), "x_force_n[0] < 0 (a drag)");
    }
    s.InRange("max_fit_angle_deg", f.max_fit_angle_deg(), 5.0, 90.0);
  }
  for (const char* name : {"horizontal_stabiliser", "fin"}) {
    const auto& l = std::string(name) == "fin" ? a.fin() : a.horizontal_stabiliser();
    auto s = c.Child(name);
    s.InRange("lift_curve_slope_per_rad", l.lift_curve_slope_per_rad(), 0.5, 6.5);
    s.InRange("zero_lift_angle_rad", l.zero_lift_angle_rad(), -0.35, 0.35);
    s.InRange("area_m2", l.area_m2(), 0.0, 20.0);
    s.InRange("aft_of_hub_m", l.aft_of_hub_m(), 0.0, 3.0 * a.rotor_radius_m());
    s.InRange("above_cg_m", l.above_cg_m(), -3.0, 5.0);
  }
  {
    const auto& m = a.mass_properties();
    auto s = c.Child("mass_properties");
    s.Positive("ixx_kg_m2", m.ixx_kg_m2());
    s.Positive("iyy_kg_m2", m.iyy_kg_m2());
    s.Positive("izz_kg_m2", m.izz_kg_m2());
    s.Check(m.ixx_kg_m2() * m.izz_kg_m2() > m.ixz_kg_m2() * m.ixz_kg_m2(), "ixz_kg_m2",
            m.ixz_kg_m2(), "ixx_kg_m2 x izz_kg_m2 > ixz_kg_m2^2 (positive definite)");
  }
  {
    const auto& p = a.power_budget();
    auto s = c.Child("power_budget");
    s.InRange("engine_count", p.engine_count(), 1, 4);
    s.InRange("transmission_loss_fraction", p.transmission_loss_fraction(), 0.0, 0.2);
    s.InRange("tail_drive_loss_fraction", p.tail_drive_loss_fraction(), 0.0, 0.2);
    s.InRange("accessory_power_kw", p.accessory_power_kw(), 0.0, 200.0);
    s.Positive("power_available_per_engine_kw", p.power_available_per_engine_kw());
  }
  {
    const auto& d = a.drag_area_calibration();
    auto s = c.Child("drag_area_calibration");
    s.InRange("delta_drag_area_m2", d.delta_drag_area_m2(), -1.0, 5.0);
    s.Check(!d.tuned_on().empty(), "tuned_on", "\"\"", "names the data set Δf was tuned on");
    s.Check(d.speed_max_kt() > d.speed_min_kt() && d.speed_min_kt() >= 0.0, "speed_max_kt",
            d.speed_max_kt(), "0 <= speed_min_kt < speed_max_kt");
    s.Check(!d.procedure().empty(), "procedure", "\"\"", "states how Δf was tuned");
  }
}

/// The mass block (issue 14, methodology §7): every item sourced, the usable fuel consistent with
/// usable_fuel_capacity_kg, mass models named once, and a build-up no heavier than MTOW.
void ValidateMassData(const doc::Aircraft& a, Checker& c) {
  const auto& m = a.mass();
  auto s = c.Child("mass");
  const std::pair<const char*, const doc::MassItem*> items[] = {{"basic_empty", &m.basic_empty()},
                                                                {"crew", &m.crew()},
                                                                {"unusable_fuel", &m.unusable_fuel()},
                                                                {"engine_oil", &m.engine_oil()}};
  double build_up_kg = 0.0;
  for (const auto& [name, item] : items) {
    auto i = s.Child(name);
    i.InRange("mass_kg", item->mass_kg(), 0.0, 100000.0);
    i.Check(!item->source().empty(), "source", "\"\"", "names where the mass comes from");
    build_up_kg += item->mass_kg();
  }
  s.Check(m.basic_empty().mass_kg() > 0.0, "basic_empty", m.basic_empty().mass_kg(),
          "basic_empty.mass_kg > 0");
  s.InRange("usable_fuel_volume_l", m.usable_fuel_volume_l(), 0.0, 100000.0);
  s.InRange("fuel_density_kg_per_l", m.fuel_density_kg_per_l(), 0.5, 1.2);
  s.Check(std::abs(m.usable_fuel_volume_l() * m.fuel_density_kg_per_l() - a.usable_fuel_capacity_kg()) <= 0.5,
          "usable_fuel_volume_l", m.usable_fuel_volume_l(),
          "usable_fuel_volume_l x fuel_density_kg_per_l = usable_fuel_capacity_kg " +
              FormatValue(a.usable_fuel_capacity_kg()) + " kg (0.5 kg)");
  s.Check(!m.fuel_source().empty(), "fuel_source", "\"\"", "names where the fuel data come from");
  s.Check(m.mass_models_size() > 0, "mass_models", "[]", "at least one mass model");
  std::set<std::string> names;
  for (int i = 0; i < m.mass_models_size(); ++i) {
    const auto& mm = m.mass_models(i);
    auto mc = s.Child("mass_models", i);
    mc.Check(!mm.name().empty() && names.insert(mm.name()).second, "name", "\"" + mm.name() + "\"",
             "a name, unique among the mass models");
    double ow = 0.0;
    if (mm.operating_mass_case() == doc::MassModel::kOperatingMassKg) {
      ow = mm.operating_mass_kg();
      mc.Check(ow > 0.0, "operating_mass_kg", ow, "operating_mass_kg > 0");
    } else if (mm.operating_mass_case() == doc::MassModel::kBuildUp && mm.build_up()) {
      ow = build_up_kg;
    } else {
      mc.Check(false, "operating_mass", "unset", "operating_mass_kg or build_up: true");
      continue;
    }
    mc.Check(ow < a.max_takeoff_mass_kg(), mm.operating_mass_case() == doc::MassModel::kBuildUp
                                               ? "build_up"
                                               : "operating_mass_kg",
             ow,
             "operating mass < MTOW " + FormatValue(a.max_takeoff_mass_kg()) + " kg" +
                 (mm.operating_mass_case() == doc::MassModel::kBuildUp
                      ? " (build-up = basic empty + crew + unusable fuel + engine oil = " +
                            FormatValue(ow) + " kg)"
                      : ""));
  }
}

void ValidateAircraft(const google::protobuf::Message& message, Checker& c) {
  const auto& a = dynamic_cast<const doc::Aircraft&>(message);
  c.InRange("operating_mass_kg", a.operating_mass_kg(), 1.0, 100000.0);
  c.InRange("max_takeoff_mass_kg", a.max_takeoff_mass_kg(), 1.0, 100000.0);
  c.Check(a.max_takeoff_mass_kg() > a.operating_mass_kg(), "max_takeoff_mass_kg",
          a.max_takeoff_mass_kg(), "max_takeoff_mass_kg > operating_mass_kg");
  c.InRange("usable_fuel_capacity_kg", a.usable_fuel_capacity_kg(), 0.0, 100000.0);
  c.InRange("vne_cas_m_per_s", a.vne_cas_m_per_s(), 1.0, 200.0);
  c.InRange("vne_reduced_above_mass_kg", a.vne_reduced_above_mass_kg(), 0.0, 100000.0);
  c.Check(a.vne_reduction_fraction() >= 0.0 && a.vne_reduction_fraction() < 1.0,
          "vne_reduction_fraction", a.vne_reduction_fraction(), "0 <= vne_reduction_fraction < 1");
  c.InRange("rotor_radius_m", a.rotor_radius_m(), 0.1, 50.0);
  if (a.has_mass()) ValidateMassData(a, c);
  ValidateTrimModel(a, c);
}

/// The referenced aircraft, resolved relative to the mission file; an error at `aircraft` when it
/// does not load.
std::optional<doc::Aircraft> LoadAircraft(const doc::Mission& m, Checker& c) {
  if (m.aircraft().empty()) return std::nullopt;
  return LoadReferencedAircraft(m.aircraft(), "mission", c);
}

/// Checks that need the flight sequence and the aircraft: explicit zero rates with an altitude
/// change, VNE as calibrated airspeed, AUM against MTOW, vortex-ring state in vertical descents.
/// Heights are tracked task by task (AGL, with the ground elevation of the last waypoint).
void ValidateFlight(const doc::Mission& m, const std::optional<doc::Aircraft>& aircraft,
                    Checker& c) {
  using E = doc::TaskElement;
  const double disa = m.ambient().isa_deviation_k();
  double agl_m = 0.0;
  double elevation_m = m.origin().ground_elevation_m();
  double payload_kg = m.initial_payload_kg();
  double max_payload_kg = payload_kg;
  std::string max_payload_field = "initial_payload_kg";
  // The operating mass: the mission's mass model when it names one (checked in ValidateMission).
  double ow = aircraft ? aircraft->operating_mass_kg() : 0.0;
  if (aircraft && !m.mass_model().empty()) {
    ow = MassModelOperatingMass_kg(*aircraft, m.mass_model()).value_or(ow);
  }
  Checker max_payload_checker = c;
  const double vertical_default = m.defaults().vertical_rate_m_per_s() > 0.0
                                      ? m.defaults().vertical_rate_m_per_s()
                                      : 1.5;
  auto ambient_at = [&](double msl_m) {
    return isa::AtGeometric(std::clamp(msl_m, -4000.0, 19000.0), disa);
  };
  // A rate explicitly 0 while the altitude changes.
  auto rate_check = [](Checker& s, bool has_rate, double rate, double from, double to) {
    if (has_rate && std::abs(to - from) > 1e-9) {
      s.Check(rate > 0.0, "rate_m_per_s", rate,
              "rate_m_per_s > 0 for an altitude change (" + FormatValue(from) + " -> " +
                  FormatValue(to) + " m AGL); omit it for the mission default");
    }
  };
  // VNE as calibrated airspeed at the lowest altitude of the element (CAS is highest there).
  auto vne_check = [&](Checker& s, double tas, double lowest_msl_m) {
    if (!aircraft || tas <= 0.0) return;
    const double max_aum = std::min(aircraft->max_takeoff_mass_kg(),
                                    ow + payload_kg +
                                        aircraft->usable_fuel_capacity_kg());
    // The rule the trim core flags with (hector/common/vne.hpp), at the heaviest AUM the element
    // can have.
    const envelope::VneRule rule{aircraft->vne_cas_m_per_s(), aircraft->vne_reduced_above_mass_kg(),
                                 aircraft->vne_reduction_fraction()};
    const auto vne = envelope::CheckVne(rule, tas, ambient_at(lowest_msl_m), max_aum);
    const std::string note =
        vne.reduced ? " (reduced by " + FormatValue(rule.reduction_fraction * 100.0) +
                          " %: the all-up mass may reach " + FormatValue(max_aum) + " kg > " +
                          FormatValue(rule.reduced_above_mass_kg) + " kg)"
                    : "";
    s.Check(!vne.above, "airspeed_m_per_s", tas,
            "calibrated airspeed " + FormatValue(std::round(vne.cas_m_per_s * 100.0) / 100.0) +
                " m/s at " + FormatValue(std::round(lowest_msl_m)) + " m MSL (ISA" +
                (disa >= 0 ? "+" : "") + FormatValue(disa) + " K) <= VNE " +
                FormatValue(std::round(vne.vne_cas_m_per_s * 100.0) / 100.0) + " m/s CAS" + note);
  };
  for (int i = 0; i < m.tasks_size(); ++i) {
    const auto& t = m.tasks(i);
    auto tc = c.Child("tasks", i);
    switch (t.element_case()) {
      case E::kHover:
        agl_m = t.hover().height_agl_m();
        break;
      case E::kVerticalClimb: {
        auto s = tc.Child("vertical_climb");
        const auto& v = t.vertical_climb();
        rate_check(s, v.has_rate_m_per_s(), v.rate_m_per_s(), agl_m, v.target_height_agl_m());
        agl_m = v.target_height_agl_m();
        break;
      }
      case E::kVerticalDescent: {
        auto s = tc.Child("vertical_descent");
        const auto& v = t.vertical_descent();
        rate_check(s, v.has_rate_m_per_s(), v.rate_m_per_s(), agl_m, v.target_height_agl_m());
        const double rate = v.has_rate_m_per_s() ? v.rate_m_per_s() : vertical_default;
        if (aircraft && aircraft->rotor_radius_m() > 0.0 && rate > 0.0) {
          // Hover induced velocity vh = sqrt(W / (2 rho A)) at the lightest mass (OW + payload):
          // the lowest vh, so the most conservative ratio. VRS onset Vd/vh ~ 0.25 (*assumed*
          // boundary; methodology §0: 5 m/s is Vd/vh ~ 0.44, in vortex-ring state).
          const double rho = ambient_at(elevation_m + agl_m).density_kg_per_m3;
          const double area = M_PI * aircraft->rotor_radius_m() * aircraft->rotor_radius_m();
          const double w = (ow + payload_kg) * isa::kGravity_m_per_s2;
          const double vh = std::sqrt(w / (2.0 * rho * area));
          s.Warn(rate < 0.25 * vh, "rate_m_per_s",
                 "value " + FormatValue(rate) + " m/s is Vd/vh = " +
                     FormatValue(std::round(rate / vh * 100.0) / 100.0) +
                     " >= 0.25 (vh = " + FormatValue(std::round(vh * 100.0) / 100.0) +
                     " m/s): vertical descent in vortex-ring state");
        }
        agl_m = v.target_height_agl_m();
        break;
      }
      case E::kClimbingFlight: {
        auto s = tc.Child("climbing_flight");
        const auto& v = t.climbing_flight();
        rate_check(s, v.has_rate_m_per_s(), v.rate_m_per_s(), agl_m, v.target_altitude_agl_m());
        vne_check(s, v.airspeed_m_per_s(), elevation_m + std::min(agl_m, v.target_altitude_agl_m()));
        agl_m = v.target_altitude_agl_m();
        break;
      }
      case E::kCruise: {
        auto s = tc.Child("cruise");
        const double to_elev = t.cruise().to().ground_elevation_m();
        vne_check(s, t.cruise().airspeed_m_per_s(),
                  std::min(elevation_m, to_elev) + std::min(agl_m, t.cruise().altitude_agl_m()));
        agl_m = t.cruise().altitude_agl_m();
        if (t.cruise().has_to()) elevation_m = to_elev;
        break;
      }
      case E::kLoiter: {
        auto s = tc.Child("loiter");
        const double centre_elev = t.loiter().centre().ground_elevation_m();
        vne_check(s, t.loiter().airspeed_m_per_s(),
                  std::min(elevation_m, centre_elev) + std::min(agl_m, t.loiter().altitude_agl_m()));
        agl_m = t.loiter().altitude_agl_m();
        if (t.loiter().has_centre()) elevation_m = centre_elev;
        break;
      }
      case E::kDescent: {
        auto s = tc.Child("descent");
        const auto& v = t.descent();
        rate_check(s, v.has_rate_m_per_s(), v.rate_m_per_s(), agl_m, v.target_altitude_agl_m());
        vne_check(s, v.airspeed_m_per_s(), elevation_m + std::min(agl_m, v.target_altitude_agl_m()));
        agl_m = v.target_altitude_agl_m();
        break;
      }
      case E::kLanding:
        agl_m = 0.0;
        break;
      case E::kPayloadChange: {
        auto s = tc.Child("payload_change");
        payload_kg += t.payload_change().delta_kg();
        s.Check(payload_kg >= -1e-9, "delta_kg", t.payload_change().delta_kg(),
                "payload in effect >= 0 (it would be " + FormatValue(payload_kg) + " kg)");
        if (aircraft) {
          s.Check(ow + payload_kg <= aircraft->max_takeoff_mass_kg(),
                  "delta_kg", t.payload_change().delta_kg(),
                  "OW " + FormatValue(ow) + " kg + payload in effect " +
                      FormatValue(payload_kg) + " kg <= MTOW " +
                      FormatValue(aircraft->max_takeoff_mass_kg()) + " kg");
        }
        if (payload_kg > max_payload_kg) {
          max_payload_kg = payload_kg;
          max_payload_field = "delta_kg";
          max_payload_checker = s;
        }
        break;
      }
      case E::kGroundIdle:
      case E::ELEMENT_NOT_SET:
        break;
    }
  }
  if (!aircraft) return;
  const double mtow = aircraft->max_takeoff_mass_kg();
  if (max_payload_field == "initial_payload_kg") {
    c.Check(ow + m.initial_payload_kg() <= mtow, "initial_payload_kg", m.initial_payload_kg(),
            "OW " + FormatValue(ow) + " kg + payload " + FormatValue(m.initial_payload_kg()) +
                " kg <= MTOW " + FormatValue(mtow) + " kg");
  }
  const double full = aircraft->usable_fuel_capacity_kg();
  if (ow + max_payload_kg <= mtow) {
    max_payload_checker.Warn(
        ow + max_payload_kg + full <= mtow, max_payload_field,
        "OW " + FormatValue(ow) + " kg + payload " + FormatValue(max_payload_kg) +
            " kg + full usable fuel " + FormatValue(full) + " kg > MTOW " + FormatValue(mtow) +
            " kg: the take-off fuel is limited to " + FormatValue(mtow - ow - max_payload_kg) +
            " kg (the fuel iteration must stay below it)");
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
  const auto aircraft = LoadAircraft(m, c);
  if (aircraft && !m.mass_model().empty()) {
    c.Check(MassModelOperatingMass_kg(*aircraft, m.mass_model()).has_value(), "mass_model",
            "\"" + m.mass_model() + "\"",
            aircraft->has_mass() ? "a mass model of the aircraft's mass block (" +
                                       MassModelNames(*aircraft) + ")"
                                 : "a mass model of the aircraft's mass block (the aircraft has none)");
  }
  ValidateFlight(m, aircraft, c);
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
      {doc::Aircraft::descriptor()->full_name(),
       {"aircraft", doc::Aircraft::descriptor(), ValidateAircraft}},
      {doc::PerformanceStudy::descriptor()->full_name(),
       {"performance-study", doc::PerformanceStudy::descriptor(), ValidatePerformanceStudy}},
      {doc::PayloadRangeStudy::descriptor()->full_name(),
       {"payload-range-study", doc::PayloadRangeStudy::descriptor(), ValidatePayloadRangeStudy}},
      {doc::SweepStudy::descriptor()->full_name(),
       {"sweep-study", doc::SweepStudy::descriptor(), ValidateSweepStudy}},
      {doc::Launch::descriptor()->full_name(),
       {"launch", doc::Launch::descriptor(), ValidateLaunch}},
  };
  return kTypes;
}

}  // namespace hector::config
