#include "hector/emissions/reactants.hpp"

#include <cmath>
#include <cstdio>

#include "hector/common/errors.hpp"

namespace hector::emissions {

namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

// RP-1311 Part I section 9 (equivalence ratio): valences of the elements in this project.
double Valence(const std::string& element) {
  if (element == "C") return 4.0;
  if (element == "H") return 1.0;
  if (element == "O") return -2.0;
  if (element == "N" || element == "Ar") return 0.0;
  throw ModelError("reactants", "element", element, "one of C, H, O, N, Ar (known valence)");
}

}  // namespace

std::vector<std::pair<std::string, double>> DryAirMoleFractions() {
  return {{"N2", 0.78084}, {"O2", 0.209476}, {"Ar", 0.009365}, {"CO2", 0.000319}};
}

std::vector<std::string> ReferenceProducts14() {
  return {"N2", "O2", "Ar", "CO2", "H2O", "CO", "H2", "OH", "H", "O", "NO", "NO2", "N2O", "N"};
}

std::vector<std::string> DefaultProducts18() {
  return {"N2", "O2", "Ar",  "CO2", "H2O", "CO", "H2",  "OH",   "H",
          "O",  "NO", "NO2", "N2O", "N",   "NH", "HO2", "H2O2", "HNO"};
}

void ReactantMixture::Add(const Species& species, double mass_fraction, double temperature_K) {
  if (!(mass_fraction >= 0.0) || !std::isfinite(mass_fraction)) {
    throw ModelError("reactants", species.name + ".mass_fraction", Num(mass_fraction), ">= 0");
  }
  if (species.intervals.empty()) {
    if (std::abs(temperature_K - species.assigned_T_K) > 1e-6) {
      throw ModelError("reactants", species.name + ".T_K", Num(temperature_K),
                       "the assigned temperature " + Num(species.assigned_T_K) +
                           " K of this enthalpy-only reactant");
    }
  } else if (temperature_K < species.t_min_K() || temperature_K > species.t_max_K()) {
    throw ModelError("reactants", species.name + ".T_K", Num(temperature_K),
                     "within the NASA-9 fit of the species [" + Num(species.t_min_K()) + ", " +
                         Num(species.t_max_K()) + "] K");
  }
  components_.push_back({&species, mass_fraction, temperature_K});
}

std::map<std::string, double> ReactantMixture::ElementMolPerKg() const {
  std::map<std::string, double> b;
  for (const auto& c : components_) {
    const double mol_per_kg = c.mass_fraction / c.species->molar_mass_kg_per_mol;
    for (const auto& [e, n] : c.species->elements) b[e] += n * mol_per_kg;
  }
  return b;
}

double ReactantMixture::Enthalpy_J_per_kg() const {
  double h = 0.0;
  for (const auto& c : components_) {
    h += c.mass_fraction / c.species->molar_mass_kg_per_mol *
         c.species->H_J_per_mol(c.temperature_K);
  }
  return h;
}

std::vector<double> ReactantMixture::ElementVector(const EquilibriumSolver& solver) const {
  std::vector<double> b(solver.elements().size(), 0.0);
  for (const auto& [e, v] : ElementMolPerKg()) {
    const int i = solver.ElementIndex(e);
    if (i < 0) {
      if (v == 0.0) continue;
      throw ModelError("reactants", "element", e,
                       "carried by at least one product species of the solver");
    }
    b[static_cast<std::size_t>(i)] = v;
  }
  return b;
}

double ValencePerKg(const std::vector<std::pair<const Species*, double>>& mole_fractions) {
  double v = 0.0;
  double m = 0.0;
  for (const auto& [s, x] : mole_fractions) {
    for (const auto& [e, n] : s->elements) v += x * n * Valence(e);
    m += x * s->molar_mass_kg_per_mol;
  }
  return v / m;
}

FuelAirReactants MakeFuelAir(const ThermoDatabase& db, const std::string& fuel, double phi,
                             double fuel_T_K, double air_T_K) {
  if (!(phi > 0.0) || !std::isfinite(phi)) {
    throw ModelError("reactants", "phi", Num(phi), "phi > 0");
  }
  const Species& f = db.Get(fuel);
  std::vector<std::pair<const Species*, double>> air;
  double air_molar_mass = 0.0;
  for (const auto& [name, x] : DryAirMoleFractions()) {
    const Species& s = db.Get(name);
    air.emplace_back(&s, x);
    air_molar_mass += x * s.molar_mass_kg_per_mol;
  }
  const double v_fuel = ValencePerKg({{&f, 1.0}});
  const double v_air = ValencePerKg(air);
  if (!(v_fuel > 0.0)) {
    throw ModelError("reactants", "fuel", fuel, "a fuel (positive valence sum, RP-1311 eq. 9.19)");
  }
  FuelAirReactants r;
  // RP-1311 eq. (9.19): (F/O)st = -sum(V_i b_i)_oxidant / sum(V_i b_i)_fuel.
  r.stoichiometric_far = -v_air / v_fuel;
  r.far = phi * r.stoichiometric_far;
  const double y_fuel = r.far / (1.0 + r.far);
  r.mixture.Add(f, y_fuel, fuel_T_K);
  for (const auto& [s, x] : air) {
    r.mixture.Add(*s, (1.0 - y_fuel) * x * s->molar_mass_kg_per_mol / air_molar_mass, air_T_K);
  }
  return r;
}

}  // namespace hector::emissions
