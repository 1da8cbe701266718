#pragma once
// The result of one mission evaluation (issue 8 result document, methodology §6): totals, the
// fuel fixed-point history, mean quantities and the FOCA comparison (§5), the per-segment time
// history, an infeasibility (segment, what, why, margin) and provenance filled by the caller.
// Plain SI structs; hector_mission_report writes JSON, CSV, plots and the text summary from it.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hector/mission/ports.hpp"

namespace hector::mission {

/// The combustor calibrations evaluated by default (data/emissions): every map below that is
/// "per calibration" is keyed by these names.
inline const std::vector<std::string>& DefaultCalibrations() {
  static const std::vector<std::string> k{"foca-approx", "foca-lower", "foca-upper"};
  return k;
}

/// The time-history record of one segment (methodology §6), sampled at the segment midpoint
/// `time_s`. Cumulative quantities are integrals (trapezoidal, see mission_runner.hpp) from the
/// mission start to `time_s`. Per-engine quantities say so; totals are all engines.
struct SegmentRecord {
  int index = 0;
  int task_index = 0;
  std::string task_label;
  std::string kind;   // SegmentKindName
  bool idle = false;  // ground idle: no trim, idle power
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  double time_s = 0.0;  // midpoint: the sample time
  double duration_s = 0.0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_agl_m = 0.0;
  double altitude_msl_m = 0.0;
  double airspeed_m_per_s = 0.0;
  double ground_speed_m_per_s = 0.0;
  double climb_rate_m_per_s = 0.0;
  double turn_rate_deg_per_s = 0.0;
  double heading_deg = 0.0;
  double distance_m = 0.0;  // horizontal track length of the segment
  double mach = 0.0;
  double ambient_pressure_Pa = 0.0;
  double ambient_temperature_K = 0.0;
  double payload_kg = 0.0;
  double aum_kg = 0.0;  // all-up mass used for the trim

  // trim
  bool trim_converged = false;
  int trim_iterations = 0;
  std::uint32_t trim_flags = 0;
  double theta0_rad = 0.0;
  double theta1s_rad = 0.0;
  double theta1c_rad = 0.0;
  double theta0_tail_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double total_power_W = 0.0;  // all engines
  double main_rotor_power_W = 0.0;
  double tail_rotor_power_W = 0.0;
  double engine_power_W = 0.0;        // one engine (the largest if the model splits unevenly)
  double power_available_W = 0.0;     // one engine
  double power_margin_W = 0.0;        // one engine: available - required
  double power_margin_total_W = 0.0;  // all engines

  // engine (one engine)
  bool engine_converged = false;
  int engine_iterations = 0;
  std::uint32_t engine_flags = 0;
  double fuel_flow_kg_per_s = 0.0;        // one engine
  double total_fuel_flow_kg_per_s = 0.0;  // all engines
  double sfc_kg_per_J = 0.0;
  double tet_K = 0.0;
  double tot_K = 0.0;
  double opr = 0.0;
  double p3_Pa = 0.0;
  double t3_K = 0.0;
  double w3_kg_per_s = 0.0;
  double n1_pct = 0.0;

  // emissions (filled on the converged trajectory only)
  std::map<std::string, double> ei_nox_g_per_kg;    // per calibration
  std::map<std::string, double> nox_rate_kg_per_s;  // per calibration, all engines
  std::map<std::string, double> exit_T_K;           // per calibration
  double ei_co2_g_per_kg = 0.0;                     // first calibration
  double ei_h2o_g_per_kg = 0.0;
  double co2_rate_kg_per_s = 0.0;  // all engines
  double h2o_rate_kg_per_s = 0.0;
  double cumulative_fuel_kg = 0.0;
  double cumulative_co2_kg = 0.0;
  double cumulative_h2o_kg = 0.0;
  std::map<std::string, double> cumulative_nox_kg;  // per calibration
};

/// Why a mission cannot be flown as specified (methodology §0 step 5). `segment` is the index
/// of the first offending segment; `margin` is in `margin_unit` ("W" for power, "kg" for masses,
/// "" when not applicable); negative margins mean the limit is exceeded.
struct Infeasibility {
  int segment = -1;
  int iteration = 0;
  std::string task_label;
  /// "power_above_available", "aum_above_mtow", "fuel_above_usable", "trim_no_convergence",
  /// "trim_failed", "engine_no_convergence", "engine_failed", "emissions_no_convergence",
  /// "emissions_failed", "port_failure".
  std::string what;
  std::string reason;
  double margin = 0.0;
  std::string margin_unit;
};

/// One outer (take-off fuel) iteration.
struct FuelIteration {
  int iteration = 0;
  double takeoff_fuel_kg = 0.0;  // assumed at take-off in this iteration
  double fuel_burn_kg = 0.0;     // integrated
  double reserve_kg = 0.0;       // policy applied to fuel_burn_kg
  /// (fuel_burn + reserve - takeoff_fuel) / (fuel_burn + reserve): the fixed-point residual.
  double residual = 0.0;
  int trim_points = 0;  // points submitted in this iteration
  int engine_points = 0;
};

/// A service (or in-process model) that served the run.
struct ServiceRecord {
  std::string service;      // "trim" | "engine" | "emissions"
  std::string instance_id;  // "in-process" for adapters
  std::uint64_t requests = 0;
  std::uint64_t points = 0;
};

/// Provenance: filled by the caller (model references, versions, services); the runner fills
/// schedule, tolerance, wall time and the port counters.
struct Provenance {
  std::map<std::string, std::string> models;   // e.g. "aircraft" -> "bo105 sha256:…"
  std::map<std::string, std::string> strings;  // version, interface hash, host, run id …
  std::map<std::string, double> numbers;       // any extra numeric provenance
  std::string schedule;                        // "sequential" | "parallel"
  double tolerance = 0.0;
  double wall_time_s = 0.0;
  std::map<std::string, double> stage_wall_time_s;  // "flight", "emissions", "mean"
  PortCounters trim_counters;
  PortCounters engine_counters;
  PortCounters emissions_counters;
  std::vector<ServiceRecord> services;
};

/// FOCA comparison (methodology §5; reported, not asserted).
struct FocaComparison {
  /// The paper's simplified estimate Fb = t * Wf_mean * N (Wf_mean: the model's fuel flow at
  /// P_mean at the mission-mean ambient state).
  double fuel_burn_kg = 0.0;
  /// NOx = Fb * EI_NOx(P_mean): per calibration (model EI) and "foca" (the FOCA closed forms,
  /// with Fb from the FOCA fuel flow FF_FOCA(P_mean)).
  std::map<std::string, double> nox_kg;
  /// Pure FOCA fuel: t * FF_FOCA(P_mean) * N.
  double foca_fuel_burn_kg = 0.0;
  double foca_fuel_flow_kg_per_s = 0.0;  // one engine at P_mean
  /// 100 (estimate - integrated) / integrated.
  double re_fuel_burn_pct = 0.0;             // simplified (model Wf_mean)
  double re_foca_fuel_burn_pct = 0.0;        // pure FOCA
  std::map<std::string, double> re_nox_pct;  // per calibration and "foca" (vs. that calibration's
                                             // integrated NOx; "foca" vs. the first calibration)
};

enum class MissionStatus { kConverged, kNoConvergence, kInfeasible, kCancelled, kFailure };
/// "converged", "not_converged", "infeasible", "cancelled", "failure".
const char* MissionStatusName(MissionStatus status);

struct MissionResult {
  std::string mission;
  MissionStatus status = MissionStatus::kFailure;
  std::string message;
  bool converged = false;
  int iterations = 0;
  std::vector<FuelIteration> history;
  double time_s = 0.0;
  double range_km = 0.0;
  double fuel_burn_kg = 0.0;
  double co2_kg = 0.0;
  double h2o_kg = 0.0;
  std::map<std::string, double> nox_kg;  // per calibration
  double takeoff_fuel_kg = 0.0;
  double reserve_kg = 0.0;
  std::string reserve_policy;  // e.g. "fixed 0 kg"
  double takeoff_mass_kg = 0.0;
  double idle_time_s = 0.0;
  double idle_fuel_kg = 0.0;
  double idle_sfc_kg_per_J = 0.0;  // time-weighted over idle segments
  int engine_count = 0;
  double p_mean_hp = 0.0;         // time-weighted mean per-engine shaft power, idle included
  double wf_mean_kg_per_s = 0.0;  // the model's fuel flow of one engine at p_mean_hp
  double mean_altitude_m = 0.0;   // mission-mean ambient state of the Wf_mean point
  double mean_mach = 0.0;
  std::map<std::string, double> ei_nox_mean_g_per_kg;  // per calibration and "foca"
  FocaComparison foca;
  std::optional<Infeasibility> infeasible;
  std::vector<SegmentRecord> segments;
  Provenance provenance;
};

}  // namespace hector::mission
