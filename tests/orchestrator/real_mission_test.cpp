// The mission loop on the real trim, engine and emissions cores through the in-process ports (no
// DDS participant): the time-step convergence of the issue — halving dt (5 -> 2.5 s) on a real
// mission changes the fuel burn by < 0.2 % — and both schedules reaching the same fixed point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "hector/mission/mission_runner.hpp"
#include "hector/mission/segmenter.hpp"
#include "mission_job.hpp"

namespace hector::mission {
namespace {

job::LoadedJob Load(const std::string& mission) {
  job::RunSettings settings;
  const auto bundle =
      job::BuildBundle(std::string(HECTOR_SOURCE_DIR) + "/data/missions/" + mission, settings);
  return job::LoadJob(bundle);
}

/// The failing segment's state, for the assertion message.
std::string Describe(const MissionResult& r) {
  std::string out = r.message;
  if (r.infeasible && r.infeasible->segment >= 0 &&
      static_cast<size_t>(r.infeasible->segment) < r.segments.size()) {
    const auto& s = r.segments[static_cast<size_t>(r.infeasible->segment)];
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "\n  segment %d %s (%s) t %.1f s: AGL %.1f m MSL %.1f m V %.2f m/s climb %.2f "
                  "m/s turn %.2f deg/s AUM %.1f kg total %.0f W main %.0f W tail %.0f W per "
                  "engine %.0f W available %.0f W trim flags %u",
                  s.index, s.kind.c_str(), s.task_label.c_str(), s.time_s, s.altitude_agl_m,
                  s.altitude_msl_m, s.airspeed_m_per_s, s.climb_rate_m_per_s, s.turn_rate_deg_per_s,
                  s.aum_kg, s.total_power_W, s.main_rotor_power_W, s.tail_rotor_power_W,
                  s.engine_power_W, s.power_available_W, s.trim_flags);
    out += buf;
  }
  return out;
}

MissionResult RunReal(const job::LoadedJob& j, const MissionProfile& profile, Schedule schedule) {
  auto ports = job::MakeInProcessPorts(j);
  auto options = j.options;
  options.schedule = schedule;
  return RunMission(j.mission.name, profile, ports.ports(), options);
}

// PATM as shipped (dt 5 s) against the same mission cut at 2.5 s. The fuel fixed point must
// converge; an infeasibility (a segment above the power available) is printed, not hidden: the
// loop keeps the whole trajectory, so the time-step sensitivity is measured either way.
TEST(RealMission, HalvingTheTimeStepChangesFuelBurnByLessThanPointTwoPercent) {
  const auto j = Load("patm.textproto");
  const auto r5 = RunReal(j, j.profile, Schedule::kParallel);
  ASSERT_TRUE(r5.converged) << Describe(r5);
  if (r5.infeasible) std::printf("note (r5): %s\n", Describe(r5).c_str());
  Mission half = j.mission;
  half.time_step_s = 0.5 * j.mission.time_step_s;
  const auto profile_half = SegmentMission(half);
  ASSERT_GT(profile_half.segments.size(), j.profile.segments.size());
  const auto r25 = RunReal(j, profile_half, Schedule::kParallel);
  ASSERT_TRUE(r25.converged) << Describe(r25);
  if (r25.infeasible) std::printf("note (r25): %s\n", Describe(r25).c_str());
  const double change = std::abs(r25.fuel_burn_kg - r5.fuel_burn_kg) / r5.fuel_burn_kg;
  std::printf(
      "PATM fuel burn dt %.2f s: %.6f kg (%zu segments), dt %.2f s: %.6f kg (%zu "
      "segments), relative change %.3e\n",
      j.mission.time_step_s, r5.fuel_burn_kg, j.profile.segments.size(), half.time_step_s,
      r25.fuel_burn_kg, profile_half.segments.size(), change);
  EXPECT_LT(change, 2e-3);
  for (const auto& [c, nox] : r5.nox_kg) {
    std::printf("  NOx %s: %.6f kg -> %.6f kg\n", c.c_str(), nox, r25.nox_kg.at(c));
  }
}

TEST(RealMission, SequentialAndParallelReachTheSameFixedPoint) {
  const auto j = Load("patm.textproto");
  const auto seq = RunReal(j, j.profile, Schedule::kSequential);
  const auto par = RunReal(j, j.profile, Schedule::kParallel);
  ASSERT_TRUE(seq.converged) << Describe(seq);
  if (seq.infeasible) std::printf("note (seq): %s\n", Describe(seq).c_str());
  ASSERT_TRUE(par.converged) << Describe(par);
  if (par.infeasible) std::printf("note (par): %s\n", Describe(par).c_str());
  const double tol = j.options.tolerance;
  const double d = std::abs(seq.fuel_burn_kg - par.fuel_burn_kg) / seq.fuel_burn_kg;
  std::printf(
      "PATM sequential %.6f kg in %d iterations, parallel %.6f kg in %d iterations, "
      "relative difference %.3e (tolerance %.1e)\n",
      seq.fuel_burn_kg, seq.iterations, par.fuel_burn_kg, par.iterations, d, tol);
  EXPECT_LE(d, tol);
  for (const auto* r : {&seq, &par}) {
    const auto& p = r->provenance;
    std::printf(
        "  %s: wall %.3f s (flight %.3f, emissions %.3f, mean %.3f); trim %llu points / "
        "%llu requests, engine %llu / %llu, emissions %llu / %llu\n",
        p.schedule.c_str(), p.wall_time_s, p.stage_wall_time_s.at("flight"),
        p.stage_wall_time_s.at("emissions"), p.stage_wall_time_s.at("mean"),
        static_cast<unsigned long long>(p.trim_counters.points),
        static_cast<unsigned long long>(p.trim_counters.requests),
        static_cast<unsigned long long>(p.engine_counters.points),
        static_cast<unsigned long long>(p.engine_counters.requests),
        static_cast<unsigned long long>(p.emissions_counters.points),
        static_cast<unsigned long long>(p.emissions_counters.requests));
  }
  for (const auto& rec : seq.segments) {
    EXPECT_TRUE(rec.idle || rec.trim_converged) << rec.index;
    EXPECT_TRUE(rec.engine_converged) << rec.index;
  }
}

}  // namespace
}  // namespace hector::mission
