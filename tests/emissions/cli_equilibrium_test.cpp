// `hector equilibrium --in-process`: the JSON contract (T_K, X, converged, iterations), the run
// against a NASA CEA reference state, species lists and bad inputs. The path through the
// emissions service is tested in emissions_service_test (integration, DDS).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace hector::test {
namespace {

TEST(CliEquilibrium, JsonContractAndCeaState) {
  // TPR_JetAg_phi0.5_P7_T2000 of tests/validation/cea_equilibrium/cea_equilibrium_reference.csv.
  auto r =
      RunCommand({BinPath("hector"), "equilibrium", "--problem", "tp", "--fuel", "Jet-A(g)",
                  "--phi", "0.5", "--t-in-K", "300", "--t-K", "2000", "--p-atm", "7", "--species",
                  "N2,O2,Ar,CO2,H2O,CO,H2,OH,H,O,NO,NO2,N2O,N", "--json", "--in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 4u) << r.out;
  EXPECT_DOUBLE_EQ(j["T_K"].get<double>(), 2000.0);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_GT(j["iterations"].get<int>(), 0);
  ASSERT_EQ(j["X"].size(), 14u);
  EXPECT_NEAR(j["X"]["NO"].get<double>(), 5.12548748e-03, 5.12548748e-06);
  EXPECT_NEAR(j["X"]["N2"].get<double>(), 7.52391101e-01, 7.52391101e-05);
}

TEST(CliEquilibrium, DefaultSpeciesHpTable) {
  auto r = RunCommand({BinPath("hector"), "equilibrium", "--problem", "hp", "--fuel", "Jet-A(L)",
                       "--phi", "0.9", "--t-in-K", "500", "--p-atm", "7", "--in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("HNO"), std::string::npos) << r.out;  // the 18-species default
}

TEST(CliEquilibrium, SpeciesAllAndNamesWithCommas) {
  auto r = RunCommand({BinPath("hector"), "equilibrium", "--problem", "hp", "--fuel", "CH4",
                       "--phi", "1", "--t-in-K", "300", "--p-atm", "1", "--species", "all",
                       "--json", "--in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["X"].size(), 34u);
  r = RunCommand({BinPath("hector"), "equilibrium", "--problem", "hp", "--fuel", "CH4", "--phi",
                  "1", "--t-in-K", "300", "--p-atm", "1", "--species",
                  "N2,O2,Ar,CO2,H2O,CO,H2,OH,H,O,HCHO,formaldehy", "--json", "--in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["X"].contains("HCHO,formaldehy")) << r.out;
}

TEST(CliEquilibrium, BadInputs) {
  auto r = RunCommand({BinPath("hector"), "equilibrium", "--problem", "tp", "--fuel", "Jet-A(L)",
                       "--phi", "0.9", "--t-in-K", "300", "--p-atm", "7", "--in-process"});
  EXPECT_EQ(r.exit_code, 2) << "tp without --t-K";
  r = RunCommand({BinPath("hector"), "equilibrium", "--problem", "hp", "--fuel", "Jet-A(L)",
                  "--phi", "0.9", "--t-in-K", "700", "--p-atm", "7", "--in-process"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("220, 550"), std::string::npos) << r.err;
  r = RunCommand({BinPath("hector"), "equilibrium", "--problem", "hp", "--fuel", "Jet-A(g)",
                  "--phi", "0.9", "--t-in-K", "300", "--p-atm", "7", "--species", "N2,Xe",
                  "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("Xe"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hector::test
