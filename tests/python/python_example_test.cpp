// docs/examples/sweep_table.py against a private service set (issue 15 item 5; architecture §4
// isolation: this target's test domain, a namespace unique to the run, the services in their own
// process groups with the job store in the test's directory): the documented invocation, with the
// bus from HECTOR_DOMAIN_ID / HECTOR_NAMESPACE and the module from PYTHONPATH, submits the PATM
// sweep (data/studies/patm-sweep.textproto, 12 points), follows its 12 point events, prints one
// row per point whose totals equal `hector sweep --in-process`, and exits 0.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "files.hpp"
#include "process.hpp"
#include "service_fleet.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

TEST(PythonExample, SweepTableAgainstPrivateServicesEqualsInProcess) {
  const std::string dir = MakeTempDir();
  const std::string sweep = SourcePath("data/studies/patm-sweep.textproto");
  auto in_run = RunCommand(
      {BinPath("hector"), "sweep", sweep, "--in-process", "--quiet", "--json", dir + "/in.json"},
      300s);
  ASSERT_EQ(in_run.exit_code, 0) << in_run.err;
  const auto in = ReadJson(dir + "/in.json");
  ASSERT_FALSE(in.is_discarded());
  ASSERT_EQ(in["points"].size(), 12u) << in.dump().substr(0, 2000);
  std::map<std::string, json> in_points;  // by label
  for (const auto& p : in["points"]) in_points[p["label"].get<std::string>()] = p;
  ASSERT_EQ(in_points.size(), 12u);

  ServiceFleet fleet("pyex");
  ASSERT_TRUE(fleet.AllReadyWithin(30s)) << fleet.NodeList().dump();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = RunCommand(
      {HECTOR_PYTHON, SourcePath("docs/examples/sweep_table.py"), "--json", dir + "/rows.json"},
      300s,
      {{"PYTHONPATH", HECTOR_PYTHON_MODULE_DIR},
       {"HECTOR_DOMAIN_ID", std::to_string(TestDomain())},
       {"HECTOR_NAMESPACE", fleet.ns}});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << "stdout:\n" << r.out << "\nstderr:\n" << r.err;
  std::printf("sweep_table.py: %.1f s\n%s", seconds, r.out.c_str());

  // stdout: a header, one row per point, the summary line.
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 14u) << r.out;
  EXPECT_EQ(lines[0].rfind("job", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("fuel_burn_kg"), std::string::npos) << lines[0];
  for (std::size_t i = 1; i <= 12; ++i)
    EXPECT_NE(lines[i].find(" converged "), std::string::npos) << lines[i];
  EXPECT_EQ(lines[13].rfind("1 job(s), 12 row(s) in ", 0), 0u) << lines[13];

  // stderr: the submission, one event per finished point (each index once), the terminal state.
  EXPECT_NE(r.err.find("submitted " + sweep + " as "), std::string::npos) << r.err;
  std::set<std::string> point_indices;
  int point_lines = 0;
  for (const auto& line : Lines(r.err)) {
    const auto at = line.find(" point ");
    if (at == std::string::npos) continue;
    ++point_lines;
    point_indices.insert(line.substr(at + 7, line.find(' ', at + 7) - (at + 7)));
  }
  EXPECT_EQ(point_lines, 12) << r.err;
  EXPECT_EQ(point_indices.size(), 12u) << r.err;
  EXPECT_NE(r.err.find(" succeeded: "), std::string::npos) << r.err;

  const auto rows = ReadJson(dir + "/rows.json");
  ASSERT_TRUE(rows.is_array()) << rows.dump();
  ASSERT_EQ(rows.size(), 12u) << rows.dump();
  for (const auto& row : rows) {
    const auto name = row["name"].get<std::string>();
    ASSERT_EQ(in_points.count(name), 1u) << name;
    const auto& p = in_points[name];
    EXPECT_EQ(row["status"], p["status"]) << name;
    EXPECT_EQ(row["iterations"], p["iterations"]) << name;
    for (const char* key : {"fuel_burn_kg", "takeoff_fuel_kg", "time_s", "range_km", "co2_kg"}) {
      const double x = p[key].get<double>();
      EXPECT_NEAR(row[key].get<double>(), x, 1e-9 * std::max(1.0, std::abs(x)))
          << name << " " << key;
    }
    ASSERT_FALSE(p["nox_kg"].empty()) << name;
    for (const auto& [set, kg] : p["nox_kg"].items()) {
      const std::string key = "nox_" + set + "_kg";
      ASSERT_TRUE(row.contains(key)) << name << " " << key;
      EXPECT_NEAR(row[key].get<double>(), kg.get<double>(), 1e-9 * std::abs(kg.get<double>()))
          << name << " " << key;
    }
  }
}

}  // namespace
}  // namespace hector::test
