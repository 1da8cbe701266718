// hector-model-bench (issue 18 item 6; run by `make bench`, never a ctest): the per-evaluation
// cost of each model, on the same points as the older per-model benches (trim_bench,
// engine_bench, equilibrium_bench, emissions_chain_bench) so their rows in docs/benchmarks.md
// stay comparable.
//
//   hector-model-bench [--repeats N] [--case NAME]... [--callgrind]
//
// One line per case: the median, 10th and 90th percentile wall time of one evaluation over
// every repetition, and the mean solver iterations. With --callgrind (run under
// `valgrind --tool=callgrind --collect-atstart=no`), collection is switched on around the
// measured evaluations only and the line says how many there were, so the instruction count
// callgrind reports divided by that number is the cost of one evaluation — a number that does
// not depend on the machine's load.
//
// Cases: trim_warm, trim_retrim, trim_cold (Bo 105, 2200 kg, 0/30/60/90 kt; warm = the converged
// controls 5 kt slower; retrim = those of the same point 1 % heavier, a fuel-burn iteration), engine_warm, engine_cold (250-C20B, 95…15 % power, SLS and 1500 m ISA+20; warm =
// the point 2 % lower in power), equilibrium (HP, Jet-A/air, 18 species, phi 0.3…1.2, cold),
// chain_warm, chain_cold (the four-zone chain at the 250-C20B take-off inlet, foca-approx).
#if HECTOR_HAVE_CALLGRIND
#include <valgrind/callgrind.h>
#define HECTOR_TOGGLE_COLLECT() CALLGRIND_TOGGLE_COLLECT
#else
#define HECTOR_TOGGLE_COLLECT() (void)0
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "hector/common/units.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/emissions/reactants.hpp"
#include "hector/emissions/reactor_chain.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/engine/off_design.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "hector/trim/trim.hpp"

namespace {

using Clock = std::chrono::steady_clock;

bool g_callgrind = false;

/// One measured evaluation: returns its solver iterations (negative = it failed).
using Evaluation = std::function<int()>;

struct Case {
  std::string name;
  std::string what;
  /// Builds the evaluations of one repetition (unmeasured set-up, e.g. warm starts, done here).
  std::function<std::vector<Evaluation>()> prepare;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

int Run(const Case& c, int repeats) {
  std::vector<double> us;
  double iterations = 0.0;
  int failures = 0;
  for (int r = 0; r < repeats; ++r) {
    auto evaluations = c.prepare();
    for (auto& e : evaluations) {
      if (g_callgrind) HECTOR_TOGGLE_COLLECT();
      const auto t0 = Clock::now();
      const int it = e();
      const auto t1 = Clock::now();
      if (g_callgrind) HECTOR_TOGGLE_COLLECT();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      if (it < 0) {
        ++failures;
      } else {
        iterations += it;
      }
    }
  }
  const double n = static_cast<double>(us.size());
  std::printf("%-12s median %9.1f us  p10 %9.1f  p90 %9.1f  iterations %5.2f  evaluations %6zu  "
              "failed %d  | %s\n",
              c.name.c_str(), Percentile(us, 0.5), Percentile(us, 0.1), Percentile(us, 0.9),
              n > 0 ? iterations / n : 0.0, us.size(), failures, c.what.c_str());
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 20;
  std::vector<std::string> only;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--case") == 0 && i + 1 < argc) {
      only.emplace_back(argv[++i]);
    } else if (std::strcmp(argv[i], "--callgrind") == 0) {
#if HECTOR_HAVE_CALLGRIND
      g_callgrind = true;
#else
      std::fprintf(stderr, "%s: built without valgrind/callgrind.h (install-deps.sh --bench)\n", argv[0]);
      return 2;
#endif
    } else {
      std::fprintf(stderr, "usage: %s [--repeats N] [--case NAME]... [--callgrind]\n", argv[0]);
      return 2;
    }
  }
  const std::string root = HECTOR_SOURCE_DIR;

  // Models (loaded once, never measured).
  auto aircraft = hector::trim::LoadAircraftModel(root + "/data/aircraft/bo105.textproto");
  auto engine = hector::engine::LoadEngineModel(root + "/data/engines/allison-250-c20b.textproto");
  auto combustor =
      hector::emissions::LoadCombustor(root + "/data/combustors/allison-250-c20b.textproto",
                                       root + "/data/combustors/allison-250-c20b.foca-approx.calibration.textproto");
  if (!aircraft.aircraft || !engine.engine || !combustor.ok()) {
    std::fprintf(stderr, "hector-model-bench: a model document did not load\n");
    return 1;
  }
  const auto thermo =
      hector::emissions::ThermoDatabase::Load(root + "/data/thermo/nasa9_cea_subset.inp");
  const hector::emissions::EquilibriumSolver equilibrium(thermo,
                                                         hector::emissions::DefaultProducts18());
  const hector::emissions::ReactorChain chain(*combustor.model);
  const auto& ac = *aircraft.aircraft;
  const auto& eng = *engine.engine;

  // warm: the converged controls 5 kt slower; retrim: those of the same point 1 % heavier (the
  // next fuel-burn iteration of a mission segment).
  auto trim_case = [&](bool warm, bool retrim = false) {
    return [&ac, warm, retrim] {
      std::vector<Evaluation> out;
      const hector::trim::Options o;
      for (double kt : {0.0, 30.0, 60.0, 90.0}) {
        hector::trim::FlightCondition fc;
        fc.gross_mass_kg = 2200.0;
        fc.airspeed_m_per_s = kt * hector::units::kMetresPerSecondPerKnot;
        std::optional<hector::trim::Controls> start;
        if (warm) {
          auto prev = fc;
          if (retrim) {
            prev.gross_mass_kg *= 1.01;
          } else {
            prev.airspeed_m_per_s = std::max(0.0, kt - 5.0) * hector::units::kMetresPerSecondPerKnot;
          }
          start = hector::trim::Trim(ac, prev, o).controls;
        }
        out.push_back([&ac, fc, o, start] {
          const auto r = hector::trim::Trim(ac, fc, o, start);
          return r.converged() ? r.summary.iterations : -1;
        });
      }
      return out;
    };
  };
  auto engine_case = [&](bool warm) {
    return [&eng, warm] {
      std::vector<Evaluation> out;
      using hector::engine::AmbientCondition;
      for (AmbientCondition a : {AmbientCondition{0, 0, 0}, AmbientCondition{1500, 0.15, 20}}) {
        for (double f : {0.95, 0.8, 0.6, 0.4, 0.25, 0.15}) {
          const double p = f * eng.references.shaft_power_W;
          std::vector<double> start;
          if (warm) start = hector::engine::SolveOffDesign(eng, a, 0.98 * p).unknowns;
          out.push_back([&eng, a, p, start] {
            const auto r = start.empty() ? hector::engine::SolveOffDesign(eng, a, p)
                                         : hector::engine::SolveOffDesign(eng, a, p, {}, start);
            return r.converged() ? r.summary.iterations : -1;
          });
        }
      }
      return out;
    };
  };
  auto chain_inlet = [] {
    const double pr = 7.10;
    return hector::emissions::ChainInlet{
        pr * 101325.0, 288.15 * (1.0 + (std::pow(pr, 0.4 / 1.4) - 1.0) / 0.8), 1.56 * 0.88, 0.0342};
  };
  auto chain_case = [&](bool warm) {
    return [&chain, chain_inlet, warm] {
      const auto in = chain_inlet();
      std::vector<double> start;
      if (warm) {
        auto prev = in;
        prev.fuel_kg_per_s *= 0.98;
        start = chain.Evaluate(prev, hector::emissions::ChainOptions{}).warm_start;
      }
      return std::vector<Evaluation>{[&chain, in, start] {
        const auto r = chain.Evaluate(in, hector::emissions::ChainOptions{}, start);
        return r.summary.converged() ? r.summary.iterations : -1;
      }};
    };
  };
  auto equilibrium_case = [&] {
    std::vector<Evaluation> out;
    for (double phi : {0.3, 0.5, 0.7, 0.9, 1.0, 1.2}) {
      auto fa = hector::emissions::MakeFuelAir(thermo, "Jet-A(g)", phi, 600.0, 600.0);
      hector::emissions::EquilibriumProblem p;
      p.kind = hector::emissions::EquilibriumProblemKind::kHP;
      p.pressure_Pa = 7.0 * hector::emissions::kAtmosphere_Pa;
      p.enthalpy_J_per_kg = fa.mixture.Enthalpy_J_per_kg();
      p.element_mol_per_kg = fa.mixture.ElementVector(equilibrium);
      out.push_back([&equilibrium, p] {
        hector::emissions::EquilibriumState st;
        const auto s = equilibrium.Solve(p, hector::emissions::EquilibriumOptions{}, nullptr, &st);
        return s.converged() ? s.iterations : -1;
      });
    }
    return out;
  };

  const std::vector<Case> cases = {
      {"trim_warm", "Bo 105 trim, warm (controls 5 kt slower), 0-90 kt", trim_case(true)},
      {"trim_retrim", "Bo 105 trim, warm (controls of the point 1 % heavier), 0-90 kt", trim_case(true, true)},
      {"trim_cold", "Bo 105 trim, cold, 0-90 kt", trim_case(false)},
      {"engine_warm", "250-C20B off-design, warm (2 % less power), 95-15 %", engine_case(true)},
      {"engine_cold", "250-C20B off-design, cold, 95-15 %", engine_case(false)},
      {"equilibrium", "HP equilibrium, Jet-A/air, 18 species, cold, phi 0.3-1.2", equilibrium_case},
      {"chain_warm", "reactor chain, C20B take-off inlet, warm (2 % less fuel)", chain_case(true)},
      {"chain_cold", "reactor chain, C20B take-off inlet, cold", chain_case(false)},
  };
  int rc = 0;
  for (const auto& c : cases) {
    if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
    rc |= Run(c, repeats);
  }
  return rc;
}
