// `hector equilibrium --problem hp|tp --fuel NAME --phi X --t-in-K T [--t-K T] --p-atm P
// [--species LIST] [--thermo FILE] [--json] [--in-process]`: chemical equilibrium of a fuel with
// the dry air of the reference composition (both entering at --t-in-K). Through the emissions
// service (hector/v1/equilibrium/request; the thermo data travel as a document of kind "thermo"
// that this process holds and the service fetches by hash) or, with --in-process, in this process
// without any DDS participant. Both paths build the same v1::EquilibriumRequest and run the same
// SolveEquilibriumBatch, so the numbers are identical.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "service_call.hpp"
#include "emissions_msgsPubSubTypes.h"
#include "equilibrium_wire.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/paths.hpp"
#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "hector/emissions/equilibrium.hpp"
#include "hector/emissions/nasa9.hpp"

namespace hector::cli {

namespace {

struct EquilibriumArgs {
  std::string problem;
  std::string fuel;
  double phi = 0.0;
  double t_in_K = 0.0;
  double t_K = 0.0;
  double p_atm = 0.0;
  std::string species;
  std::string thermo;
  bool json = false;
  bool in_process = false;
  double timeout_s = 30.0;
};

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

int Print(const EquilibriumArgs& args, const v1::EquilibriumReply& reply) {
  if (reply.points().empty()) {
    std::fprintf(stderr, "hector equilibrium: %s\n", reply.status().message().c_str());
    return kExitInvalid;
  }
  const auto& p = reply.points()[0];
  if (p.status().code() != v1::kOk) {
    std::fprintf(stderr, "hector equilibrium: %s\n", p.status().message().c_str());
    if (p.status().code() == v1::kBadRequest) return kExitInvalid;
  }
  if (args.json) {
    nlohmann::json j;
    j["T_K"] = p.T_K();
    j["X"] = nlohmann::json::object();
    for (std::size_t k = 0; k < p.X().size() && k < p.species().size(); ++k) {
      j["X"][p.species()[k]] = p.X()[k];
    }
    j["converged"] = p.converged();
    j["iterations"] = p.iterations();
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s equilibrium, %s/dry air, phi %.4f (FAR %.6f), reactants %.2f K, %.4g atm\n",
                args.problem == "tp" ? "TP" : "HP", args.fuel.c_str(), args.phi, p.far(),
                args.t_in_K, args.p_atm);
    const auto& s = p.summary();
    std::printf("%s after %u iterations (residual %.3g)%s%s\n",
                p.converged() ? "converged" : "NOT converged", p.iterations(), s.final_residual(),
                s.message().empty() ? "" : ": ", s.message().c_str());
    std::printf("T_K %.4f\n", p.T_K());
    for (std::size_t k = 0; k < p.X().size() && k < p.species().size(); ++k) {
      std::printf("  %-8s %.9e\n", p.species()[k].c_str(), p.X()[k]);
    }
  }
  return p.converged() ? kExitOk : kExitInvalid;
}

int Run(const EquilibriumArgs& args, const dds::CommonFlags& flags) {
  using namespace hector::emissions;
  const std::string thermo_path =
      args.thermo.empty() ? (ShareDir() / "data" / "thermo" / "nasa9_cea_subset.inp").string()
                          : args.thermo;
  std::ifstream in(thermo_path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "hector equilibrium: cannot read thermo data %s\n", thermo_path.c_str());
    return kExitUsage;
  }
  std::stringstream text;
  text << in.rdbuf();
  std::optional<ThermoDatabase> db;
  try {
    db.emplace(ThermoDatabase::Parse(text.str(), thermo_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hector equilibrium: %s\n", e.what());
    return kExitInvalid;
  }
  v1::EquilibriumRequest request;
  v1::EquilibriumPointRequest point;
  point.problem(args.problem == "tp" ? v1::kProblemTP : v1::kProblemHP);
  point.fuel(args.fuel);
  point.phi(args.phi);
  point.t_in_K(args.t_in_K);
  point.t_K(args.problem == "tp" ? args.t_K : 0.0);
  point.p_atm(args.p_atm);
  if (!args.species.empty()) {
    const auto species = SplitSpecies(args.species, *db);
    if (species.size() > v1::kMaxSpecies) {
      std::fprintf(stderr, "hector equilibrium: --species names %zu species (at most %u)\n",
                   species.size(), static_cast<unsigned>(v1::kMaxSpecies));
      return kExitUsage;
    }
    try {
      EquilibriumSolver check(*db, species);  // unknown, condensed or repeated names: usage
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hector equilibrium: --species: %s\n", e.what());
      return kExitUsage;
    }
    point.species().assign(species.begin(), species.end());
  }
  request.points().push_back(point);
  if (args.in_process) {
    v1::EquilibriumReply reply;
    reply.status(dds::ToWire(SolveEquilibriumBatch(*db, request, reply)));
    return Print(args, reply);
  }
  // Through the service: this process holds the thermo text; the service fetches it by hash.
  const ServiceCall call{"hector equilibrium",           "emissions",
                         "hector-emissions",             dds::topics::kEquilibriumRequest,
                         dds::topics::kEquilibriumReply, args.timeout_s};
  return CallService<v1::EquilibriumRequest, v1::EquilibriumRequestPubSubType,
                     v1::EquilibriumReply, v1::EquilibriumReplyPubSubType>(
      flags, call, std::move(request),
      [&](dds::ModelHolder& holder, v1::EquilibriumRequest& r) {
        r.thermo(holder.Add("thermo", std::filesystem::path(thermo_path).filename().string(),
                            text.str()));
      },
      [&](const v1::EquilibriumReply& reply) { return Print(args, reply); });
}

}  // namespace

void AddEquilibriumCommand(CLI::App& app, const dds::CommonFlags& flags,
                           std::function<int()>& run) {
  auto args = std::make_shared<EquilibriumArgs>();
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
      ->check(FiniteNumber());
  cmd->add_option("--t-in-K", args->t_in_K, "temperature of fuel and air entering, K")
      ->required()
      ->check(FiniteNumber());
  auto* t_opt = cmd->add_option("--t-K", args->t_K, "fixed temperature of a tp problem, K")
                    ->check(FiniteNumber());
  cmd->add_option("--p-atm", args->p_atm, "pressure, atm")->required()->check(FiniteNumber());
  cmd->add_option(
      "--species", args->species,
      "comma-separated product species, or \"all\" (default: the 18 of methodology §4.1)");
  cmd->add_option("--thermo", args->thermo,
                  "NASA-9 thermo.inp data (default: the shipped CEA subset, data/thermo)");
  cmd->add_option("--timeout", args->timeout_s, "reply timeout through the service, s")
      ->capture_default_str()->check(FiniteNumber());
  cmd->add_flag("--json", args->json, "print T_K, X, converged, iterations as JSON on stdout");
  cmd->add_flag("--in-process", args->in_process,
                "solve in this process with the emissions core (no service, no DDS)");
  cmd->callback([&run, &flags, args, t_opt] {
    run = [&flags, args, t_opt]() -> int {
      const bool tp = args->problem == "tp";
      if (tp && t_opt->count() == 0) {
        std::fprintf(stderr, "hector equilibrium: --problem tp needs --t-K\n");
        return kExitUsage;
      }
      if (!tp && t_opt->count() != 0) {
        std::fprintf(stderr, "hector equilibrium: --t-K applies to --problem tp only\n");
        return kExitUsage;
      }
      return Run(*args, flags);
    };
  });
}

}  // namespace hector::cli
