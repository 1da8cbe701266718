#pragma once
// Turboshaft engine definition and its design point (methodology §3, TURBOMATCH-like):
//   ambient -> intake (ram, recovery) -> compressor(s) on the gas-generator (GG) spool (one or two,
//   with an interstage duct) -> bypass/cooling split -> combustor (dP/P, loading-model
//   efficiency, sensible-enthalpy balance with LHV) -> [bypass re-entry before the GG rotor]
//   -> GG turbine -> [re-entry before the PT] -> inter-turbine duct -> free power turbine at
//   governed speed -> exhaust (fixed area, ambient static pressure) ; gearbox to the output shaft.
// The design point fixes the map scalars (s_Nc, s_PR, s_eff, s_Wc of every component, turbines
// alike with Np and Wp; methodology §3.2) and the exhaust area. Everything is SI.

#include <memory>
#include <string>
#include <vector>

#include "hector/engine/component_map.hpp"

namespace hector::engine {

/// Where the combustor bypass / cooling air rejoins the gas path (methodology §3.2).
enum class BypassReentry { kBeforeGgRotor, kBeforePowerTurbine, kOverboard };
const char* ToString(BypassReentry r);

/// A compressor on the GG spool with its map and its design values.
struct CompressorSpec {
  std::string name;
  std::shared_ptr<const ComponentMap> map;
  double map_design_speed = 1.0;   // NcMap at the scaling point
  double map_design_rline = 2.0;   // RlineMap at the scaling point
  double pressure_ratio = 0.0;     // design total-pressure ratio
  double efficiency = 0.0;         // design isentropic efficiency before the common scale
};

/// A turbine with its map and its design efficiency (the design PR follows from the balances).
struct TurbineSpec {
  std::string name;
  std::shared_ptr<const ComponentMap> map;
  double map_design_speed = 100.0;  // NpMap at the scaling point
  double map_design_pr = 6.0;       // PRmap at the scaling point
  double efficiency = 0.0;          // design isentropic efficiency before the common scale
};

/// Combustor: pressure loss, LHV and the efficiency loading model
///   eta_b = 1 - (1 - eta_b,DP) (Omega / Omega_DP)^n,  Omega = W_liner / (P3^1.75 exp(T3 / 300 K))
/// (Lefebvre's loading parameter with fixed geometry); n = 0 is a constant eta_b,DP.
struct CombustorSpec {
  double pressure_loss_fraction = 0.0;  // dP/P
  double lhv_J_per_kg = 43.124e6;
  double design_efficiency = 1.0;       // eta_b at the design point
  double loading_exponent = 0.0;        // n above
  double min_efficiency = 0.5;          // floor of the loading model
};

/// Calibration knobs (methodology §3.2: only these, inside their bounds; solved by
/// `hector engine calibrate` and stored in their own file). The same values hold at every point.
struct Calibration {
  double bypass_fraction = 0.0;          // of the compressor delivery, 0-0.20
  BypassReentry reentry = BypassReentry::kBeforeGgRotor;
  double efficiency_scale = 1.0;         // common scale on every component efficiency, 0.92-1.00
  double intake_recovery = 1.0;          // Pt2/Pt0, 0.98-1.00
};

/// Compressor handling bleed (surge-protection valve): air taken after the first compressor on
/// the GG spool (the C20B's axial stage) and dumped overboard (no work recovered). The valve is
/// scheduled on the relative corrected gas-generator speed n = (N1 / sqrt(theta2)) /
/// (N1 / sqrt(theta2))_DP: fully open (max_fraction of the first compressor's exit flow) at and
/// below open_speed, closed at and above closed_speed, and in between a C1 cubic ramp
///   b(n) = max_fraction * (1 - 3 t^2 + 2 t^3),  t = (n - open_speed) / (closed_speed - open_speed)
/// (continuous with a continuous slope, so the Newton solve stays well posed). closed_speed <= 1:
/// the valve is closed at the design point, so the design is independent of it. Hardware data,
/// not a calibration knob. max_fraction 0 = no valve.
struct HandlingBleedSpec {
  double max_fraction = 0.0;  // of the first compressor's exit flow, fully open; 0-0.3
  double open_speed = 0.0;    // relative corrected N1 at and below which the valve is fully open
  double closed_speed = 0.0;  // relative corrected N1 at and above which it is closed (<= 1)
  bool present() const { return max_fraction > 0.0; }
};

/// Bleed fraction of the schedule at relative corrected N1 `corrected_speed` (0 without a valve).
double HandlingBleedFraction(const HandlingBleedSpec& bleed, double corrected_speed);

/// Operating limits. tot_max_K is the real red line; when the model's design-point TOT differs
/// from it by more than tot_relative_threshold_K the limit check uses the model's own design TOT
/// (methodology §3.2).
struct EngineLimits {
  double t4_max_K = 0.0;
  double tot_max_K = 0.0;
  double tot_relative_threshold_K = 100.0;
  double n1_max_pct = 105.0;
  double torque_max_N_m = 0.0;           // output shaft; 0 = no torque limit
  double surge_margin_min = 0.0;         // fraction; 0 = no check
};

/// An engine rating (power available): its TOT limit, real value (see EngineModel::tot_limit_K
/// for the relative rule); the other limits are EngineLimits'.
struct EngineRating {
  std::string name;
  double tot_max_K = 0.0;
  double duration_s = 0.0;  // 0 = continuous
};

/// Where the engine is: geometric altitude, flight Mach (= intake Mach) and ISA deviation.
struct AmbientCondition {
  double altitude_m = 0.0;
  double mach = 0.0;
  double isa_dev_K = 0.0;
};

/// Everything needed to design the engine (the document after conversion to SI).
struct EngineDefinition {
  std::string name;
  AmbientCondition design_ambient;
  double design_t4_K = 0.0;                 // combustor exit (TET)
  /// Design inlet flow; 0 means "find it from design_shaft_power_W" (pyCycle's balance
  /// W -> power); otherwise the power results from the flow.
  double design_inlet_flow_kg_per_s = 0.0;
  double design_shaft_power_W = 0.0;        // target when the flow is 0; reported otherwise
  std::vector<CompressorSpec> compressors;  // 1 or 2, in flow order, on the GG spool
  double interstage_duct_loss_fraction = 0.0;
  HandlingBleedSpec handling_bleed;         // after the first compressor, overboard
  CombustorSpec combustor;
  TurbineSpec gg_turbine;
  TurbineSpec power_turbine;
  double inter_turbine_duct_loss_fraction = 0.0;
  double exhaust_pressure_ratio = 1.0;      // Pt5 / P_ambient at design (fixes the exit area)
  double gg_mechanical_efficiency = 1.0;    // GG turbine work to compressor work
  double gearbox_efficiency = 1.0;          // PT work to output-shaft power
  double n1_design_rpm = 0.0;               // GG 100 %
  double n2_design_rpm = 0.0;               // PT 100 % (governed)
  double output_shaft_rpm = 0.0;            // at N2 100 %
  Calibration calibration;
  EngineLimits limits;
  std::vector<EngineRating> ratings;
  /// Throws hector::ModelError (field and rule) on an impossible definition.
  void Validate() const;
};

/// Map scalars of one component (methodology §3.2).
struct MapScalars {
  double speed = 1.0;   // s_Nc (or s_Np): physical corrected speed / map speed
  double pr = 1.0;      // s_PR = (PR - 1) / (PRmap - 1)
  double eff = 1.0;     // s_eff = eff / effMap
  double flow = 1.0;    // s_Wc (or s_Wp) = corrected flow / map flow
};

/// Map operating point of one component (one line of the CLI output).
struct ComponentOperatingPoint {
  std::string name;
  bool turbine = false;
  double corrected_speed = 0.0;        // relative, 1 = design
  double corrected_flow_kg_per_s = 0.0;  // compressors W sqrt(theta)/delta; turbines the same at inlet
  double pressure_ratio = 0.0;
  double efficiency = 0.0;
  double beta = 0.0;                   // R-line (compressors) or map PR (turbines)
  double surge_margin = 0.0;           // compressors; NaN for turbines
  bool out_of_map = false;             // any map axis outside the grid (extrapolated)
  bool speed_out_of_map = false;       // corrected speed outside the map's speed lines
  bool past_surge_line = false;        // compressor R-line below the map's surge (stall) line
};

/// The full gas-path state at one point (design or off-design).
struct CycleState {
  double p_amb_Pa = 0.0, t_amb_K = 0.0;
  double pt2_Pa = 0.0, tt2_K = 0.0, w2_kg_per_s = 0.0;     // after the intake
  double pt0_Pa = 0.0, tt0_K = 0.0;                          // free stream total
  double pt3_Pa = 0.0, tt3_K = 0.0;                          // compressor delivery
  double bleed_fraction = 0.0;     // handling bleed / first compressor's exit flow
  double w_bleed_kg_per_s = 0.0;   // handling bleed, dumped overboard
  double w_liner_kg_per_s = 0.0, w_bypass_kg_per_s = 0.0;
  double fuel_flow_kg_per_s = 0.0, far4 = 0.0, combustion_efficiency = 1.0;
  double pt4_Pa = 0.0, tt4_K = 0.0;                          // combustor exit (TET)
  double w41_kg_per_s = 0.0, tt41_K = 0.0, far41 = 0.0;      // GG rotor inlet (after re-entry)
  double pt45_Pa = 0.0, tt45_K = 0.0;                        // GG turbine exit (TOT)
  double w45_kg_per_s = 0.0, far45 = 0.0;                    // PT inlet (after re-entry)
  double pt5_Pa = 0.0, tt5_K = 0.0;                          // PT exit
  double compressor_work_W = 0.0;                            // sum over the compressors
  double gg_turbine_work_W = 0.0;
  double pt_work_W = 0.0;
  double shaft_power_W = 0.0;                                // output shaft
  double exhaust_flow_kg_per_s = 0.0;                        // through the exhaust area
  double n1_rpm = 0.0, n2_rpm = 0.0;
  double opr = 0.0;
  std::vector<ComponentOperatingPoint> components;           // compressors, GG turbine, PT
};

/// Design values that normalise the off-design unknowns and residuals.
struct DesignReferences {
  double fuel_flow_kg_per_s = 0.0;
  double inlet_flow_kg_per_s = 0.0;
  double compressor_work_W = 0.0;
  double shaft_power_W = 0.0;
  double exhaust_flow_kg_per_s = 0.0;
  double n1_corrected_rpm = 0.0;                  // N1 / sqrt(theta2) at design
  std::vector<double> compressor_corrected_speed_rpm;  // N / sqrt(Tt_in / 288.15 K)
  std::vector<double> compressor_corrected_flow_kg_per_s;
  double gg_turbine_corrected_speed_rpm = 0.0;
  double gg_turbine_corrected_flow_kg_per_s = 0.0;
  double pt_corrected_speed_rpm = 0.0;
  double pt_corrected_flow_kg_per_s = 0.0;
};

/// A designed engine: the definition plus what the design point fixed.
struct EngineModel {
  EngineDefinition definition;
  std::vector<MapScalars> compressor_scalars;
  MapScalars gg_turbine_scalars;
  MapScalars power_turbine_scalars;
  double exhaust_area_m2 = 0.0;
  double design_liner_loading = 0.0;   // Omega_DP of the combustor loading model
  DesignReferences references;
  CycleState design;                   // the design-point state
  /// Off-design unknowns at the design point (the cold start).
  std::vector<double> design_unknowns;
  /// TOT used by the limit check (see EngineLimits).
  double tot_limit_K = 0.0;
  bool tot_limit_relative = false;
  int unknown_count() const { return static_cast<int>(design_unknowns.size()); }
};

/// Runs the design point: fixes the map scalars, the exhaust area and the reference values.
/// Throws hector::ModelError when the definition is invalid or the design cycle is impossible.
EngineModel DesignEngine(const EngineDefinition& definition);

}  // namespace hector::engine
