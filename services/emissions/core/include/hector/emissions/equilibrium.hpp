#pragma once
// Gas-phase chemical equilibrium by minimisation of the Gibbs energy with the element-potential
// Newton method of Gordon & McBride, NASA RP-1311 Part I (1994): iteration equations (2.24)-(2.26)
// reduced to the element potentials pi_i = -lambda_i/RT, the correction of ln n and (HP) of ln T,
// species corrections from eq. (2.18), the control factor lambda of eqs. (3.1)-(3.3) and the
// convergence tests of section 3.6. HP (assigned enthalpy and pressure) and TP problems; ideal
// gases only (no condensed products, no ions).
#include <string>
#include <string_view>
#include <vector>

#include "hector/emissions/nasa9.hpp"

namespace hector::emissions {

/// Which two state variables are assigned.
enum class EquilibriumProblemKind { kTP, kHP };

/// Solver termination (architecture §3 Summary).
enum class Termination { kConverged, kNoConvergence, kFailure };
std::string_view TerminationName(Termination t);

/// Solver options; defaults are NASA CEA's except the tighter element-balance test.
struct EquilibriumOptions {
  int max_iterations = 200;
  /// RP-1311 eq. (3.5): n_j |Dln n_j| / sum n_j and n |Dln n| / sum n_j below this.
  double composition_tolerance = 0.5e-5;
  /// RP-1311 section 3.6: |Dln T| below this (HP).
  double temperature_tolerance = 1.0e-4;
  /// |b_i0 - sum_j a_ij n_j| <= element_tolerance * max_i b_i0 (CEA uses 1e-6).
  double element_tolerance = 1.0e-9;
  /// Initial estimate of an HP cold start (CEA: 3800 K), K.
  double initial_temperature_K = 3800.0;
  /// Temperatures the iterate may not leave (the NASA-9 fits of the data), K.
  double min_temperature_K = 200.0;
  double max_temperature_K = 6000.0;
  bool IsValid(std::string* why = nullptr) const;
};

/// The assigned state and the reactant elements.
struct EquilibriumProblem {
  EquilibriumProblemKind kind = EquilibriumProblemKind::kHP;
  double pressure_Pa = kAtmosphere_Pa;
  /// TP: the temperature; HP: ignored (the result carries the adiabatic temperature), K.
  double temperature_K = 0.0;
  /// HP: absolute specific enthalpy of the reactants (with heats of formation), J/kg.
  double enthalpy_J_per_kg = 0.0;
  /// Element amounts b_i0 of the reactants, mol per kg of mixture, in the order of
  /// EquilibriumSolver::elements().
  std::vector<double> element_mol_per_kg;
};

/// An equilibrium state (also the warm start of the next solve).
struct EquilibriumState {
  double temperature_K = 0.0;
  double pressure_Pa = 0.0;
  std::vector<double> species_mol_per_kg;  // n_j, order of EquilibriumSolver::species()
  std::vector<double> ln_species;          // ln n_j (kept for trace species below 1e-300)
  double total_mol_per_kg = 0.0;           // the iteration variable n
  std::vector<double> element_potentials;  // pi_i = -lambda_i/(RT), order of elements()
  /// Mole fraction n_j / sum n_j.
  std::vector<double> MoleFractions() const;
  bool empty() const { return species_mol_per_kg.empty(); }
};

/// Solver result summary (architecture §3).
struct EquilibriumSummary {
  Termination termination = Termination::kFailure;
  std::string message;
  int iterations = 0;
  double final_residual = 0.0;  // max of the scaled corrections of the last iteration
  bool converged() const { return termination == Termination::kConverged; }
  std::string BriefReport() const;
};

/// A fixed product species set over the thermo data; solves any number of problems.
class EquilibriumSolver {
 public:
  /// `species`: gaseous product names of `db` (ConfigError if unknown, condensed or repeated).
  /// The elements are those of the species, in first-appearance order.
  EquilibriumSolver(const ThermoDatabase& db, const std::vector<std::string>& species);

  const std::vector<std::string>& species() const { return names_; }
  const std::vector<std::string>& elements() const { return elements_; }
  const Species& species_data(std::size_t j) const { return *data_[j]; }
  /// a_ij: atoms of element i in species j.
  double Atoms(std::size_t element, std::size_t species) const {
    return a_[element * names_.size() + species];
  }
  /// Index of a species or element, or -1.
  int SpeciesIndex(std::string_view name) const;
  int ElementIndex(std::string_view symbol) const;

  /// Solves `problem`. With a non-empty `warm_start` (same solver), its composition and
  /// temperature start the iteration; otherwise the CEA cold start (n_j = 0.1 kmol/kg / NS).
  /// Never throws for non-convergence: the summary says what happened and `out` holds the last
  /// iterate. Throws hector::ModelError for an invalid problem (sizes, negative b_i0, P <= 0,
  /// an element with b_i0 > 0 that no species carries).
  EquilibriumSummary Solve(const EquilibriumProblem& problem, const EquilibriumOptions& options,
                           const EquilibriumState* warm_start, EquilibriumState* out) const;

  /// Specific enthalpy of a state, J/kg.
  double Enthalpy_J_per_kg(const EquilibriumState& s) const;
  /// Dimensionless chemical potential mu_j/(RT) of species j in a state (eq. 2.11).
  double ChemicalPotentialOverRT(const EquilibriumState& s, std::size_t j) const;

 private:
  std::vector<std::string> names_;
  std::vector<const Species*> data_;
  std::vector<std::string> elements_;
  std::vector<double> a_;  // elements x species, row-major
};

/// The compact warm start of a state: {T_K, ln n, pi_i (order of elements())}; empty for an
/// empty state. 2 + (number of elements) values whatever the species count.
std::vector<double> PackWarmStart(const EquilibriumState& s);
/// Equilibrium state reconstructed from a packed warm start `w` (2 + elements values) at
/// `pressure_Pa`: ln n_j = sum_i a_ij pi_i - g_j/RT - ln(P/P0) + ln n (the Gibbs condition),
/// capped at n_j <= n.
EquilibriumState StateFromPotentials(const EquilibriumSolver& solver, const double* w,
                                     double pressure_Pa);

}  // namespace hector::emissions
