// hector-emissions over loopback DDS: the service fetches the resolved combustor model by hash and
// returns exactly the numbers of `hector emissions --in-process`; bad points, unknown models and
// requests without a model are answered with a status and the service keeps serving; a warm start
// from a reply converges again. The same service answers hector/v1/equilibrium/request: `hector
// equilibrium` through it prints exactly what --in-process prints, and bad points, wrong or unknown
// thermo references are answered with a status.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "emissions_msgsPubSubTypes.h"
#include "hector/dds/model_store.hpp"
#include "hector/dds/request_client.hpp"
#include "hector/emissions/combustor_loader.hpp"
#include "hector/common/sha256.hpp"
#include "process.hpp"
#include "service_client.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

const char* kCombustor = "data/combustors/allison-250-c20b.textproto";
const char* kCalibration = "data/combustors/allison-250-c20b.foca-approx.calibration.textproto";

TEST(EmissionsService, ServiceEqualsInProcessBitForBit) {
  auto ns = UniqueNamespace("emissions");
  auto service = SpawnService("hector-emissions", ns);
  std::vector<std::string> cli = {BinPath("hector"),
                                  "emissions",
                                  "--combustor",
                                  SourcePath(kCombustor),
                                  "--calibration",
                                  SourcePath(kCalibration),
                                  "--p3-Pa",
                                  "719407.5",
                                  "--t3-K",
                                  "558.5",
                                  "--w3-kg-per-s",
                                  "1.3728",
                                  "--fuel-kg-per-s",
                                  "0.0342",
                                  "--json",
                                  "--domain-id",
                                  std::to_string(TestDomain()),
                                  "--namespace",
                                  ns};
  auto via_service = RunCommand(cli, 60s);
  ASSERT_EQ(via_service.exit_code, 0) << via_service.err;
  cli.push_back("--in-process");
  auto in_process = RunCommand(cli, 60s);
  ASSERT_EQ(in_process.exit_code, 0) << in_process.err;
  EXPECT_EQ(via_service.out, in_process.out);  // the same request, the same core, bit for bit
  auto j = nlohmann::json::parse(via_service.out);
  EXPECT_EQ(j["converged"], true);
  EXPECT_GT(j["ei_nox_g_per_kg"].get<double>(), 0.0);
  EXPECT_FALSE(j.contains("ei_co_g_per_kg"));  // CO is not resolved
  ASSERT_EQ(j["zones"].size(), 4u);
  EXPECT_EQ(j["zones"][0]["name"], "flame_front");
  EXPECT_EQ(j["zones"][3]["name"], "dilution");
  EXPECT_DOUBLE_EQ(j["exit_T_K"].get<double>(), j["zones"][3]["T_K"].get<double>());
  service.Signal(SIGTERM);
  auto code = service.WaitFor(5s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

TEST(EmissionsService, BadPointsAndUnknownModelsAreAnsweredWithAStatus) {
  auto ns = UniqueNamespace("emissionsbad");
  auto service = SpawnService("hector-emissions", ns);
  ServiceClient<v1::EmissionsRequest, v1::EmissionsRequestPubSubType,
                v1::EmissionsReply, v1::EmissionsReplyPubSubType>
      sc(ns, "emissions", dds::topics::kEmissionsRequest, dds::topics::kEmissionsReply);
  auto& holder = sc.holder;
  auto& client = sc.client;
  auto loaded = emissions::LoadCombustor(SourcePath(kCombustor), SourcePath(kCalibration));
  ASSERT_TRUE(loaded.ok());
  auto ref = holder.Add("combustor", "allison-250-c20b", loaded.resolved_text);
  EXPECT_EQ(ref.sha256(), loaded.sha256);
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));

  v1::EmissionsRequest req;
  req.combustor(ref);
  v1::EmissionsPointRequest good;
  good.p3_Pa(719407.5);
  good.t3_K(558.5);
  good.w3_kg_per_s(1.3728);
  good.fuel_flow_kg_per_s(0.0342);
  v1::EmissionsPointRequest bad = good;
  bad.w3_kg_per_s(-1.0);
  v1::EmissionsPointRequest rich = good;
  rich.fuel_flow_kg_per_s(0.07);
  req.points() = {good, bad, rich};
  auto r = client.Submit(req).get();
  ASSERT_TRUE(r.reply.has_value()) << r.status.message;
  ASSERT_EQ(r.reply->points().size(), 3u);
  EXPECT_EQ(r.reply->points()[0].status().code(), v1::kOk);
  EXPECT_TRUE(r.reply->points()[0].converged());
  EXPECT_EQ(r.reply->points()[1].status().code(), v1::kBadRequest);
  EXPECT_NE(r.reply->points()[1].status().message().find("points[1].w3_kg_per_s: value -1 violates: 0 < w3_kg_per_s"), std::string::npos);
  EXPECT_EQ(r.reply->points()[2].status().code(), v1::kInfeasible);
  EXPECT_EQ(r.status.code, StatusCode::kBadRequest) << r.status.message;

  auto unknown = req;
  unknown.combustor().sha256(std::string(64, 'a'));
  auto u = client.Submit(unknown).get();
  EXPECT_EQ(u.status.code, StatusCode::kUnknownModel) << u.status.message;

  auto none = req;
  none.combustor(v1::ModelRef());
  auto n = client.Submit(none).get();
  EXPECT_EQ(n.status.code, StatusCode::kBadRequest) << n.status.message;

  // Still serving, and a warm start from the previous answer converges in fewer iterations.
  auto warm = req;
  warm.points() = {good};
  warm.points()[0].warm_start(r.reply->points()[0].warm_start());
  auto w = client.Submit(warm).get();
  ASSERT_EQ(w.status.code, StatusCode::kOk) << w.status.message;
  EXPECT_LT(w.reply->points()[0].iterations(), r.reply->points()[0].iterations());
  EXPECT_NEAR(w.reply->points()[0].ei_nox_g_per_kg() / r.reply->points()[0].ei_nox_g_per_kg(), 1.0,
              1e-5);
  EXPECT_TRUE(service.running());
}


std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> EquilibriumCli(const std::string& ns, std::vector<std::string> args) {
  std::vector<std::string> cli = {BinPath("hector"), "equilibrium"};
  cli.insert(cli.end(), args.begin(), args.end());
  for (const std::string& a : {std::string("--domain-id"), std::to_string(TestDomain()),
                               std::string("--namespace"), ns}) {
    cli.push_back(a);
  }
  return cli;
}

TEST(EquilibriumService, CliThroughTheServiceEqualsInProcessBitForBit) {
  auto ns = UniqueNamespace("equilibrium");
  auto service = SpawnService("hector-emissions", ns);
  const std::vector<std::vector<std::string>> cases = {
      {"--problem", "hp", "--fuel", "Jet-A(L)", "--phi", "0.9", "--t-in-K", "500", "--p-atm", "7",
       "--json"},
      {"--problem", "tp", "--fuel", "Jet-A(g)", "--phi", "1.0", "--t-in-K", "300", "--t-K", "2000",
       "--p-atm", "1", "--species", "N2,O2,Ar,CO2,H2O,CO,H2,OH,H,O,NO,NO2,N2O,N"},
  };
  for (const auto& c : cases) {
    auto cli = EquilibriumCli(ns, c);
    auto via_service = RunCommand(cli, 60s);
    ASSERT_EQ(via_service.exit_code, 0) << via_service.err;
    cli.push_back("--in-process");
    auto in_process = RunCommand(cli, 60s);
    ASSERT_EQ(in_process.exit_code, 0) << in_process.err;
    EXPECT_EQ(via_service.out, in_process.out);
  }
  auto j = nlohmann::json::parse(RunCommand(EquilibriumCli(ns, cases[0]), 60s).out);
  EXPECT_EQ(j.size(), 4u);  // T_K, X, converged, iterations
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["X"].size(), 18u);
  EXPECT_GT(j["T_K"].get<double>(), 2000.0);
  service.Signal(SIGTERM);
  auto code = service.WaitFor(5s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

TEST(EquilibriumService, WithoutAServiceTheCliTimesOutNamingTheNamespace) {
  auto ns = UniqueNamespace("equilibriumnone");
  auto r = RunCommand(EquilibriumCli(ns, {"--problem", "hp", "--fuel", "Jet-A(L)", "--phi", "0.9",
                                          "--t-in-K", "500", "--p-atm", "7"}),
                      60s);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("no emissions service ready in namespace '" + ns + "'"), std::string::npos)
      << r.err;
}

TEST(EquilibriumService, BadPointsAndThermoReferencesAreAnsweredWithAStatus) {
  auto ns = UniqueNamespace("equilibriumbad");
  auto service = SpawnService("hector-emissions", ns);
  ServiceClient<v1::EquilibriumRequest, v1::EquilibriumRequestPubSubType,
                v1::EquilibriumReply, v1::EquilibriumReplyPubSubType>
      sc(ns, "emissions", dds::topics::kEquilibriumRequest, dds::topics::kEquilibriumReply);
  auto& holder = sc.holder;
  auto& client = sc.client;
  const std::string text = ReadFile(SourcePath("data/thermo/nasa9_cea_subset.inp"));
  auto ref = holder.Add("thermo", "nasa9_cea_subset.inp", text);
  EXPECT_EQ(ref.sha256(), Sha256Hex(text));
  ASSERT_TRUE(client.WaitForReplicas(1, 10s));

  v1::EquilibriumRequest req;
  req.thermo(ref);
  v1::EquilibriumPointRequest good;
  good.problem(v1::kProblemHP);
  good.fuel("Jet-A(L)");
  good.phi(0.6);
  good.t_in_K(500.0);
  good.p_atm(7.0);
  auto bad_phi = good;
  bad_phi.phi(-1.0);
  auto bad_fuel = good;
  bad_fuel.fuel("Unobtainium");
  auto tp_without_t = good;
  tp_without_t.problem(v1::kProblemTP);
  auto bad_species = good;
  bad_species.species({"N2", "Xe"});
  req.points() = {good, bad_phi, bad_fuel, tp_without_t, bad_species};
  auto r = client.Submit(req).get();
  ASSERT_TRUE(r.reply.has_value()) << r.status.message;
  ASSERT_EQ(r.reply->points().size(), 5u);
  const auto& ok = r.reply->points()[0];
  EXPECT_EQ(ok.status().code(), v1::kOk) << ok.status().message();
  EXPECT_TRUE(ok.converged());
  EXPECT_EQ(ok.species().size(), 18u);
  EXPECT_EQ(ok.X().size(), 18u);
  for (std::size_t i = 1; i < 5; ++i) {
    EXPECT_EQ(r.reply->points()[i].status().code(), v1::kBadRequest)
        << i << ": " << r.reply->points()[i].status().message();
    EXPECT_FALSE(r.reply->points()[i].converged());
  }
  EXPECT_NE(r.reply->points()[1].status().message().find("phi"), std::string::npos);
  EXPECT_NE(r.reply->points()[2].status().message().find("Unobtainium"), std::string::npos);
  EXPECT_NE(r.reply->points()[3].status().message().find("t_K"), std::string::npos);
  EXPECT_NE(r.reply->points()[4].status().message().find("Xe"), std::string::npos);
  EXPECT_EQ(r.status.code, StatusCode::kBadRequest) << r.status.message;
  EXPECT_NE(r.status.message.find("4 of 5"), std::string::npos) << r.status.message;

  auto unknown = req;
  unknown.thermo().sha256(std::string(64, 'a'));
  EXPECT_EQ(client.Submit(unknown).get().status.code, StatusCode::kUnknownModel);
  auto wrong_kind = req;
  wrong_kind.thermo().kind("combustor");
  EXPECT_EQ(client.Submit(wrong_kind).get().status.code, StatusCode::kBadRequest);
  auto none = req;
  none.thermo(v1::ModelRef());
  EXPECT_EQ(client.Submit(none).get().status.code, StatusCode::kBadRequest);

  // Still serving; a warm start from the answer at a nearby state converges in fewer iterations
  // to the state the cold start reaches.
  auto near_cold = req;
  near_cold.points() = {good};
  near_cold.points()[0].phi(0.62);
  auto c = client.Submit(near_cold).get();
  ASSERT_EQ(c.status.code, StatusCode::kOk) << c.status.message;
  auto near_warm = near_cold;
  near_warm.points()[0].warm_start(ok.warm_start());
  auto w = client.Submit(near_warm).get();
  ASSERT_EQ(w.status.code, StatusCode::kOk) << w.status.message;
  EXPECT_LT(w.reply->points()[0].iterations(), c.reply->points()[0].iterations());
  // Both stop at the CEA convergence test (|Dln T| < 1e-4 in the last step): microkelvin apart.
  EXPECT_NEAR(w.reply->points()[0].T_K(), c.reply->points()[0].T_K(), 1e-3);
  EXPECT_TRUE(service.running());
}

}  // namespace
}  // namespace hector::test
