#pragma once
// Reactant mixtures: element amounts and absolute enthalpy of fuel + oxidant, the equivalence
// ratio of NASA CEA (RP-1311 Part I eq. (9.19): valences C +4, H +1, O -2, N 0, Ar 0) and the dry
// air of the reference composition (methodology §4.2; validation SOURCE.md).
#include <map>
#include <string>
#include <vector>

#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/nasa9.hpp"

namespace hector::emissions {

/// Dry air, mole fractions N2/O2/Ar/CO2 = 78.084/20.9476/0.9365/0.0319 mol %.
std::vector<std::pair<std::string, double>> DryAirMoleFractions();

/// One reactant: a species of the thermo data at a temperature with a mass fraction.
struct ReactantComponent {
  const Species* species = nullptr;
  double mass_fraction = 0.0;
  double temperature_K = 0.0;
};

/// A mixture of reactants per kilogram.
class ReactantMixture {
 public:
  /// Throws hector::ModelError if T lies outside the species' fit (no extrapolation for
  /// reactants: e.g. Jet-A(L) is valid 220-550 K only) or the fraction is negative.
  void Add(const Species& species, double mass_fraction, double temperature_K);
  const std::vector<ReactantComponent>& components() const { return components_; }
  /// Element amounts, mol per kg of mixture.
  std::map<std::string, double> ElementMolPerKg() const;
  /// Absolute specific enthalpy (heats of formation included), J/kg.
  double Enthalpy_J_per_kg() const;
  /// Element vector in the order of `solver.elements()`; ModelError if the reactants carry an
  /// element that no product species carries.
  std::vector<double> ElementVector(const EquilibriumSolver& solver) const;

 private:
  std::vector<ReactantComponent> components_;
};

/// CEA's oxidant valence sum per kg (negative) or fuel valence sum per kg (positive) of a
/// mixture of species given by mole fractions.
double ValencePerKg(const std::vector<std::pair<const Species*, double>>& mole_fractions);

/// Fuel + dry air at one equivalence ratio, both entering at their own temperatures.
struct FuelAirReactants {
  double stoichiometric_far = 0.0;  // (F/O)st by mass
  double far = 0.0;                 // phi * (F/O)st
  ReactantMixture mixture;
};

/// Builds fuel/dry-air reactants for a mass-based equivalence ratio phi = (F/O)/(F/O)st.
/// `fuel` names a species of `db` (e.g. "Jet-A(g)", "Jet-A(L)", "CH4"); its enthalpy is taken
/// from its own NASA-9 block at `fuel_T_K` (for Jet-A(L) the liquid fit, whose formation enthalpy
/// contains the latent heat). Air from the N2, O2, Ar, CO2 blocks of `db` at `air_T_K`.
FuelAirReactants MakeFuelAir(const ThermoDatabase& db, const std::string& fuel, double phi,
                             double fuel_T_K, double air_T_K);

/// The 14 product species of the CEA reference set (validation SOURCE.md).
std::vector<std::string> ReferenceProducts14();
/// The 18 product species of methodology §4.1 (the default of `hector equilibrium`).
std::vector<std::string> DefaultProducts18();

}  // namespace hector::emissions
