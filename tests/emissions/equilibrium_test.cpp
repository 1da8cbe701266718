// Equilibrium solver identities: element conservation and the Gibbs-minimum conditions
// (mu_j/RT = sum_i a_ij pi_i for every species present, RP-1311 Part I eq. (2.18) at convergence)
// at every converged state of a cold-start grid (lean to rich, 300-900 K reactants, 0.5-30 atm,
// HP and TP, several product sets); warm start; reported non-convergence and failures.
#include "hector/emissions/equilibrium.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hector/common/errors.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/emissions/reactants.hpp"

namespace hector::emissions {
namespace {

const ThermoDatabase& Db() {
  static const ThermoDatabase db =
      ThermoDatabase::Load(std::string(HECTOR_SOURCE_DIR) + "/data/thermo/nasa9_cea_subset.inp");
  return db;
}

EquilibriumProblem MakeProblem(const EquilibriumSolver& solver, const std::string& fuel, double phi,
                               double t_in_K, double p_atm, bool hp, double t_K = 0.0) {
  auto fa = MakeFuelAir(Db(), fuel, phi, t_in_K, t_in_K);
  EquilibriumProblem p;
  p.kind = hp ? EquilibriumProblemKind::kHP : EquilibriumProblemKind::kTP;
  p.pressure_Pa = p_atm * kAtmosphere_Pa;
  p.temperature_K = t_K;
  p.enthalpy_J_per_kg = fa.mixture.Enthalpy_J_per_kg();
  p.element_mol_per_kg = fa.mixture.ElementVector(solver);
  return p;
}

// Checks computed in the test from the species data, independent of the solver's internals.
void ExpectIdentities(const EquilibriumSolver& solver, const EquilibriumProblem& p,
                      const EquilibriumState& st, const std::string& label) {
  const auto& el = solver.elements();
  double b_max = 0.0;
  for (double b : p.element_mol_per_kg) b_max = std::max(b_max, b);
  for (std::size_t i = 0; i < el.size(); ++i) {
    double b = 0.0;
    for (std::size_t j = 0; j < solver.species().size(); ++j) {
      b += solver.species_data(j).Atoms(el[i]) * st.species_mol_per_kg[j];
    }
    EXPECT_LE(std::abs(b - p.element_mol_per_kg[i]), 1e-9 * b_max)
        << label << ": element " << el[i] << " " << b << " vs " << p.element_mol_per_kg[i];
  }
  const auto x = st.MoleFractions();
  const double t = st.temperature_K;
  double worst = 0.0;
  std::string worst_name;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (!(x[j] > 0.0)) continue;
    const Species& s = solver.species_data(j);
    const double mu = s.HOverRT(t) - s.SOverR(t) + std::log(x[j]) +
                      std::log(st.pressure_Pa / kStandardPressure_Pa);
    double sum = 0.0;
    for (std::size_t i = 0; i < el.size(); ++i) sum += s.Atoms(el[i]) * st.element_potentials[i];
    if (std::abs(mu - sum) > worst) {
      worst = std::abs(mu - sum);
      worst_name = s.name;
    }
  }
  EXPECT_LE(worst, 1e-6) << label << ": Gibbs condition worst for " << worst_name;
  if (p.kind == EquilibriumProblemKind::kHP) {
    const double h = solver.Enthalpy_J_per_kg(st);
    EXPECT_LE(std::abs(h - p.enthalpy_J_per_kg), 1e-6 * std::max(1e5, std::abs(h))) << label;
  } else {
    EXPECT_DOUBLE_EQ(st.temperature_K, p.temperature_K) << label;
  }
  double sum_x = 0.0;
  for (double v : x) sum_x += v;
  EXPECT_NEAR(sum_x, 1.0, 1e-12) << label;
}

TEST(EquilibriumSolver, ColdStartGridLeanToRichHP) {
  EquilibriumSolver solver(Db(), DefaultProducts18());
  int n = 0;
  int max_it = 0;
  for (const char* fuel : {"Jet-A(g)", "Jet-A(L)"}) {
    for (double phi : {0.2, 0.4, 0.7, 0.9, 1.0, 1.1, 1.4, 2.0}) {
      for (double t_in : {300.0, 500.0, 600.0, 900.0}) {
        if (std::string(fuel) == "Jet-A(L)" && t_in > 550.0) continue;  // fit 220-550 K
        for (double p_atm : {0.5, 1.0, 5.0, 30.0}) {
          const auto p = MakeProblem(solver, fuel, phi, t_in, p_atm, true);
          EquilibriumState st;
          const auto sum = solver.Solve(p, EquilibriumOptions{}, nullptr, &st);
          const std::string label = std::string(fuel) + " phi " + std::to_string(phi) + " T_in " +
                                    std::to_string(t_in) + " P " + std::to_string(p_atm);
          ASSERT_TRUE(sum.converged()) << label << ": " << sum.BriefReport();
          ExpectIdentities(solver, p, st, label);
          max_it = std::max(max_it, sum.iterations);
          ++n;
        }
      }
    }
  }
  EXPECT_EQ(n, 8 * (4 * 4 + 2 * 4));  // Jet-A(L) only at 300 and 500 K
  EXPECT_LE(max_it, 60);
}

TEST(EquilibriumSolver, ColdStartTPAndOtherProductSets) {
  const std::vector<std::vector<std::string>> sets = {ReferenceProducts14(),
                                                      DefaultProducts18(),
                                                      Db().GasProductNames(),
                                                      {"N2", "O2", "Ar", "CO2", "H2O", "CO", "H2"}};
  for (const auto& set : sets) {
    EquilibriumSolver solver(Db(), set);
    for (double phi : {0.3, 1.0, 1.8}) {
      for (double t : {800.0, 1500.0, 2400.0, 3200.0}) {
        for (double p_atm : {0.5, 30.0}) {
          const auto p = MakeProblem(solver, "Jet-A(g)", phi, 300.0, p_atm, false, t);
          EquilibriumState st;
          const auto sum = solver.Solve(p, EquilibriumOptions{}, nullptr, &st);
          const std::string label = std::to_string(set.size()) + " species phi " +
                                    std::to_string(phi) + " T " + std::to_string(t);
          ASSERT_TRUE(sum.converged()) << label << ": " << sum.BriefReport();
          ExpectIdentities(solver, p, st, label);
        }
      }
    }
  }
}

TEST(EquilibriumSolver, MethaneAndAllSpeciesHP) {
  EquilibriumSolver solver(Db(), Db().GasProductNames());
  for (double phi : {0.5, 1.0, 1.5}) {
    const auto p = MakeProblem(solver, "CH4", phi, 600.0, 10.0, true);
    EquilibriumState st;
    const auto sum = solver.Solve(p, EquilibriumOptions{}, nullptr, &st);
    ASSERT_TRUE(sum.converged()) << sum.BriefReport();
    ExpectIdentities(solver, p, st, "CH4 phi " + std::to_string(phi));
  }
}

TEST(EquilibriumSolver, WarmStartConvergesFasterToTheSameState) {
  EquilibriumSolver solver(Db(), DefaultProducts18());
  const auto p0 = MakeProblem(solver, "Jet-A(L)", 0.60, 500.0, 10.0, true);
  EquilibriumState s0;
  ASSERT_TRUE(solver.Solve(p0, EquilibriumOptions{}, nullptr, &s0).converged());
  const auto p1 = MakeProblem(solver, "Jet-A(L)", 0.62, 520.0, 10.5, true);
  EquilibriumState cold, warm;
  const auto sc = solver.Solve(p1, EquilibriumOptions{}, nullptr, &cold);
  const auto sw = solver.Solve(p1, EquilibriumOptions{}, &s0, &warm);
  ASSERT_TRUE(sc.converged());
  ASSERT_TRUE(sw.converged());
  EXPECT_LT(sw.iterations, sc.iterations);
  EXPECT_NEAR(warm.temperature_K, cold.temperature_K, 1e-6);
  const auto xc = cold.MoleFractions();
  const auto xw = warm.MoleFractions();
  for (std::size_t j = 0; j < xc.size(); ++j) {
    EXPECT_NEAR(xw[j], xc[j], 1e-8 * xc[j] + 1e-14) << solver.species()[j];
  }
  ExpectIdentities(solver, p1, warm, "warm");
  // A warm start from a very different state (rich, cold) still converges.
  const auto p2 = MakeProblem(solver, "Jet-A(L)", 1.9, 300.0, 0.5, true);
  EquilibriumState far;
  ASSERT_TRUE(solver.Solve(p2, EquilibriumOptions{}, &s0, &far).converged());
  ExpectIdentities(solver, p2, far, "warm from far");
}

TEST(EquilibriumSolver, NonConvergenceIsReportedNotSilent) {
  EquilibriumSolver solver(Db(), DefaultProducts18());
  const auto p = MakeProblem(solver, "Jet-A(g)", 1.0, 300.0, 1.0, true);
  EquilibriumOptions o;
  o.max_iterations = 3;
  EquilibriumState st;
  const auto sum = solver.Solve(p, o, nullptr, &st);
  EXPECT_EQ(sum.termination, Termination::kNoConvergence);
  EXPECT_EQ(sum.iterations, 3);
  EXPECT_NE(sum.message.find("no convergence in 3 iterations"), std::string::npos) << sum.message;
  EXPECT_GT(sum.final_residual, 0.0);
  EXPECT_FALSE(st.empty());
}

TEST(EquilibriumSolver, TemperatureOutsideTheDataIsAFailure) {
  EquilibriumSolver solver(Db(), ReferenceProducts14());
  auto p = MakeProblem(solver, "Jet-A(g)", 1.0, 300.0, 1.0, true);
  p.enthalpy_J_per_kg = 3.0e7;  // far above any flame: T would exceed 6000 K
  EquilibriumState st;
  const auto sum = solver.Solve(p, EquilibriumOptions{}, nullptr, &st);
  EXPECT_EQ(sum.termination, Termination::kFailure);
  EXPECT_NE(sum.message.find("temperature left the range"), std::string::npos) << sum.message;
}

TEST(EquilibriumSolver, VeryRichNeedsHydrocarbonProducts) {
  // phi 3 Jet-A: 11.8 O atoms per 12 C; without a hydrocarbon product no gas state holds the
  // carbon, which is reported as a failure; with the whole subset (CH4, HCN, ...) it converges.
  EquilibriumSolver no_hc(Db(), DefaultProducts18());
  const auto p = MakeProblem(no_hc, "Jet-A(g)", 3.0, 300.0, 0.5, true);
  EquilibriumState st;
  const auto sum = no_hc.Solve(p, EquilibriumOptions{}, nullptr, &st);
  EXPECT_NE(sum.termination, Termination::kConverged);
  EXPECT_FALSE(sum.message.empty());
  EquilibriumSolver all(Db(), Db().GasProductNames());
  for (double phi : {3.0, 4.0}) {
    const auto q = MakeProblem(all, "Jet-A(g)", phi, 900.0, 30.0, true);
    const auto s = all.Solve(q, EquilibriumOptions{}, nullptr, &st);
    ASSERT_TRUE(s.converged()) << phi << ": " << s.BriefReport();
    ExpectIdentities(all, q, st, "rich " + std::to_string(phi));
  }
}

TEST(EquilibriumSolver, PreconditionErrorsThrow) {
  EquilibriumSolver solver(Db(), ReferenceProducts14());
  auto p = MakeProblem(solver, "Jet-A(g)", 1.0, 300.0, 1.0, false, 2000.0);
  EquilibriumState st;
  EquilibriumOptions bad;
  bad.max_iterations = 0;
  EXPECT_FALSE(bad.IsValid());
  EXPECT_THROW(solver.Solve(p, bad, nullptr, &st), ModelError);
  auto q = p;
  q.pressure_Pa = -1.0;
  EXPECT_THROW(solver.Solve(q, EquilibriumOptions{}, nullptr, &st), ModelError);
  q = p;
  q.temperature_K = 7000.0;
  EXPECT_THROW(solver.Solve(q, EquilibriumOptions{}, nullptr, &st), ModelError);
  q = p;
  q.element_mol_per_kg.pop_back();
  EXPECT_THROW(solver.Solve(q, EquilibriumOptions{}, nullptr, &st), ModelError);
  // Hydrogen in the reactants but no product species carrying it.
  EquilibriumSolver dry(Db(), {"N2", "O2", "Ar", "CO2", "CO"});
  auto fa = MakeFuelAir(Db(), "Jet-A(g)", 0.5, 300.0, 300.0);
  EXPECT_THROW(fa.mixture.ElementVector(dry), ModelError);
  EXPECT_THROW(EquilibriumSolver(Db(), {"N2", "Kryptonite"}), ConfigError);
  EXPECT_THROW(EquilibriumSolver(Db(), {"N2", "N2"}), ConfigError);
  EXPECT_THROW(EquilibriumSolver(Db(), {"N2", "Jet-A(L)"}), ConfigError);
}

TEST(EquilibriumSolver, AbsentElementRemovesItsSpecies) {
  // Hydrogen-free reactants (CO burning in dry air) with the 18-species set: every H species
  // is absent and the rest converges.
  EquilibriumSolver solver(Db(), DefaultProducts18());
  ReactantMixture mix;
  mix.Add(Db().Get("CO"), 0.2, 300.0);
  mix.Add(Db().Get("O2"), 0.2, 300.0);
  mix.Add(Db().Get("N2"), 0.6, 300.0);
  EquilibriumProblem p;
  p.kind = EquilibriumProblemKind::kHP;
  p.pressure_Pa = kAtmosphere_Pa;
  p.enthalpy_J_per_kg = mix.Enthalpy_J_per_kg();
  p.element_mol_per_kg = mix.ElementVector(solver);
  EquilibriumState st;
  const auto sum = solver.Solve(p, EquilibriumOptions{}, nullptr, &st);
  ASSERT_TRUE(sum.converged()) << sum.BriefReport();
  EXPECT_EQ(st.species_mol_per_kg[static_cast<std::size_t>(solver.SpeciesIndex("H2O"))], 0.0);
  EXPECT_GT(st.temperature_K, 1500.0);  // a CO/air flame, far above the reactants
  ExpectIdentities(solver, p, st, "CO/air");
}

}  // namespace
}  // namespace hector::emissions
