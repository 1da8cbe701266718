// `hector mission show`: JSON contract keys, totals, CSV output, errors located; no DDS.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace hector::test {
namespace {

TEST(CliMission, ShowJsonHasTheContractKeys) {
  auto r = RunCommand({BinPath("hector"), "mission", "show",
                       SourcePath("data/missions/patm.textproto"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"time_s", "range_km", "idle_fraction", "segments"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  ASSERT_FALSE(j["segments"].empty());
  for (const char* k : {"t_start_s", "t_end_s", "kind", "lat_deg", "lon_deg", "altitude_agl_m",
                        "airspeed_m_per_s", "climb_rate_m_per_s", "turn_rate_deg_per_s",
                        "payload_kg"}) {
    EXPECT_TRUE(j["segments"][0].contains(k)) << k;
  }
  // Paper totals (Goulos et al. 2015): 1725 s, 36.22 km, within 1 %.
  EXPECT_NEAR(j["time_s"].get<double>(), 1725.0, 17.25);
  EXPECT_NEAR(j["range_km"].get<double>(), 36.22, 0.3622);
  EXPECT_DOUBLE_EQ(j["segments"].back()["t_end_s"].get<double>(), j["time_s"].get<double>());
}

TEST(CliMission, CsvAndTable) {
  auto csv = MakeTempDir() + "/lem.csv";
  auto r = RunCommand({BinPath("hector"), "mission", "show",
                       SourcePath("data/missions/lem.textproto"), "--csv", csv});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("range_km"), std::string::npos);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("index,task_index,task,kind,t_start_s,t_end_s,lat_deg,lon_deg", 0), 0u);
  int rows = 0;
  for (std::string l; std::getline(in, l);) ++rows;
  EXPECT_GT(rows, 700);  // 3945 s at dt = 5 s
}

TEST(CliMission, InvalidMissionIsLocatedAndExitsOne) {
  auto bad = SourcePath("tests/data/bad_missions/missing_waypoint.textproto");
  auto r = RunCommand({BinPath("hector"), "mission", "show", bad});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(bad + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tasks[2].cruise.to"), std::string::npos) << r.err;
  auto v = RunCommand({BinPath("hector"), "validate", bad});
  EXPECT_EQ(v.exit_code, 1);
}

}  // namespace
}  // namespace hector::test
