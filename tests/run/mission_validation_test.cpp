// Validation of the mission evaluation (issue 8):
//  - PATM and LEM converge (in-process cores, the paper's settings), summaries printed;
//  - PATM's mission fuel is reproduced offline from `hector trim` and `hector engine` outputs at
//    the converged segments' states (AUM, airspeed, climb and turn rate, altitude) integrated with
//    the trapezoid rule of mission_runner.hpp, within 0.5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "hector/common/units.hpp"
#include "hector/mission/report.hpp"
#include "mission_job.hpp"
#include "process.hpp"

namespace hector::job {
namespace {

using namespace std::chrono_literals;

mission::MissionResult RunInProcess(const std::string& mission) {
  auto bundle = BuildBundle(test::SourcePath(mission), RunSettings{});
  auto job = LoadJob(bundle);
  auto ports = MakeInProcessPorts(job);
  auto result = mission::RunMission(job.mission.name, job.profile, ports.ports(), job.options);
  std::printf("%s", mission::FormatSummary(result).c_str());
  return result;
}

std::string Num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

TEST(MissionValidation, PatmAndLemConverge) {
  for (const char* m : {"data/missions/patm.textproto", "data/missions/lem.textproto"}) {
    auto r = RunInProcess(m);
    EXPECT_TRUE(r.converged) << m << ": " << r.message;
    EXPECT_FALSE(r.infeasible.has_value()) << m << ": " << r.infeasible->reason;
    ASSERT_FALSE(r.history.empty());
    EXPECT_LE(std::abs(r.history.back().residual), 1e-4) << m;
    EXPECT_NEAR(r.takeoff_fuel_kg, r.fuel_burn_kg + r.reserve_kg,
                1e-4 * (r.fuel_burn_kg + r.reserve_kg)) << m;
  }
}

TEST(MissionValidation, PatmFuelReproducedOfflineFromTheTrimAndEngineCommands) {
  auto r = RunInProcess("data/missions/patm.textproto");
  ASSERT_TRUE(r.converged) << r.message;
  const auto profile =
      LoadJob(BuildBundle(test::SourcePath("data/missions/patm.textproto"), RunSettings{})).profile;
  ASSERT_EQ(profile.segments.size(), r.segments.size());
  const std::string aircraft = test::SourcePath("data/aircraft/bo105.textproto");
  const std::string engine = test::SourcePath("data/engines/allison-250-c20b.textproto");
  const int n_engines = r.engine_count;
  ASSERT_GT(n_engines, 0);
  std::vector<double> rate(r.segments.size());
  // Engine points grouped by (altitude, Mach): one `hector engine` call per group.
  std::map<std::pair<std::string, std::string>, std::vector<std::size_t>> groups;
  std::vector<double> power_hp(r.segments.size());
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const auto& s = r.segments[k];
    if (s.idle) {
      power_hp[k] = s.engine_power_W / units::kWattsPerHorsepower;  // idle: no trim (methodology §0)
    } else {
      // The airspeed along the path exactly as the loop wires it (a vertical climb: the climb
      // rate), from the one wiring function.
      const double v =
          mission::MakeTrimQuery(profile.segments[k], s.aum_kg, 0.0, {}).airspeed_m_per_s;
      auto t = test::RunCommand(
          {test::BinPath("hector"), "trim", "--in-process", "--json", "--aircraft", aircraft,
           "--speed-kt", Num(v / units::kMetresPerSecondPerKnot), "--altitude-m",
           Num(s.altitude_msl_m), "--gross-kg", Num(s.aum_kg), "--climb-m-per-s",
           Num(s.climb_rate_m_per_s), "--turn-deg-per-s", Num(s.turn_rate_deg_per_s),
           "--height-agl-m", Num(s.altitude_agl_m)},
          60s);
      ASSERT_EQ(t.exit_code, 0) << t.err;
      auto j = nlohmann::json::parse(t.out)["points"][0];
      ASSERT_TRUE(j["converged"].get<bool>()) << "segment " << k;
      power_hp[k] = j["engine_power_hp"].get<double>();
    }
    groups[{Num(s.altitude_msl_m), Num(s.mach)}].push_back(k);
  }
  for (const auto& [key, ks] : groups) {
    std::string list;
    for (auto k : ks) list += (list.empty() ? "" : ",") + Num(power_hp[k]);
    auto e = test::RunCommand({test::BinPath("hector"), "engine", "--in-process", "--json",
                               "--engine", engine, "--power-hp", list, "--altitude-m", key.first,
                               "--mach", key.second},
                              60s);
    ASSERT_EQ(e.exit_code, 0) << e.err;
    auto pts = nlohmann::json::parse(e.out)["points"];
    ASSERT_EQ(pts.size(), ks.size());
    for (std::size_t i = 0; i < ks.size(); ++i) {
      rate[ks[i]] = pts[i]["fuel_flow_kg_per_s"].get<double>() * n_engines;
    }
  }
  // Trapezoid between segment midpoints, end half-segments at the end rates.
  const auto& seg = r.segments;
  double fuel = rate[0] * (seg[0].time_s - seg[0].t_start_s);
  for (std::size_t k = 1; k < seg.size(); ++k) {
    fuel += 0.5 * (rate[k - 1] + rate[k]) * (seg[k].time_s - seg[k - 1].time_s);
  }
  fuel += rate.back() * (seg.back().t_end_s - seg.back().time_s);
  std::printf("PATM fuel: mission loop %.4f kg, offline from hector trim + hector engine %.4f kg "
              "(%+.4f %%), %zu segments, %zu engine calls\n",
              r.fuel_burn_kg, fuel, 100.0 * (fuel / r.fuel_burn_kg - 1.0), seg.size(),
              groups.size());
  EXPECT_NEAR(fuel, r.fuel_burn_kg, 0.005 * r.fuel_burn_kg);
}

}  // namespace
}  // namespace hector::job
