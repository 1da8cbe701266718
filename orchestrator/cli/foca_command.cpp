// `hector foca --shp S [--max-shp M] [--json]`: the FOCA closed forms (methodology §5) for one
// engine at shaft power S (hp). No service, no DDS participant.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hector/common/foca.hpp"

namespace hector::cli {

void AddFocaCommand(CLI::App& app, std::function<int()>& run) {
  struct Args {
    double shp = 0.0;
    double max_shp = 0.0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("foca", "FOCA simplified fuel flow and emission indices of one "
                                         "engine (Rindlisbacher & Chabbey 2015)");
  cmd->add_option("--shp", args->shp, "shaft power of one engine, hp")
      ->required()
      ->check(CLI::Range(0.1, 10000.0));
  cmd->add_option("--max-shp", args->max_shp,
                  "maximum shaft power of the engine, hp: selects the fuel-flow polynomial "
                  "(default: --shp)")
      ->check(CLI::Range(0.1, 10000.0));
  cmd->add_flag("--json", args->json, "JSON on stdout");
  cmd->callback([&run, args] {
    run = [args] {
      const double s = args->shp;
      const double max = args->max_shp > 0.0 ? args->max_shp : s;
      if (s > max) {
        std::fprintf(stderr, "hector foca: --shp %g violates: shp <= max-shp (%g)\n", s, max);
        return kExitUsage;
      }
      nlohmann::ordered_json j = {{"shp", s},
                                  {"max_shp", max},
                                  {"fuel_flow_kg_per_s", foca::FuelFlow_kg_per_s(s, max)},
                                  {"ei_nox_g_per_kg", foca::EiNox_g_per_kg(s)},
                                  {"ei_hc_g_per_kg", foca::EiHc_g_per_kg(s)},
                                  {"ei_co_g_per_kg", foca::EiCo_g_per_kg(s)},
                                  {"ei_nvpm_mass_g_per_kg", foca::EiNvpmMass_g_per_kg(s)},
                                  {"ei_co2_g_per_kg", foca::kEiCo2_g_per_kg}};
      if (args->json) {
        std::cout << j.dump(2) << std::endl;
      } else {
        for (const auto& [k, v] : j.items()) std::printf("%-24s %.6g\n", k.c_str(), v.get<double>());
      }
      return kExitOk;
    };
  });
}

}  // namespace hector::cli
