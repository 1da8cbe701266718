// `hector emissions`: the JSON contract (exactly ei_nox_g_per_kg, ei_co2_g_per_kg, ei_h2o_g_per_kg,
// exit_T_K, zones [name, T_K, phi, residence_time_s], converged; ei_co_g_per_kg absent because CO
// is not resolved), the in-process run with a calibration, usage and document errors, and
// `hector emissions calibrate` writing a calibration that reproduces its target.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace hector::test {
namespace {

const std::vector<std::string> kInlet = {
    "--p3-Pa",       "704892.673376259",   "--t3-K",          "578.4004826855877",
    "--w3-kg-per-s", "1.3367809429919555", "--fuel-kg-per-s", "0.034199034027126894"};

std::vector<std::string> Cmd(std::vector<std::string> head, const std::vector<std::string>& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

TEST(CliEmissions, JsonContractWithCalibration) {
  auto r =
      RunCommand(Cmd({BinPath("hector"), "emissions", "--combustor",
                      SourcePath("data/combustors/allison-250-c20b.textproto"), "--calibration",
                      SourcePath("data/combustors/"
                                 "allison-250-c20b.foca-approx.calibration.textproto"),
                      "--json", "--in-process"},
                     kInlet));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  // nlohmann::json orders keys alphabetically: the same set, nothing more.
  EXPECT_EQ(keys, (std::vector<std::string>{"converged", "ei_co2_g_per_kg", "ei_h2o_g_per_kg",
                                            "ei_nox_g_per_kg", "exit_T_K", "zones"}));
  // The calibration point itself: the target of foca-approx.
  EXPECT_NEAR(j["ei_nox_g_per_kg"].get<double>(), 6.49, 1e-5);
  EXPECT_NEAR(j["ei_co2_g_per_kg"].get<double>(), 3156.0, 1.0);
  EXPECT_NEAR(j["ei_h2o_g_per_kg"].get<double>(), 1238.0, 1.0);
  ASSERT_EQ(j["zones"].size(), 4u);
  for (const auto& z : j["zones"]) {
    EXPECT_EQ(z.size(), 4u);
    EXPECT_GT(z["T_K"].get<double>(), 1000.0);
    EXPECT_GT(z["residence_time_s"].get<double>(), 0.0);
  }
  EXPECT_DOUBLE_EQ(j["zones"][0]["phi"].get<double>(), 0.9);
  EXPECT_TRUE(j["converged"].get<bool>());
}

TEST(CliEmissions, UsageAndDocumentErrors) {
  auto missing =
      RunCommand({BinPath("hector"), "emissions", "--combustor",
                  SourcePath("data/combustors/allison-250-c20b.textproto"), "--in-process"});
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  auto bad = RunCommand(Cmd(
      {BinPath("hector"), "emissions", "--combustor", "/nonexistent/c.textproto", "--in-process"},
      kInlet));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("/nonexistent/c.textproto"), std::string::npos) << bad.err;
  // A fuel flow whose flame-front air exceeds the liner air: a message, exit 1.
  auto rich = RunCommand({BinPath("hector"), "emissions", "--combustor",
                          SourcePath("data/combustors/allison-250-c20b.textproto"), "--p3-Pa",
                          "700000", "--t3-K", "578", "--w3-kg-per-s", "1.3", "--fuel-kg-per-s",
                          "0.08", "--json", "--in-process"});
  EXPECT_EQ(rich.exit_code, 1);
  EXPECT_NE(rich.err.find("exceeds the liner air"), std::string::npos) << rich.err;
}

TEST(CliEmissions, CalibrateWritesADocumentThatReproducesTheTarget) {
  const auto dir = MakeTempDir();
  const std::string out = dir + "/test.calibration.textproto";
  auto c = RunCommand(
      Cmd({BinPath("hector"), "emissions", "calibrate", "--combustor",
           SourcePath("data/combustors/allison-250-c20b.textproto"), "--data-set", "test-set",
           "--target-ei", "5.0", "--target-source", "unit test", "--out", out},
          kInlet));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ASSERT_TRUE(std::filesystem::exists(out));
  // The calibration names its combustor relative to itself.
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("data_set: \"test-set\""), std::string::npos) << text;
  auto r = RunCommand(Cmd({BinPath("hector"), "emissions", "--combustor",
                           SourcePath("data/combustors/allison-250-c20b.textproto"),
                           "--calibration", out, "--json", "--in-process"},
                          kInlet));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["ei_nox_g_per_kg"].get<double>(), 5.0, 5e-6);
}

}  // namespace
}  // namespace hector::test
