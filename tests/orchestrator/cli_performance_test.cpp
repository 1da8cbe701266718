// `hector performance --in-process` on the Bo 105 (issue 14, first part): the JSON names of the
// issue, one number each; Vbr > Vbe and both rise with mass at sea level; the specific range at
// Vbr falls with mass; the refined optima are at least as good as every feasible grid point;
// usage errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace hector::test {
namespace {

TEST(CliPerformance, CurvesWithRefinedVbeAndVbr) {
  const auto dir = MakeTempDir();
  const std::string json = dir + "/perf.json";
  auto r = RunCommand({BinPath("hector"), "performance", "--aircraft",
                       SourcePath("data/aircraft/bo105.textproto"), "--gross-kg", "1800,2300",
                       "--altitude-m", "0", "--speed-kt", "20:10:130", "--json", json,
                       "--in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["curves"].size(), 2u);
  double prev_vbe = 0, prev_vbr = 0, prev_sr = 1e9;
  for (const auto& c : j["curves"]) {
    for (const char* k : {"gross_kg", "altitude_m", "isa_dev_K", "vbe_kt", "min_fuel_flow_kg_per_h",
                          "vbr_kt", "max_specific_range_km_per_kg", "hover_fuel_flow_kg_per_h"}) {
      ASSERT_TRUE(c.contains(k) && c[k].is_number()) << k;
    }
    ASSERT_EQ(c["points"].size(), 12u);
    for (const auto& p : c["points"]) {
      for (const char* k : {"airspeed_kt", "total_power_kW", "engine_power_hp", "fuel_flow_kg_per_h",
                            "specific_range_km_per_kg", "flags"}) {
        ASSERT_TRUE(p[k].is_number()) << k;
      }
      ASSERT_TRUE(p["feasible"].is_boolean());
      if (!p["feasible"].get<bool>()) continue;
      // The refined optima beat every feasible grid point.
      EXPECT_LE(c["min_fuel_flow_kg_per_h"].get<double>(), p["fuel_flow_kg_per_h"].get<double>() + 1e-9);
      EXPECT_GE(c["max_specific_range_km_per_kg"].get<double>(),
                p["specific_range_km_per_kg"].get<double>() - 1e-12);
    }
    const double vbe = c["vbe_kt"], vbr = c["vbr_kt"], sr = c["max_specific_range_km_per_kg"];
    EXPECT_GT(vbr, vbe);
    EXPECT_GT(vbe, prev_vbe);
    EXPECT_GT(vbr, prev_vbr);
    EXPECT_LT(sr, prev_sr);
    prev_vbe = vbe, prev_vbr = vbr, prev_sr = sr;
  }
}

TEST(CliPerformance, UsageErrors) {
  auto r = RunCommand({BinPath("hector"), "performance", "--aircraft",
                       SourcePath("data/aircraft/bo105.textproto"), "--speed-kt", "10:0:100",
                       "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("STEP > 0"), std::string::npos) << r.err;
  r = RunCommand({BinPath("hector"), "performance", "--in-process"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--aircraft FILE or --study FILE is required"), std::string::npos) << r.err;
  r = RunCommand({BinPath("hector"), "performance", "--aircraft",
                  SourcePath("data/aircraft/bo105.textproto"), "--services", "sometimes"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

}  // namespace
}  // namespace hector::test
