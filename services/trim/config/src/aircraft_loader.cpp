#include "hector/trim/aircraft_loader.hpp"

#include <cmath>
#include <string>

#include "hector/config/document.hpp"
#include "hector/proto/aircraft.pb.h"
#include "hector/common/units.hpp"

namespace hector::trim {

namespace {

using units::kRadPerDeg;

CubicFit Fit(const google::protobuf::RepeatedField<double>& f) {
  CubicFit c{};
  for (int i = 0; i < 4 && i < f.size(); ++i) c[i] = f.Get(i);
  return c;
}

LiftingSurfaceModel Surface(const doc::LiftingSurface& s) {
  return {s.lift_curve_slope_per_rad(), s.zero_lift_angle_rad(), s.area_m2(), s.aft_of_hub_m(),
          s.above_cg_m()};
}

}  // namespace

namespace {
LoadedAircraft Convert(config::LoadedDocument doc, const std::string& path);
}  // namespace

LoadedAircraft LoadAircraftModel(const std::string& path) {
  return Convert(config::LoadDocument(path, std::string("hector.doc.Aircraft")), path);
}

LoadedAircraft ParseAircraftModel(const std::string& name, const std::string& text) {
  return Convert(config::ParseDocument(name, text, std::string("hector.doc.Aircraft")), name);
}

namespace {
LoadedAircraft Convert(config::LoadedDocument doc, const std::string& path) {
  LoadedAircraft out;
  out.diagnostics = std::move(doc.diagnostics);
  if (!doc.ok()) return out;
  const auto& a = dynamic_cast<const doc::Aircraft&>(*doc.message);
  if (!a.has_main_rotor()) {
    out.diagnostics.push_back({config::Diagnostic::Severity::kError,
                               {path, 1, 1},
                               "main_rotor",
                               "value absent violates: the trim needs the main_rotor, tail_rotor, "
                               "fuselage, empennage, mass and power blocks"});
    return out;
  }
  AircraftModel m;
  const auto& r = a.main_rotor();
  m.main_rotor.blade_count = r.blade_count();
  m.main_rotor.radius_m = a.rotor_radius_m();
  m.main_rotor.chord_m = r.chord_m();
  m.main_rotor.twist_rad = r.twist_deg() * kRadPerDeg;
  m.main_rotor.rotor_speed_rad_per_s = r.rotor_speed_rad_per_s();
  m.main_rotor.lift_curve_slope_per_rad = r.lift_curve_slope_per_rad();
  m.main_rotor.profile_drag_delta0 = r.profile_drag_delta0();
  m.main_rotor.profile_drag_delta2 = r.profile_drag_delta2();
  m.main_rotor.flap_inertia_kg_m2 = r.flap_inertia_kg_m2();
  m.main_rotor.hub_stiffness_N_m_per_rad = r.hub_stiffness_n_m_per_rad();
  m.main_rotor.shaft_tilt_forward_rad = r.shaft_tilt_forward_deg() * kRadPerDeg;
  m.main_rotor.hub_above_cg_m = r.hub_above_cg_m();
  m.main_rotor.hub_aft_of_cg_m = r.hub_aft_of_cg_m();
  m.main_rotor.hub_height_above_skids_m = r.hub_height_above_skids_m();
  m.main_rotor.download_fraction = r.download_fraction();
  m.main_rotor.download_clear_skew_rad = r.download_clear_skew_deg() * kRadPerDeg;
  m.main_rotor.drag_divergence_mach = r.drag_divergence_mach();
  m.main_rotor.drag_rise_coefficient = r.drag_rise_coefficient();
  m.main_rotor.drag_rise_exponent = r.drag_rise_exponent();
  m.main_rotor.clockwise_seen_from_above = r.clockwise_seen_from_above();
  m.main_rotor.stall_angle_rad = r.stall_angle_deg() * kRadPerDeg;
  m.main_rotor.root_cutout_fraction = r.root_cutout_fraction();
  switch (r.inflow().skew_gradient()) {
    case doc::MainRotorInflow::DREES:
      m.main_rotor.skew_gradient = SkewGradient::kDrees;
      break;
    case doc::MainRotorInflow::COLEMAN:
      m.main_rotor.skew_gradient = SkewGradient::kColeman;
      break;
    case doc::MainRotorInflow::PITT_PETERS:
      m.main_rotor.skew_gradient = SkewGradient::kPittPeters;
      break;
    default:
      // An open proto3 enum keeps an unknown number (`skew_gradient: 7`): refused here.
      out.diagnostics.push_back({config::Diagnostic::Severity::kError,
                                 {path, 1, 1},
                                 "main_rotor.inflow.skew_gradient",
                                 "value " +
                                     std::to_string(static_cast<int>(r.inflow().skew_gradient())) +
                                     " violates: one of DREES, COLEMAN, PITT_PETERS"});
      return out;
  }
  const auto& t = a.tail_rotor();
  m.tail_rotor = {t.radius_m(),
                  t.blade_count(),
                  t.solidity(),
                  t.rotor_speed_rad_per_s(),
                  t.lift_curve_slope_per_rad(),
                  t.profile_drag_delta0(),
                  t.profile_drag_delta2(),
                  t.delta3_deg() * kRadPerDeg,
                  t.twist_deg() * kRadPerDeg,
                  t.aft_of_hub_m(),
                  t.above_cg_m(),
                  t.thrust_to_port()};
  const auto& f = a.fuselage();
  m.fuselage.reference_speed_m_per_s = f.reference_speed_m_per_s();
  m.fuselage.x_force_N = Fit(f.x_force_n());
  m.fuselage.z_force_N = Fit(f.z_force_n());
  m.fuselage.pitch_moment_N_m = Fit(f.pitch_moment_n_m());
  m.fuselage.y_force_N = Fit(f.y_force_n());
  m.fuselage.yaw_moment_N_m = Fit(f.yaw_moment_n_m());
  m.fuselage.max_fit_angle_rad = f.max_fit_angle_deg() * kRadPerDeg;
  m.horizontal_stabiliser = Surface(a.horizontal_stabiliser());
  m.fin = Surface(a.fin());
  m.ixx_kg_m2 = a.mass_properties().ixx_kg_m2();
  m.iyy_kg_m2 = a.mass_properties().iyy_kg_m2();
  m.izz_kg_m2 = a.mass_properties().izz_kg_m2();
  m.ixz_kg_m2 = a.mass_properties().ixz_kg_m2();
  const auto& p = a.power_budget();
  m.power = {p.engine_count(), p.transmission_loss_fraction(), p.tail_drive_loss_fraction(),
             p.accessory_power_kw() * 1e3, p.power_available_per_engine_kw() * 1e3};
  m.power.max_continuous_per_engine_W = p.max_continuous_power_per_engine_kw() > 0.0
                                            ? p.max_continuous_power_per_engine_kw() * 1e3
                                            : m.power.power_available_per_engine_W;
  m.power.intake_momentum_drag = p.intake_momentum_drag();
  m.power.intake_mass_flow_per_engine_kg_per_s = p.intake_mass_flow_per_engine_kg_per_s();
  if (p.intake_momentum_drag() && !(p.intake_mass_flow_per_engine_kg_per_s() > 0.0)) {
    out.diagnostics.push_back({config::Diagnostic::Severity::kError,
                               {path, 1, 1},
                               "power_budget.intake_mass_flow_per_engine_kg_per_s",
                               "value " + std::to_string(p.intake_mass_flow_per_engine_kg_per_s()) +
                                   " violates: > 0 when intake_momentum_drag is true"});
    return out;
  }
  m.delta_drag_area_m2 = a.drag_area_calibration().delta_drag_area_m2();
  m.operating_mass_kg = a.operating_mass_kg();
  m.hover_ige_skid_height_m = a.hover_ige_skid_height_m();
  m.max_takeoff_mass_kg = a.max_takeoff_mass_kg();
  m.vne_cas_m_per_s = a.vne_cas_m_per_s();
  m.vne_reduced_above_mass_kg = a.vne_reduced_above_mass_kg();
  m.vne_reduction_fraction = a.vne_reduction_fraction();
  out.aircraft = m;
  return out;
}
}  // namespace

}  // namespace hector::trim
