#pragma once
// The combustor as a chain of four perfectly stirred reactors (methodology §4.1): flame front,
// primary, intermediate and dilution zone.
//  - Fuel: the fuel species of the model (Jet-A(L)) at T_fuel; its NASA-9 formation enthalpy holds
//    the latent heat, so there is no separate latent-heat term.
//  - Air (dry, reference composition) at T3. Flame front: a fraction (0.9) of the fuel at a fixed
//    equivalence ratio (0.9): air_FF = x_FF W_f / (phi_FF FAR_st) (= W_f / FAR_st for 0.9/0.9).
//    Primary: the remaining fuel and a fixed fraction of the liner air W3; intermediate: a fixed
//    fraction; dilution: the remainder (an error if the others exceed W3).
//  - Each zone: HP equilibrium (Gordon & McBride) of its inflows (the previous zone's products,
//    its air, its fuel) at the liner pressure P3 (1 - dP/P); tau = rho V / mdot with mdot the zone
//    outflow; NO and N2O integrated over tau (NoxKinetics, CVODE) and carried to the next zone.
//  - Outputs: EI NOx = M_NO2 (n_NO + n_NO2) / m_fuel at the exit, g NO2-equivalent per kg fuel,
//    dry air (NO2 is not a kinetic species here: NOx = kinetic NO); EI CO2 and EI H2O of complete
//    combustion from the fuel formula (C12H23: 3156 / 1238 g/kg, not the regulatory 3160 / 1230);
//    CO is NOT resolved (no CO oxidation kinetics: an equilibrium chain gives meaningless CO at
//    dilution temperatures), so no EI CO is given; zone T, phi, tau; the chain-exit T (the T4
//    check).
// Calibration: one common factor scales every zone volume (CalibrateVolumeScale).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hector/common/input_check.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/emissions/nox_kinetics.hpp"

namespace hector::emissions {

inline constexpr std::size_t kZoneCount = 4;
/// Zone names in chain order.
const std::array<std::string, kZoneCount>& ZoneNames();

/// Combustor geometry and fixed inputs (the combustor document, in SI). No emission indices.
struct CombustorGeometry {
  std::string name;
  /// Relative zone volumes (flame front, primary, intermediate, dilution), each > 0.
  std::array<double, kZoneCount> relative_volume{0.1, 0.2, 0.3, 0.4};
  /// V_zone = volume_scale * reference_volume_m3 * relative_volume / sum(relative_volume).
  double reference_volume_m3 = 0.0;
  double flame_front_fuel_fraction = 0.9;
  double flame_front_phi = 0.9;
  /// Fixed fractions of the liner air W3.
  double primary_air_fraction = 0.0;
  double intermediate_air_fraction = 0.0;
  /// Liner pressure drop dP/P3: the zones burn at P3 (1 - dP/P3).
  double liner_pressure_drop_fraction = 0.0;
  double fuel_temperature_K = 288.15;
  std::string fuel_species = "Jet-A(L)";
  std::vector<std::string> product_species;
  bool IsValid(std::string* why = nullptr) const;
};

/// A combustor model: geometry, the one calibration factor and the thermo data it uses.
struct CombustorModel {
  CombustorGeometry geometry;
  double volume_scale = 1.0;     // the calibration (1 = uncalibrated)
  std::string calibration_name;  // data set of the calibration ("" = none)
  std::shared_ptr<const ThermoDatabase> thermo;
};

/// Combustor inlet state (never the shaft power).
struct ChainInlet {
  double p3_Pa = 0.0;
  double t3_K = 0.0;
  double w3_kg_per_s = 0.0;  // liner air
  double fuel_kg_per_s = 0.0;
  /// The inlet's input rules (finite, in the chain's range), recorded in `check` with the wire
  /// field names (p3_Pa, t3_K, w3_kg_per_s, fuel_flow_kg_per_s).
  bool Check(InputCheck* check) const;
  bool IsValid(std::string* why = nullptr) const;
};

struct ChainOptions {
  EquilibriumOptions equilibrium;
  NoxKineticsOptions kinetics;
  /// > 0 overrides the model's volume scale (calibration search, volume-sensitivity tests).
  double volume_scale_override = 0.0;
  bool IsValid(std::string* why = nullptr) const;
};

struct ZoneResult {
  std::string name;
  double temperature_K = 0.0;
  double phi = 0.0;
  double residence_time_s = 0.0;
  double pressure_Pa = 0.0;
  double volume_m3 = 0.0;
  double mass_flow_kg_per_s = 0.0;  // zone outflow
  double air_in_kg_per_s = 0.0;
  double fuel_in_kg_per_s = 0.0;
  double density_kg_per_m3 = 0.0;
  double no_mol_per_kg = 0.0;  // kinetic NO at the zone exit
  double n2o_mol_per_kg = 0.0;
  double no_equilibrium_mol_per_kg = 0.0;
  int equilibrium_iterations = 0;
  int cvode_steps = 0;
};

/// Summary of a chain evaluation (architecture §3).
struct ChainSummary {
  Termination termination = Termination::kFailure;
  std::string message;
  int iterations = 0;           // equilibrium iterations of all zones
  double final_residual = 0.0;  // largest final equilibrium residual of the zones
  bool converged() const { return termination == Termination::kConverged; }
  std::string BriefReport() const;
};

struct ChainResult {
  ChainSummary summary;
  bool bad_input = false;   // invalid inlet state or options (nothing evaluated)
  bool infeasible = false;  // the zone air fractions exceed the liner air
  std::vector<ZoneResult> zones;
  double ei_nox_g_per_kg = 0.0;
  double ei_co2_g_per_kg = 0.0;
  double ei_h2o_g_per_kg = 0.0;
  bool co_resolved = false;  // always false: no CO kinetics
  double exit_T_K = 0.0;
  double far_st = 0.0;
  /// Warm start of the next evaluation: per zone {T, ln n, pi_1..pi_E} (<= 32 doubles).
  std::vector<double> warm_start;
};

class ReactorChain {
 public:
  /// Throws ConfigError / ModelError for an invalid model (geometry, species, thermo).
  explicit ReactorChain(CombustorModel model);
  const CombustorModel& model() const { return model_; }
  const EquilibriumSolver& solver() const { return solver_; }
  double stoichiometric_far() const { return far_st_; }
  /// Doubles per zone in the warm-start vector (2 + elements).
  std::size_t warm_start_stride() const { return 2 + solver_.elements().size(); }

  /// Evaluates the chain. Never throws for a bad inlet state or a solver failure: the summary
  /// says what happened. `warm_start`: a previous result's warm_start (empty = cold start);
  /// a vector of the wrong size is ignored with a note in the summary message.
  ChainResult Evaluate(const ChainInlet& inlet, const ChainOptions& options,
                       const std::vector<double>& warm_start = {}) const;

 private:
  CombustorModel model_;
  EquilibriumSolver solver_;
  const Species* fuel_ = nullptr;
  double far_st_ = 0.0;
  double ei_co2_ = 0.0;
  double ei_h2o_ = 0.0;
  double m_no2_g_per_mol_ = 0.0;
};

struct CalibrationResult {
  ChainSummary summary;
  double volume_scale = 0.0;
  double ei_nox_g_per_kg = 0.0;
  int evaluations = 0;
};

/// The common volume scale at which EI NOx at `inlet` equals `target_ei_g_per_kg` (secant on
/// ln EI over ln scale, relative tolerance `tolerance`). Never throws for non-convergence.
CalibrationResult CalibrateVolumeScale(const ReactorChain& chain, const ChainInlet& inlet,
                                       double target_ei_g_per_kg, const ChainOptions& options,
                                       double tolerance = 1e-6);

}  // namespace hector::emissions
