// `hector sweep` through spawned services against `--in-process` (architecture §4 isolation: the
// test domain, a private namespace, children stopped afterwards): a 4-point sweep of the PATM on a
// private set with two replicas of each service (trim, engine, emissions, orchestrator) gives every
// point's status and totals exactly as in-process — the orchestrator runs the same points on DDS
// ports, the emissions port included — and the emissions service served it.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "files.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

TEST(SweepService, PrivateServicesWithTwoReplicasEqualInProcess) {
  const auto dir = MakeTempDir();
  const std::string study = dir + "/four.textproto";
  std::ofstream(study) << "# proto-message: hector.doc.SweepStudy\n"
                          "header { kind: \"sweep-study\" name: \"four\" version: 1 }\n"
                          "mission: \"" +
                              SourcePath("data/missions/patm.textproto") +
                              "\"\n"
                              "axes { name: \"payload_kg\" values: [0, 80] }\n"
                              "axes { name: \"isa_dev_K\" values: [0, 15] }\n"
                              "concurrency: 4\n";
  auto in = RunCommand(
      {BinPath("hector"), "sweep", study, "--in-process", "--quiet", "--json", dir + "/in.json"},
      240s);
  ASSERT_EQ(in.exit_code, 0) << in.err << in.out;
  auto svc =
      RunCommand({BinPath("hector"), "sweep", study, "--services", "private", "--replicas", "2",
                  "--domain-id", std::to_string(TestDomain()), "--json", dir + "/svc.json"},
                 300s);
  ASSERT_EQ(svc.exit_code, 0) << svc.err << svc.out;
  const auto a = ReadJson(dir + "/in.json");
  const auto b = ReadJson(dir + "/svc.json");
  ASSERT_EQ(a["points"].size(), 4u);
  ASSERT_EQ(b["points"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const auto& p = a["points"][i];
    const auto& q = b["points"][i];
    EXPECT_EQ(p["status"], "converged");
    for (const char* k :
         {"index", "label", "values", "status", "reason", "iterations", "fuel_burn_kg",
          "takeoff_fuel_kg", "reserve_kg", "takeoff_mass_kg", "time_s", "range_km", "co2_kg",
          "h2o_kg", "nox_kg", "p_mean_hp", "wf_mean_kg_per_s"}) {
      EXPECT_EQ(p[k], q[k]) << k;  // doubles compared exactly (JSON keeps the round-trip digits)
    }
  }
  EXPECT_EQ(a["provenance"]["services"], "in-process");
  EXPECT_EQ(b["provenance"]["services"], "dds");
  std::set<std::string> emissions;
  for (const auto& r : b["provenance"]["service_records"]) {
    if (r["service"] == "emissions" && r["requests"].get<int>() > 0)
      emissions.insert(r["instance_id"]);
  }
  EXPECT_GE(emissions.size(), 1u) << b["provenance"].dump();
  EXPECT_GT(b["provenance"]["emissions_points"].get<int>(), 0);
}

}  // namespace
}  // namespace hector::test
