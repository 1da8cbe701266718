// `hector equilibrium --problem hp|tp --fuel NAME --phi X --t-in-K T [--t-K T] --p-atm P
// [--species LIST] [--json] [--in-process]`: chemical equilibrium of a fuel with the dry air of the
// reference composition (both entering at --t-in-K), from the emissions core. The emissions
// service does not serve equilibrium yet, so only --in-process runs; no DDS participant is made.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hector/common/paths.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/emissions/reactants.hpp"

namespace hector::cli {

namespace {

// Splits a comma-separated species list. CEA names may contain commas ("HCHO,formaldehy"), so
// a token joined with the next one is kept together when the joined name is a species of `db`.
// "all" stands for every gaseous product of the data.
std::vector<std::string> SplitSpecies(const std::string& s, const emissions::ThermoDatabase& db) {
  if (s == "all") return db.GasProductNames();
  std::vector<std::string> tokens;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    tokens.push_back(b == std::string::npos ? std::string() : item.substr(b, e - b + 1));
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (i + 1 < tokens.size() && db.Find(tokens[i]) == nullptr &&
        db.Find(tokens[i] + "," + tokens[i + 1]) != nullptr) {
      out.push_back(tokens[i] + "," + tokens[i + 1]);
      ++i;
    } else if (!tokens[i].empty()) {
      out.push_back(tokens[i]);
    }
  }
  return out;
}

}  // namespace

void AddEquilibriumCommand(CLI::App& app, std::function<int()>& run) {
  struct Args {
    std::string problem;
    std::string fuel;
    double phi = 0.0;
    double t_in_K = 0.0;
    double t_K = 0.0;
    double p_atm = 0.0;
    std::string species;
    bool json = false;
    bool in_process = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "equilibrium",
      "chemical equilibrium (Gordon & McBride) of a fuel with dry air, HP or TP problem");
  cmd->add_option("--problem", args->problem, "hp (adiabatic, fixed P) or tp (fixed T and P)")
      ->required()
      ->check(CLI::IsMember({"hp", "tp"}));
  cmd->add_option("--fuel", args->fuel, "fuel species of the thermo data: Jet-A(g), Jet-A(L), CH4")
      ->required();
  cmd->add_option("--phi", args->phi, "equivalence ratio (F/O)/(F/O)st by mass")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--t-in-K", args->t_in_K, "temperature of fuel and air entering, K")
      ->required()
      ->check(CLI::PositiveNumber);
  auto* t_opt = cmd->add_option("--t-K", args->t_K, "fixed temperature of a tp problem, K")
                    ->check(CLI::PositiveNumber);
  cmd->add_option("--p-atm", args->p_atm, "pressure, atm")->required()->check(CLI::PositiveNumber);
  cmd->add_option(
      "--species", args->species,
      "comma-separated product species, or \"all\" (default: the 18 of methodology §4.1)");
  cmd->add_flag("--json", args->json, "print T_K, X, converged, iterations as JSON on stdout");
  cmd->add_flag("--in-process", args->in_process,
                "solve in this process with the emissions core (no service, no DDS)");
  cmd->callback([&run, args, t_opt] {
    run = [args, t_opt]() -> int {
      using namespace hector::emissions;
      const bool tp = args->problem == "tp";
      if (tp && t_opt->count() == 0) {
        std::fprintf(stderr, "hector equilibrium: --problem tp needs --t-K\n");
        return kExitUsage;
      }
      if (!tp && t_opt->count() != 0) {
        std::fprintf(stderr, "hector equilibrium: --t-K applies to --problem tp only\n");
        return kExitUsage;
      }
      if (!args->in_process) {
        std::fprintf(stderr,
                     "hector equilibrium: the emissions service does not serve equilibrium yet; "
                     "run with --in-process\n");
        return kExitUsage;
      }
      const auto db = ThermoDatabase::Load(ShareDir() / "data" / "thermo" / "nasa9_cea_subset.inp");
      const auto species =
          args->species.empty() ? DefaultProducts18() : SplitSpecies(args->species, db);
      EquilibriumSolver solver(db, species);
      const auto fa = MakeFuelAir(db, args->fuel, args->phi, args->t_in_K, args->t_in_K);
      EquilibriumProblem p;
      p.kind = tp ? EquilibriumProblemKind::kTP : EquilibriumProblemKind::kHP;
      p.pressure_Pa = args->p_atm * kAtmosphere_Pa;
      p.temperature_K = tp ? args->t_K : 0.0;
      p.enthalpy_J_per_kg = fa.mixture.Enthalpy_J_per_kg();
      p.element_mol_per_kg = fa.mixture.ElementVector(solver);
      EquilibriumState st;
      const auto summary = solver.Solve(p, EquilibriumOptions{}, nullptr, &st);
      const auto x = st.MoleFractions();
      if (!summary.converged()) {
        std::fprintf(stderr, "hector equilibrium: %s\n", summary.BriefReport().c_str());
      }
      if (args->json) {
        nlohmann::json j;
        j["T_K"] = st.temperature_K;
        j["X"] = nlohmann::json::object();
        for (std::size_t k = 0; k < x.size(); ++k) j["X"][solver.species()[k]] = x[k];
        j["converged"] = summary.converged();
        j["iterations"] = summary.iterations;
        std::printf("%s\n", j.dump(2).c_str());
      } else {
        std::printf("%s equilibrium, %s/dry air, phi %.4f (FAR %.6f), reactants %.2f K, %.4g atm\n",
                    tp ? "TP" : "HP", args->fuel.c_str(), args->phi, fa.far, args->t_in_K,
                    args->p_atm);
        std::printf("%s\n", summary.BriefReport().c_str());
        std::printf("T_K %.4f\n", st.temperature_K);
        for (std::size_t k = 0; k < x.size(); ++k) {
          std::printf("  %-8s %.9e\n", solver.species()[k].c_str(), x[k]);
        }
      }
      return summary.converged() ? kExitOk : kExitInvalid;
    };
  });
}

}  // namespace hector::cli
