// Validation of the payload-range study on the real models (issue 14 item 3; methodology §7),
// through the command as a user runs it (`hector payload-range --in-process`):
//  - the flight-manual mass model (the build-up) shows the fuel-capacity corner at payload
//    MTOW - OW - usable fuel, the paper's mass model (OW 2200 kg) does not: every one of its
//    points is MTOW-limited;
//  - below the corner, trading payload for nothing (the tank is full) gains less range per kg
//    than above it, where each kg of payload becomes a kg of fuel;
//  - one point's mission, as the study wrote it, re-run as an ordinary mission (`hector run
//    FILE --in-process`) gives the same range and fuel to 0.1 %, and `hector validate` accepts it;
//  - the coarse cruise step of the study's missions moves the range by < 0.1 % against the
//    mission's own 5 s step.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;

nlohmann::json Study(const std::string& dir, const std::string& mass_model,
                     std::vector<std::string> extra) {
  const std::string json = dir + "/" + mass_model + ".json";
  std::vector<std::string> argv = {
      BinPath("hector"), "payload-range", "--aircraft", SourcePath("data/aircraft/bo105.textproto"),
      "--mass-model",    mass_model,      "--json",     json,
      "--in-process"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = RunCommand(argv, 600s);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  std::printf("%s", r.out.c_str());
  std::ifstream in(json);
  return nlohmann::json::parse(in);
}

/// Range lost per kg of payload between consecutive converged points with `limited_by`.
double MeanSlope_km_per_kg(const nlohmann::json& study, const std::string& limited_by) {
  double sum = 0.0;
  int n = 0;
  const auto& pts = study["points"];
  for (size_t i = 1; i < pts.size(); ++i) {
    if (pts[i]["limited_by"] != limited_by || pts[i - 1]["limited_by"] != limited_by) continue;
    const double dp = pts[i]["payload_kg"].get<double>() - pts[i - 1]["payload_kg"].get<double>();
    if (dp <= 0.0) continue;
    sum += (pts[i - 1]["range_km"].get<double>() - pts[i]["range_km"].get<double>()) / dp;
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

TEST(PayloadRangeValidation, FuelCapacityCornerOnlyWithTheBuildUp) {
  const auto dir = MakeTempDir();
  const auto fm =
      Study(dir, "flight-manual", {"--payload-step-kg", "200", "--plots", dir + "/plots"});
  const auto paper = Study(dir, "paper", {});
  for (const auto* s : {&fm, &paper}) {
    ASSERT_TRUE((*s)["converged"].get<bool>()) << (*s)["message"];
    for (const char* k : {"max_payload_kg", "max_range_km"}) ASSERT_TRUE((*s)[k].is_number()) << k;
    double prev_range = 1e30;
    for (const auto& p : (*s)["points"]) {
      for (const char* k : {"payload_kg", "fuel_kg", "takeoff_mass_kg", "range_km",
                            "cruise_speed_kt", "fuel_burn_kg", "time_s"}) {
        ASSERT_TRUE(p[k].is_number()) << k;
      }
      ASSERT_TRUE(p["converged"].get<bool>()) << p["reason"];
      // The whole fuel but the reserve is burnt.
      EXPECT_NEAR(p["fuel_burn_kg"].get<double>() + p["reserve_kg"].get<double>(),
                  p["fuel_kg"].get<double>(), 1e-6 * p["fuel_kg"].get<double>());
      EXPECT_LT(p["range_km"].get<double>(), prev_range) << "range falls with payload";
      prev_range = p["range_km"];
    }
  }
  // The build-up: the corner at MTOW - OW - usable, tank-limited below it, MTOW-limited above.
  const double corner = fm["max_takeoff_mass_kg"].get<double>() -
                        fm["operating_mass_kg"].get<double>() - fm["usable_fuel_kg"].get<double>();
  ASSERT_GT(corner, 0.0);
  ASSERT_TRUE(fm["fuel_capacity_corner_payload_kg"].is_number());
  EXPECT_DOUBLE_EQ(fm["fuel_capacity_corner_payload_kg"].get<double>(), corner);
  int corners = 0;
  for (const auto& p : fm["points"]) {
    const double payload = p["payload_kg"];
    if (p["corner"] == "fuel_capacity") {
      ++corners;
      EXPECT_DOUBLE_EQ(payload, corner);
      EXPECT_DOUBLE_EQ(p["fuel_kg"].get<double>(), fm["usable_fuel_kg"].get<double>());
      EXPECT_DOUBLE_EQ(p["takeoff_mass_kg"].get<double>(), fm["max_takeoff_mass_kg"].get<double>());
    }
    EXPECT_EQ(p["limited_by"], payload <= corner ? "fuel_capacity" : "mtow") << payload;
  }
  EXPECT_EQ(corners, 1);
  // The diagram, its corners named.
  std::ifstream svg(dir + "/plots/payload_range.svg");
  ASSERT_TRUE(svg) << "no payload_range.svg";
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  for (const char* c : {"fuel_capacity", "max_payload", "zero_payload"}) {
    EXPECT_NE(text.find(c), std::string::npos) << c;
  }
  // A kg of payload off costs more range on the MTOW line (it becomes fuel) than on the tank line.
  const double tank = MeanSlope_km_per_kg(fm, "fuel_capacity");
  const double mtow = MeanSlope_km_per_kg(fm, "mtow");
  EXPECT_GT(tank, 0.0);
  EXPECT_GT(mtow, tank);

  // The paper's operating mass: no fuel-capacity corner, every point MTOW-limited.
  EXPECT_TRUE(paper["fuel_capacity_corner_payload_kg"].is_null());
  for (const auto& p : paper["points"]) {
    EXPECT_EQ(p["limited_by"], "mtow") << p["payload_kg"];
    EXPECT_NE(p["corner"], "fuel_capacity");
  }
  EXPECT_EQ(paper["points"].size(), 11u);
}

TEST(PayloadRangeValidation, PointMissionReRunAsAnOrdinaryMission) {
  const auto dir = MakeTempDir();
  const auto fm = Study(dir, "flight-manual", {"--payload-kg", "300"});
  const nlohmann::json* point = nullptr;
  for (const auto& p : fm["points"]) {
    if (p["payload_kg"].get<double>() == 300.0) point = &p;
  }
  ASSERT_NE(point, nullptr);
  ASSERT_TRUE((*point)["converged"].get<bool>());
  const std::string mission = dir + "/" + (*point)["mission_file"].get<std::string>();
  const auto v = RunCommand({BinPath("hector"), "validate", mission});
  EXPECT_EQ(v.exit_code, 0) << v.err;
  const std::string out = dir + "/run.json";
  const auto r = RunCommand(
      {BinPath("hector"), "run", mission, "--in-process", "--quiet", "--json", out}, 600s);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  std::ifstream in(out);
  const auto run = nlohmann::json::parse(in);
  const double range = (*point)["range_km"], burn = (*point)["fuel_burn_kg"],
               fuel = (*point)["fuel_kg"];
  EXPECT_NEAR(run["range_km"].get<double>(), range, 1e-3 * range);
  EXPECT_NEAR(run["fuel_burn_kg"].get<double>(), burn, 1e-3 * burn);
  EXPECT_NEAR(run["takeoff_fuel_kg"].get<double>(), fuel, 1e-3 * fuel);
  EXPECT_NEAR(run["takeoff_mass_kg"].get<double>(), (*point)["takeoff_mass_kg"].get<double>(),
              1e-3 * fuel);
  std::printf(
      "study: range %.4f km, burn %.4f kg; hector run: range %.4f km, burn %.4f kg, take-off fuel "
      "%.4f kg\n",
      range, burn, run["range_km"].get<double>(), run["fuel_burn_kg"].get<double>(),
      run["takeoff_fuel_kg"].get<double>());
}

TEST(PayloadRangeValidation, CoarseCruiseStepMovesTheRangeByLessThanATenthOfAPercent) {
  const auto dir = MakeTempDir();
  // The longest missions of the diagram (zero payload, full tank: the build-up).
  const auto coarse = Study(dir + "", "flight-manual", {"--payload-kg", "0"});
  const auto fine_dir = dir + "/fine";
  std::filesystem::create_directories(fine_dir);
  const auto fine =
      Study(fine_dir, "flight-manual", {"--payload-kg", "0", "--cruise-time-step-s", "5"});
  ASSERT_EQ(coarse["points"].size(), fine["points"].size());
  for (size_t i = 0; i < coarse["points"].size(); ++i) {
    const double a = coarse["points"][i]["range_km"], b = fine["points"][i]["range_km"];
    std::printf("payload %.1f kg: range %.4f km (cruise step %g s) vs %.4f km (5 s): %+.4f %%\n",
                coarse["points"][i]["payload_kg"].get<double>(), a,
                coarse["provenance"]["cruise_time_step_s"].get<double>(), b, 100.0 * (a - b) / b);
    EXPECT_LT(std::abs(a - b), 1e-3 * b);
  }
}

}  // namespace
}  // namespace hector::test
