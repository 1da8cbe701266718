#pragma once
// NOx kinetics of one stirred-reactor zone (methodology §4.1, §4.2). The zone's temperature,
// pressure and radical pool (O, O2, OH, H, N2, HO2 and the third bodies) are those of its
// chemical equilibrium and stay fixed while NO and N2O evolve over the residence time:
//  - extended Zeldovich (Hanson & Salimian 1984 forward rates), N in quasi-steady state:
//      R1 N2 + O <=> NO + N,  R2 N + O2 <=> NO + O,  R3 N + OH <=> NO + H;
//  - the N2O route (GRI-Mech 3.0), N2O a kinetic (transported) species, never taken from the
//    equilibrium: R4 N2O (+M) <=> N2 + O (+M) (Lindemann fall-off; efficiencies H2O 6, CO2 2,
//    CO 1.5, H2 2, Ar 0.625, others 1), R5 N2O + O <=> N2 + O2, R6 N2O + O <=> 2 NO,
//    R7 N2O + H <=> N2 + OH, R8 N2O + OH <=> N2 + HO2;
//  - prompt NO (De Soete global form, ANSYS Fluent theory guide): OFF by default. It needs a fuel
//    concentration, which is zero in an equilibrium reactor; it acts only if the caller sets
//    `prompt_fuel_mole_fraction` > 0 explicitly (its constants are not confirmed from a primary
//    source, methodology §4.2).
// Every reverse rate is k_f / K_c with K_c from the NASA-9 data of the same ThermoDatabase.
// The state is the specific amount (mol per kg of mixture) of NO and N2O: it is conserved when
// zones mix, so it is carried from zone to zone unchanged by the mixing itself.
// Integration: CVODE (BDF, dense) through CvodeIntegrator over the zone residence time (a batch
// reactor at the zone's equilibrium state; the zone is perfectly stirred in T and radicals).
#include <array>
#include <string>

#include "hector/emissions/cvode_integrator.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/nasa9.hpp"

namespace hector::emissions {

/// Reaction switches (for the kinetic-response tests and studies).
struct NoxKineticsOptions {
  bool zeldovich = true;  // R1-R3
  bool n2o_route = true;  // R4-R8
  bool prompt = false;    // De Soete; acts only with prompt_fuel_mole_fraction > 0
  /// Fuel mole fraction for the prompt term ([FUEL] is zero in an equilibrium zone): 0 = undefined.
  double prompt_fuel_mole_fraction = 0.0;
  /// Carbon atoms per fuel molecule for the De Soete correction factor f (C12H23: 12).
  double prompt_fuel_carbon_atoms = 12.0;
  /// Multiplies k1f (test knob; the reverse rate follows through K_c).
  double k1f_multiplier = 1.0;
  /// CVODE tolerances on the specific amounts (mol/kg; NO ~1e-4, N2O ~1e-7 in a combustor):
  /// rtol 1e-7, atol 1e-14 keep EI NOx within ~1e-9 relative of rtol 1e-9 at half the steps.
  CvodeOptions cvode{1e-7, 1e-14, 20000};
  bool IsValid(std::string* why = nullptr) const;
};

/// Rate constants at one state (cm3, mol, s).
struct NoxRateConstants {
  std::array<double, 8> kf{};  // R1..R8 forward (R4: the fall-off value at [M], 1/s)
  std::array<double, 8> kr{};  // reverse = kf / Kc
  std::array<double, 8> kc{};  // Kc in mol/cm3 units
};

/// The fixed background of a zone: T, P, density and the concentrations the rates need.
struct NoxZoneGas {
  double temperature_K = 0.0;
  double pressure_Pa = 0.0;
  double density_kg_per_m3 = 0.0;
  double phi = 0.0;                // equivalence ratio of the zone (prompt factor f)
  double total_mol_per_cm3 = 0.0;  // P / (R T)
  // mol/cm3
  double n2 = 0.0, o2 = 0.0, o = 0.0, oh = 0.0, h = 0.0, ho2 = 0.0;
  double third_body = 0.0;      // [M] with the R4 efficiencies
  double no_equilibrium = 0.0;  // the zone equilibrium's NO (diagnostics and tests only)
};

/// NO and N2O, mol per kg of mixture.
struct NoxState {
  double no_mol_per_kg = 0.0;
  double n2o_mol_per_kg = 0.0;
};

class NoxKinetics {
 public:
  /// Looks up N2, O2, O, N, NO, OH, H, N2O, HO2 in `db` for the equilibrium constants
  /// (ConfigError if one is missing). Throws ModelError for invalid options.
  NoxKinetics(const ThermoDatabase& db, const NoxKineticsOptions& options);

  const NoxKineticsOptions& options() const { return options_; }

  /// The zone background from an equilibrium state of `solver`. Species the solver does not carry
  /// count as zero (e.g. HO2 in the 14-species set: R8 then has no reverse rate).
  NoxZoneGas ZoneGas(const EquilibriumSolver& solver, const EquilibriumState& state,
                     double phi) const;

  NoxRateConstants RateConstants(double temperature_K, double third_body_mol_per_cm3) const;
  /// K_c of R1..R8 (mol/cm3 units) from the NASA-9 Gibbs functions.
  std::array<double, 8> EquilibriumConstants(double temperature_K) const;

  /// Quasi-steady N concentration, mol/cm3, for NO at `no_mol_per_cm3`.
  double NitrogenQuasiSteady(const NoxZoneGas& gas, const NoxRateConstants& k,
                             double no_mol_per_cm3) const;
  /// d[NO]/dt and d[N2O]/dt, mol/(cm3 s), at concentrations [NO], [N2O] (mol/cm3).
  std::array<double, 2> ConcentrationRates(const NoxZoneGas& gas, const NoxRateConstants& k,
                                           double no_mol_per_cm3, double n2o_mol_per_cm3) const;
  /// The same as derivatives of the specific amounts, mol/(kg s).
  std::array<double, 2> Derivatives(const NoxZoneGas& gas, const NoxRateConstants& k,
                                    const NoxState& y) const;

  /// Integrates `y` over `residence_time_s` at the fixed zone state (CVODE). Never throws for an
  /// integration failure (the summary says what happened; `y` holds the last state).
  CvodeSummary Integrate(const NoxZoneGas& gas, double residence_time_s, NoxState& y) const;

 private:
  NoxKineticsOptions options_;
  // N2, O2, O, N, NO, OH, H, N2O, HO2
  std::array<const Species*, 9> sp_{};
};

/// Gram of NO2 per mol (NOx is reported as NO2-equivalent mass), from the thermo data.
double NO2MolarMass_g_per_mol(const ThermoDatabase& db);

}  // namespace hector::emissions
