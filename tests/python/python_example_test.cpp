// docs/examples/sweep_table.py against a private service set (issue 15 item 5; architecture §4
// isolation: this target's test domain, a namespace unique to the run, the services in their own
// process groups with the job store in the test's directory): the documented invocation, with the
// bus from HECTOR_DOMAIN_ID / HECTOR_NAMESPACE and the module from PYTHONPATH, prints one row per
// submitted mission (PATM, LEM) whose totals equal `hector run --in-process`, and exits 0.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "process.hpp"
#include "service_fleet.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return json::parse(s.str(), nullptr, false);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

TEST(PythonExample, SweepTableAgainstPrivateServicesEqualsInProcess) {
  const std::string dir = MakeTempDir();
  const std::vector<std::string> missions = {"patm", "lem"};
  std::map<std::string, json> in_process;  // by mission name
  for (const auto& m : missions) {
    const std::string out = dir + "/" + m + ".json";
    auto r = RunCommand({BinPath("hector"), "run", SourcePath("data/missions/" + m + ".textproto"), "--in-process",
                         "--quiet", "--json", out},
                        240s);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto j = ReadJson(out);
    ASSERT_FALSE(j.is_discarded()) << out;
    in_process[j["mission"].get<std::string>()] = j;
  }

  ServiceFleet fleet("pyex");
  ASSERT_TRUE(fleet.AllReadyWithin(30s)) << fleet.NodeList().dump();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = RunCommand({HECTOR_PYTHON, SourcePath("docs/examples/sweep_table.py"), "--json", dir + "/rows.json"}, 300s,
                      {{"PYTHONPATH", HECTOR_PYTHON_MODULE_DIR},
                       {"HECTOR_DOMAIN_ID", std::to_string(TestDomain())},
                       {"HECTOR_NAMESPACE", fleet.ns}});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << "stdout:\n" << r.out << "\nstderr:\n" << r.err;
  std::printf("sweep_table.py: %.1f s\n%s", seconds, r.out.c_str());

  // stdout: a header, one row per mission in submission order, the summary line.
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0].rfind("job", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("fuel_burn_kg"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find(" patm "), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find(" lem "), std::string::npos) << lines[2];
  EXPECT_EQ(lines[3].rfind("2 job(s), 2 row(s) in ", 0), 0u) << lines[3];
  // stderr: both submissions and the progress the script followed, to the end of each job.
  for (const auto& m : missions) {
    EXPECT_NE(r.err.find("submitted " + SourcePath("data/missions/" + m + ".textproto") + " as "), std::string::npos)
        << r.err;
  }
  std::size_t ends = 0;
  for (auto at = r.err.find(" succeeded: converged in "); at != std::string::npos;
       at = r.err.find(" succeeded: converged in ", at + 1)) {
    ++ends;
  }
  EXPECT_EQ(ends, 2u) << r.err;

  const auto rows = ReadJson(dir + "/rows.json");
  ASSERT_TRUE(rows.is_array()) << rows.dump();
  ASSERT_EQ(rows.size(), 2u) << rows.dump();
  for (const auto& row : rows) {
    const auto name = row["name"].get<std::string>();
    ASSERT_EQ(in_process.count(name), 1u) << name;
    const auto& in = in_process[name];
    EXPECT_EQ(row["status"], in["status"]) << name;
    EXPECT_EQ(row["iterations"], in["iterations"]) << name;
    for (const char* key : {"fuel_burn_kg", "takeoff_fuel_kg", "time_s", "range_km", "co2_kg"}) {
      const double x = in[key].get<double>();
      EXPECT_NEAR(row[key].get<double>(), x, 1e-9 * std::max(1.0, std::abs(x))) << name << " " << key;
    }
    ASSERT_FALSE(in["nox_kg"].empty()) << name;
    for (const auto& [set, kg] : in["nox_kg"].items()) {
      const std::string key = "nox_" + set + "_kg";
      ASSERT_TRUE(row.contains(key)) << name << " " << key;
      EXPECT_NEAR(row[key].get<double>(), kg.get<double>(), 1e-9 * std::abs(kg.get<double>())) << name << " " << key;
    }
  }
}

}  // namespace
}  // namespace hector::test
