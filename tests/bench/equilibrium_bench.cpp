// Equilibrium benchmark (not a test): median wall time of one HP solve of Jet-A(g)/dry air with
// the 14-species CEA reference set and with the 18-species default set, from a cold start and
// warm-started from the solution at a neighbouring state (phi - 0.01, as one segment to the
// next). Usage: hector-equilibrium-bench [repetitions]  (default 2000). Numbers go to
// docs/benchmarks.md by hand.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/emissions/reactants.hpp"

namespace {

using namespace hector::emissions;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

EquilibriumProblem Problem(const ThermoDatabase& db, const EquilibriumSolver& s, double phi) {
  auto fa = MakeFuelAir(db, "Jet-A(g)", phi, 600.0, 600.0);
  EquilibriumProblem p;
  p.kind = EquilibriumProblemKind::kHP;
  p.pressure_Pa = 7.0 * kAtmosphere_Pa;
  p.enthalpy_J_per_kg = fa.mixture.Enthalpy_J_per_kg();
  p.element_mol_per_kg = fa.mixture.ElementVector(s);
  return p;
}

void Run(const ThermoDatabase& db, const std::vector<std::string>& species, const char* label,
         int reps) {
  EquilibriumSolver solver(db, species);
  const double phis[] = {0.3, 0.5, 0.7, 0.9, 1.0, 1.2};
  std::vector<double> cold_us, warm_us;
  std::vector<int> cold_it, warm_it;
  EquilibriumOptions o;
  for (double phi : phis) {
    const auto p = Problem(db, solver, phi);
    const auto prev = Problem(db, solver, phi - 0.01);
    EquilibriumState start;
    if (!solver.Solve(prev, o, nullptr, &start).converged()) std::abort();
    for (int r = 0; r < reps; ++r) {
      EquilibriumState st;
      auto t0 = std::chrono::steady_clock::now();
      auto sc = solver.Solve(p, o, nullptr, &st);
      auto t1 = std::chrono::steady_clock::now();
      auto sw = solver.Solve(p, o, &start, &st);
      auto t2 = std::chrono::steady_clock::now();
      if (!sc.converged() || !sw.converged()) std::abort();
      cold_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      warm_us.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
      cold_it.push_back(sc.iterations);
      warm_it.push_back(sw.iterations);
    }
  }
  std::vector<double> ci(cold_it.begin(), cold_it.end()), wi(warm_it.begin(), warm_it.end());
  std::printf("%-22s cold %8.1f us (median, %4.0f iterations)   warm %8.1f us (%4.0f iterations)\n",
              label, Median(cold_us), Median(ci), Median(warm_us), Median(wi));
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 2000;
  const auto db =
      ThermoDatabase::Load(std::string(HECTOR_SOURCE_DIR) + "/data/thermo/nasa9_cea_subset.inp");
  std::printf("HP, Jet-A(g)/dry air, 600 K, 7 atm, phi 0.3-1.2, %d repetitions per phi\n", reps);
  Run(db, ReferenceProducts14(), "14 species (CEA set)", reps);
  Run(db, DefaultProducts18(), "18 species (default)", reps);
  Run(db, db.GasProductNames(), "34 species (subset)", reps);
  return 0;
}
