#pragma once
// Plain SI description of a helicopter for the trim core (no protobuf: the aircraft document is
// converted by hector_trim_config). Data and sources: data/aircraft/bo105.textproto, methodology
// §2.2 (Padfield, Helicopter Flight Dynamics 2nd ed., App. 4B; Goulos et al. 2015, Table 1).
//
// Axes and signs (methodology §2.1), used throughout hector::trim:
//  - body axes: x forward, y right (starboard), z down; origin at the CG. Pitch attitude Θ
//    positive nose-up, roll Φ positive right side down; moments L, M, N positive right-wing-down,
//    nose-up, nose-right.
//  - main rotor turns anticlockwise seen from above (`clockwise_seen_from_above = false`);
//    azimuth ψ = 0 over the tail, increasing in the direction of rotation (ψ = 90 deg on the
//    advancing side, starboard for the Bo 105).
//  - blade pitch θ(ψ, r) = θ0 + θtw r/R + θ1s sin ψ + θ1c cos ψ; θ0 is the pitch at the rotor
//    centre (r = 0); θ1s < 0 is forward cyclic, θ1c > 0 is left cyclic (for the anticlockwise
//    rotor; mirrored for a clockwise one).
//  - flap β(ψ) = β0 + β1c cos ψ + β1s sin ψ, positive up.
#include <array>

#include "hector/common/vne.hpp"

namespace hector::trim {

/// Longitudinal (kx) and lateral (ky) skew gradient of the "skewed" inflow, λi(r, ψ) = λi(r)
/// (1 + kx r cos ψ + ky r sin ψ), χ the wake skew angle atan(μ / |λ|) (rotor.cpp):
enum class SkewGradient {
  kDrees,       // Drees (1949): kx = 4/3 (1 - cos χ - 1.8 μ²) / sin χ, ky = -2 μ
  kColeman,     // Coleman, Feingold & Stempin (1945): kx = tan(χ/2), ky = 0
  kPittPeters,  // Pitt & Peters (1981), steady: kx = (15π/32) tan(χ/2), ky = 0
};

struct MainRotorModel {
  int blade_count = 4;
  double radius_m = 0.0;
  double chord_m = 0.0;
  double twist_rad = 0.0;  // linear, root to tip
  double rotor_speed_rad_per_s = 0.0;
  double lift_curve_slope_per_rad = 0.0;
  double profile_drag_delta0 = 0.0;  // cd = δ0 + δ2 CT² (Padfield)
  double profile_drag_delta2 = 0.0;
  double flap_inertia_kg_m2 = 0.0;
  double hub_stiffness_N_m_per_rad = 0.0;
  double shaft_tilt_forward_rad = 0.0;
  double hub_above_cg_m = 0.0;
  double hub_aft_of_cg_m = 0.0;
  double hub_height_above_skids_m = 0.0;
  double download_fraction = 0.0;
  double download_clear_skew_rad = 1.0;
  double drag_divergence_mach = 0.75;
  double drag_rise_coefficient = 20.0;
  double drag_rise_exponent = 4.0;
  bool clockwise_seen_from_above = false;
  double stall_angle_rad = 0.2443;  // linear lift to here, then to zero at 90 deg
  // Skew-gradient law of the skewed inflow (aircraft document main_rotor.inflow.skew_gradient;
  // DREES when absent).
  SkewGradient skew_gradient = SkewGradient::kDrees;
  // Aerodynamic root cutout r0/R: no blade section (lift or profile drag) inboard of it; the
  // annular momentum covers r0..1 (0 = blade aerodynamics from the centre, the former model).
  double root_cutout_fraction = 0.0;
};

struct TailRotorModel {
  double radius_m = 0.0;
  int blade_count = 2;
  double solidity = 0.0;
  double rotor_speed_rad_per_s = 0.0;
  double lift_curve_slope_per_rad = 0.0;
  double profile_drag_delta0 = 0.0;
  double profile_drag_delta2 = 0.0;
  double delta3_rad = 0.0;
  double twist_rad = 0.0;
  double aft_of_hub_m = 0.0;
  double above_cg_m = 0.0;
  bool thrust_to_port = false;
};

/// Cubic fit F(a) = c0 + c1 a + c2 a² + c3 a³ at the reference speed (a in rad).
using CubicFit = std::array<double, 4>;

struct FuselageModel {
  double reference_speed_m_per_s = 30.48;
  CubicFit x_force_N{};         // f(incidence)
  CubicFit z_force_N{};         // f(incidence)
  CubicFit pitch_moment_N_m{};  // f(incidence)
  CubicFit y_force_N{};         // f(sideslip)
  CubicFit yaw_moment_N_m{};    // f(sideslip)
  double max_fit_angle_rad = 0.35;
};

struct LiftingSurfaceModel {
  double lift_curve_slope_per_rad = 0.0;
  double zero_lift_angle_rad = 0.0;
  double area_m2 = 0.0;
  double aft_of_hub_m = 0.0;
  double above_cg_m = 0.0;
};

struct PowerBudgetModel {
  int engine_count = 2;
  double transmission_loss_fraction = 0.0;
  double tail_drive_loss_fraction = 0.0;
  double accessory_power_W = 0.0;
  double power_available_per_engine_W = 0.0;  // take-off, transmission limit
  double max_continuous_per_engine_W = 0.0;    // transmission limit (performance charts)
  // Intake momentum drag (methodology §2.1): when the engine model credits ram pressure
  // recovery at speed, the trim adds the momentum of the captured air, engine_count × ṁ × V,
  // as a drag along the free stream at the CG — both or neither. Off by default.
  bool intake_momentum_drag = false;
  double intake_mass_flow_per_engine_kg_per_s = 0.0;
};

struct AircraftModel {
  MainRotorModel main_rotor;
  TailRotorModel tail_rotor;
  FuselageModel fuselage;
  LiftingSurfaceModel horizontal_stabiliser;
  LiftingSurfaceModel fin;
  double ixx_kg_m2 = 0.0, iyy_kg_m2 = 0.0, izz_kg_m2 = 0.0, ixz_kg_m2 = 0.0;
  PowerBudgetModel power;
  double delta_drag_area_m2 = 0.0;  // the single calibration Δf (methodology §2.1)
  double operating_mass_kg = 0.0;
  double max_takeoff_mass_kg = 0.0;
  double hover_ige_skid_height_m = 0.0;  // performance charts: IGE hover ceiling
  double vne_cas_m_per_s = 0.0;
  /// Above this gross mass VNE is reduced by vne_reduction_fraction (flight manual; 0 = never).
  double vne_reduced_above_mass_kg = 0.0;
  double vne_reduction_fraction = 0.0;
  /// The VNE rule of the document (calibrated airspeed; hector/common/vne.hpp).
  envelope::VneRule Vne() const {
    return {vne_cas_m_per_s, vne_reduced_above_mass_kg, vne_reduction_fraction};
  }
  /// VNE (calibrated airspeed) at a gross mass.
  double VneAt(double gross_mass_kg) const { return envelope::VneAt_m_per_s(Vne(), gross_mass_kg); }
};

}  // namespace hector::trim
