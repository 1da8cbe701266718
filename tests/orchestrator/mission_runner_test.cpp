// The mission loop against fake ports with analytic models (issue 8 unit tests): closed-form
// trapezoid totals, the take-off fuel fixed point, sequential vs parallel, infeasibility at the
// segment the fake margin predicts, determinism under shuffled replies, cancellation, warm starts.
#include "hector/mission/mission_runner.hpp"

#include <gtest/gtest.h>

#include <set>

#include <atomic>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "fake_ports.hpp"
#include "hector/common/errors.hpp"
#include "hector/common/foca.hpp"
#include "hector/common/units.hpp"
#include "hector/mission/mission_loader.hpp"
#include "hector/mission/segmenter.hpp"

namespace hector::mission {
namespace {

using testing::Completion;
using testing::FakePorts;

struct Piece {
  SegmentKind kind;
  double duration_s;
  double airspeed_m_per_s = 0.0;
  double payload_kg = 0.0;
  double altitude_agl_m = 0.0;
  std::string label = "";
};

/// A synthetic profile: each piece cut into segments of dt, the last one shorter.
MissionProfile MakeProfile(const std::vector<Piece>& pieces, double dt = 5.0) {
  MissionProfile p;
  double t = 0.0;
  int task = 0;
  for (const auto& piece : pieces) {
    const int n = static_cast<int>(std::ceil(piece.duration_s / dt - 1e-9));
    for (int i = 0; i < n; ++i) {
      Segment s;
      s.index = static_cast<int>(p.segments.size());
      s.task_index = task;
      s.task_label = piece.label.empty() ? "task" + std::to_string(task) : piece.label;
      s.kind = piece.kind;
      s.t_start_s = t + i * dt;
      s.t_end_s = i + 1 == n ? t + piece.duration_s : t + (i + 1) * dt;
      s.airspeed_m_per_s = piece.airspeed_m_per_s;
      s.ground_speed_m_per_s = piece.airspeed_m_per_s;
      s.altitude_agl_m = piece.altitude_agl_m;
      s.altitude_msl_m = piece.altitude_agl_m + 100.0;
      s.intake_mach = piece.airspeed_m_per_s / 340.0;
      s.payload_kg = piece.payload_kg;
      s.idle_power_fraction = piece.kind == SegmentKind::kGroundIdle ? 0.2 : 0.0;
      s.distance_m = piece.airspeed_m_per_s * s.duration_s();
      p.range_m += s.distance_m;
      p.segments.push_back(s);
    }
    t += piece.duration_s;
    ++task;
  }
  p.time_s = t;
  return p;
}

/// Idle, hover, cruise (with a short last segment), hover, idle.
MissionProfile StandardProfile() {
  return MakeProfile({{SegmentKind::kGroundIdle, 60.0},
                      {SegmentKind::kHover, 30.0, 0.0, 0.0, 5.0},
                      {SegmentKind::kCruise, 602.0, 60.0, 0.0, 300.0},
                      {SegmentKind::kHover, 20.0, 0.0, 0.0, 5.0},
                      {SegmentKind::kGroundIdle, 30.0}});
}

MissionRunOptions BaseOptions() {
  MissionRunOptions o;
  o.aircraft.operating_mass_kg = 2200.0;
  o.aircraft.max_takeoff_mass_kg = 2500.0;
  o.aircraft.usable_fuel_kg = 456.0;
  o.aircraft.engine_count = 2;
  o.aircraft.power_available_per_engine_W = 257e3;
  o.aircraft.design_power_per_engine_W = 313e3;
  return o;
}

double Mid(const Segment& s) { return 0.5 * (s.t_start_s + s.t_end_s); }

/// The closed-form trapezoid of mission_runner.hpp on midpoint samples r_k.
double Trapezoid(const MissionProfile& p, const std::vector<double>& r) {
  const auto& s = p.segments;
  const size_t n = s.size();
  double f = r[0] * (Mid(s[0]) - s[0].t_start_s);
  for (size_t k = 1; k < n; ++k) f += 0.5 * (r[k - 1] + r[k]) * (Mid(s[k]) - Mid(s[k - 1]));
  f += r[n - 1] * (s[n - 1].t_end_s - Mid(s[n - 1]));
  return f;
}

/// All-engine fuel rate of the fakes at a segment's AUM.
double FakeRate(const testing::TrimModel& t, const testing::EngineModel& e,
                const MissionRunOptions& o, const Segment& s, double aum_kg) {
  const double p =
      s.kind == SegmentKind::kGroundIdle
          ? s.idle_power_fraction * o.aircraft.design_power_per_engine_W / o.aircraft.engine_count
          : t.Power_W(aum_kg, s.airspeed_m_per_s) / o.aircraft.engine_count;
  return o.aircraft.engine_count * (e.a_kg_per_s + e.b_kg_per_J * p);
}

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(MissionRunner, TotalsEqualTheClosedFormTrapezoid) {
  const auto profile = StandardProfile();
  FakePorts fakes;
  auto opt = BaseOptions();
  const auto r = RunMission("standard", profile, fakes.ports(), opt);
  ASSERT_EQ(r.status, MissionStatus::kConverged) << r.message;
  ASSERT_EQ(r.segments.size(), profile.segments.size());
  std::vector<double> rate(profile.segments.size());
  std::map<std::string, std::vector<double>> nox;
  std::vector<double> co2(rate.size());
  for (size_t k = 0; k < rate.size(); ++k) {
    const auto& s = profile.segments[k];
    rate[k] = FakeRate(fakes.trim.model, fakes.engine.model, opt, s, r.segments[k].aum_kg);
    EXPECT_NEAR(r.segments[k].total_fuel_flow_kg_per_s, rate[k], 1e-15 * rate[k]) << k;
    const double p_engine = rate[k] / 2.0 - fakes.engine.model.a_kg_per_s;  // b * P
    const double t3 = 500.0 + 1e-3 * p_engine / fakes.engine.model.b_kg_per_J;
    for (const auto& c : DefaultCalibrations()) {
      nox[c].push_back(fakes.emissions.model.EiNox(c, t3) * 1e-3 * rate[k]);
    }
    co2[k] = 3.160 * rate[k];
  }
  const double burn = Trapezoid(profile, rate);
  EXPECT_NEAR(r.fuel_burn_kg, burn, 1e-12 * burn);
  EXPECT_NEAR(r.co2_kg, Trapezoid(profile, co2), 1e-12 * r.co2_kg);
  EXPECT_NEAR(r.h2o_kg, 1230.0 / 3160.0 * r.co2_kg, 1e-12 * r.h2o_kg);
  for (const auto& c : DefaultCalibrations()) {
    const double expect = Trapezoid(profile, nox[c]);
    EXPECT_NEAR(r.nox_kg.at(c), expect, 1e-9 * expect) << c;
  }
  // The last record's cumulative fuel is the integral to its midpoint.
  const auto& last = r.segments.back();
  EXPECT_NEAR(last.cumulative_fuel_kg,
              burn - rate.back() * (profile.segments.back().t_end_s - last.time_s), 1e-12 * burn);
  EXPECT_DOUBLE_EQ(r.time_s, profile.time_s);
  EXPECT_DOUBLE_EQ(r.range_km, profile.range_m / 1000.0);
}

/// The loop's first-guess rates of BaseOptions' aircraft: the FOCA fuel flow of both engines at
/// idle power (20 % of 313 kW shared) or at 65 % of the FOCA maximum power (313 kW).
std::vector<double> FocaGuessRates(const MissionProfile& profile) {
  const double max_hp = 313e3 / units::kWattsPerHorsepower;
  std::vector<double> guess;
  for (const auto& s : profile.segments) {
    const double p_hp = s.kind == SegmentKind::kGroundIdle ? 0.2 * max_hp / 2.0 : 0.65 * max_hp;
    guess.push_back(2.0 * foca::FuelFlow_kg_per_s(p_hp, max_hp));
  }
  return guess;
}

/// F(tau_k) over midpoint rates r (mission_runner.hpp).
double CumulativeAt(const std::vector<Segment>& s, const std::vector<double>& r, size_t k) {
  double f = r[0] * (Mid(s[0]) - s[0].t_start_s);
  for (size_t j = 1; j <= k; ++j) f += 0.5 * (r[j - 1] + r[j]) * (Mid(s[j]) - Mid(s[j - 1]));
  return f;
}

/// B_k = F(tau_{k-1}) + r_{k-1} (t_k - tau_{k-1}) over rates r.
double Burnt(const std::vector<Segment>& s, const std::vector<double>& r, size_t k) {
  return k == 0 ? 0.0 : CumulativeAt(s, r, k - 1) + r[k - 1] * (s[k].t_start_s - Mid(s[k - 1]));
}

TEST(MissionRunner, MassOfEachSegmentIsTakeoffMassLessFuelBurntBeforeIt) {
  const auto profile = StandardProfile();
  const auto& s = profile.segments;
  const std::vector<double> guess = FocaGuessRates(profile);
  for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
    SCOPED_TRACE(ScheduleName(schedule));
    FakePorts fakes;
    auto opt = BaseOptions();
    opt.schedule = schedule;
    // iteration -> per segment: all-engine fuel rate, AUM
    std::map<int, std::vector<double>> rates;
    std::map<int, std::vector<double>> aum;
    opt.on_segment = [&](int iteration, const SegmentRecord& rec) {
      rates[iteration].resize(s.size(), 0.0);
      aum[iteration].resize(s.size(), 0.0);
      rates[iteration][static_cast<size_t>(rec.index)] = rec.total_fuel_flow_kg_per_s;
      aum[iteration][static_cast<size_t>(rec.index)] = rec.aum_kg;
    };
    const auto r = RunMission("standard", profile, fakes.ports(), opt);
    ASSERT_TRUE(r.converged);
    ASSERT_GE(r.iterations, 2);
    for (int it = 1; it <= r.iterations; ++it) {
      SCOPED_TRACE("iteration " + std::to_string(it));
      const double takeoff_fuel = r.history[static_cast<size_t>(it - 1)].takeoff_fuel_kg;
      const auto& now = rates.at(it);
      const auto& before = it > 1 ? rates.at(it - 1) : guess;  // iteration 1: the FOCA guess
      for (size_t k = 0; k < s.size(); ++k) {
        // Sequential: r_0..r_{k-2} of the iteration and r_{k-1} of the one before (iteration 1:
        // r_{k-2} of the iteration, the guess for k = 1); parallel: every rate of the one before.
        std::vector<double> used = schedule == Schedule::kParallel ? before : now;
        if (schedule == Schedule::kSequential && k > 0) {
          used[k - 1] = it > 1 || k == 1 ? before[k - 1] : now[k - 2];
        }
        EXPECT_NEAR(aum.at(it)[k], 2200.0 + takeoff_fuel - Burnt(s, used, k), 1e-9) << k;
      }
    }
    for (size_t k = 0; k < s.size(); ++k) {
      EXPECT_EQ(r.segments[k].total_fuel_flow_kg_per_s, rates.at(r.iterations)[k]) << k;
      EXPECT_EQ(r.segments[k].aum_kg, aum.at(r.iterations)[k]) << k;
    }
    EXPECT_NEAR(r.takeoff_mass_kg, 2200.0 + r.takeoff_fuel_kg, 1e-12);
  }
  // A run of one iteration (the payload-range study's passes) is its own result: the sequential
  // schedule's strict order, every rate from the iteration itself.
  FakePorts fakes;
  auto opt = BaseOptions();
  opt.max_iterations = 1;
  const auto one = RunMission("standard", profile, fakes.ports(), opt);
  ASSERT_EQ(one.segments.size(), s.size());
  std::vector<double> now;
  for (const auto& rec : one.segments) now.push_back(rec.total_fuel_flow_kg_per_s);
  for (size_t k = 0; k < s.size(); ++k) {
    EXPECT_NEAR(one.segments[k].aum_kg, 2200.0 + one.takeoff_fuel_kg - Burnt(s, now, k), 1e-9) << k;
  }
}

TEST(MissionRunner, AOneIterationRunIsTheStrictSequentialOrderWhateverTheSchedule) {
  // A one-iteration run (the sweep's take-off fuel axis, the payload-range passes) is its own
  // result: its masses from its own rates. The parallel schedule's would come from the FOCA
  // guess (kilograms off by the end of the mission), so it runs the strict order too.
  const auto profile = StandardProfile();
  const auto& s = profile.segments;
  std::map<Schedule, MissionResult> one;
  for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
    FakePorts fakes;
    auto opt = BaseOptions();
    opt.schedule = schedule;
    opt.max_iterations = 1;
    opt.initial_takeoff_fuel_kg = 120.0;
    one[schedule] = RunMission("standard", profile, fakes.ports(), opt);
    const auto& r = one[schedule];
    SCOPED_TRACE(ScheduleName(schedule));
    ASSERT_EQ(r.segments.size(), s.size()) << r.message;
    EXPECT_EQ(r.iterations, 1);
    EXPECT_EQ(r.provenance.schedule, "sequential");
    std::vector<double> rates;
    for (const auto& rec : r.segments) rates.push_back(rec.total_fuel_flow_kg_per_s);
    for (size_t k = 0; k < s.size(); ++k) {
      EXPECT_NEAR(r.segments[k].aum_kg, 2200.0 + 120.0 - Burnt(s, rates, k), 1e-9) << k;
    }
  }
  const auto& a = one.at(Schedule::kSequential);
  const auto& b = one.at(Schedule::kParallel);
  EXPECT_EQ(a.fuel_burn_kg, b.fuel_burn_kg);
  for (size_t k = 0; k < s.size(); ++k) EXPECT_EQ(a.segments[k].aum_kg, b.segments[k].aum_kg) << k;
}

TEST(MissionRunner, AFirstIterationClosesTheFixedPointOnlyInAOneIterationRun) {
  // Started at the converged take-off fuel, the first iteration's residual is within the
  // tolerance, but its masses came from predicted rates (r_{k-2}): one more iteration follows.
  // (The parallel schedule's first pass, masses from the FOCA guess, is 2.7e-4 off here: not
  // within the tolerance in the first place.)
  const auto profile = StandardProfile();
  for (auto schedule : {Schedule::kSequential}) {
    SCOPED_TRACE(ScheduleName(schedule));
    auto opt = BaseOptions();
    opt.schedule = schedule;
    FakePorts first_fakes;
    const auto first = RunMission("standard", profile, first_fakes.ports(), opt);
    ASSERT_TRUE(first.converged) << first.message;
    FakePorts fakes;
    opt.initial_takeoff_fuel_kg = first.takeoff_fuel_kg;
    const auto r = RunMission("standard", profile, fakes.ports(), opt);
    ASSERT_TRUE(r.converged) << r.message;
    ASSERT_EQ(r.history.size(), 2u);
    EXPECT_LE(std::abs(r.history[0].residual), opt.tolerance);
    EXPECT_LE(Rel(r.fuel_burn_kg, first.fuel_burn_kg), opt.tolerance);
  }
}

TEST(MissionRunner, IdleSegmentsSkipTrimAndShareTheIdlePower) {
  const auto profile = StandardProfile();
  FakePorts fakes;
  const auto opt = BaseOptions();
  const auto r = RunMission("standard", profile, fakes.ports(), opt);
  ASSERT_TRUE(r.converged);
  int idle = 0;
  for (const auto& s : profile.segments) idle += s.kind == SegmentKind::kGroundIdle ? 1 : 0;
  const int flight = static_cast<int>(profile.segments.size()) - idle;
  // Trim points: flight segments only, every iteration.
  EXPECT_EQ(fakes.trim.counters().points, static_cast<std::uint64_t>(flight * r.iterations));
  const double idle_W = 0.2 * 313e3 / 2.0;  // 20 % of one engine's design power over 2 engines
  for (const auto& rec : r.segments) {
    if (rec.idle) {
      EXPECT_DOUBLE_EQ(rec.engine_power_W, idle_W);
      EXPECT_DOUBLE_EQ(rec.total_power_W, 2.0 * idle_W);
    }
  }
  EXPECT_DOUBLE_EQ(r.idle_time_s, 90.0);
  EXPECT_GT(r.idle_fuel_kg, 0.0);
  EXPECT_LT(r.idle_fuel_kg, r.fuel_burn_kg);
  const double idle_sfc =
      (fakes.engine.model.a_kg_per_s + fakes.engine.model.b_kg_per_J * idle_W) / idle_W;
  EXPECT_NEAR(r.idle_sfc_kg_per_J, idle_sfc, 1e-15);
}

TEST(MissionRunner, FixedPointConvergesWithDecreasingResidualAndFuelEqualsBurnPlusReserve) {
  const auto profile = StandardProfile();
  for (auto reserve : {ReservePolicy{ReservePolicy::Kind::kFixed, 25.0},
                       ReservePolicy{ReservePolicy::Kind::kFraction, 0.1},
                       ReservePolicy{ReservePolicy::Kind::kTime, 600.0}}) {
    for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
      FakePorts fakes;
      auto opt = BaseOptions();
      opt.reserve = reserve;
      opt.schedule = schedule;
      opt.tolerance = 1e-8;  // several iterations
      const auto r = RunMission("standard", profile, fakes.ports(), opt);
      SCOPED_TRACE(reserve.Describe() + " " + ScheduleName(schedule));
      ASSERT_EQ(r.status, MissionStatus::kConverged) << r.message;
      ASSERT_GE(r.history.size(), 3u);
      for (size_t i = 1; i < r.history.size(); ++i) {
        EXPECT_LT(std::abs(r.history[i].residual), std::abs(r.history[i - 1].residual)) << i;
      }
      EXPECT_LE(std::abs(r.history.back().residual), opt.tolerance);
      const double need = r.fuel_burn_kg + r.reserve_kg;
      EXPECT_LE(std::abs(r.takeoff_fuel_kg - need), opt.tolerance * need);
      EXPECT_DOUBLE_EQ(r.reserve_kg, reserve.Reserve_kg(r.fuel_burn_kg, profile.time_s));
      EXPECT_EQ(r.reserve_policy, reserve.Describe());
    }
  }
}

TEST(MissionRunner, FirstGuessComesFromFocaFuelFlow) {
  const auto profile = StandardProfile();
  FakePorts fakes;
  auto opt = BaseOptions();
  const auto r = RunMission("standard", profile, fakes.ports(), opt);
  ASSERT_FALSE(r.history.empty());
  const std::vector<double> guess = FocaGuessRates(profile);
  EXPECT_NEAR(r.history.front().takeoff_fuel_kg, Trapezoid(profile, guess), 1e-9);
}

TEST(MissionRunner, ParallelHasRequestsInFlightDiffersFromSequentialAndAgrees) {
  const auto profile = StandardProfile();
  auto opt = BaseOptions();
  opt.reserve = {ReservePolicy::Kind::kFixed, 10.0};
  FakePorts seq_fakes(Completion::kDeferred);
  opt.schedule = Schedule::kSequential;
  const auto seq = RunMission("standard", profile, seq_fakes.ports(), opt);
  FakePorts par_fakes(Completion::kDeferred);
  opt.schedule = Schedule::kParallel;
  opt.batch_points = 8;
  const auto par = RunMission("standard", profile, par_fakes.ports(), opt);
  ASSERT_EQ(seq.status, MissionStatus::kConverged) << seq.message;
  ASSERT_EQ(par.status, MissionStatus::kConverged) << par.message;
  EXPECT_EQ(seq_fakes.trim.counters().max_in_flight, 1u);
  // Sequential: one flight engine point at a time, beside the run's idle batches (submitted
  // together before the first trim: IdleEnginePointsAreRequestedOncePerRun).
  std::size_t idle = 0;
  for (const auto& s : profile.segments) idle += s.kind == SegmentKind::kGroundIdle ? 1 : 0;
  const std::size_t idle_batches = (idle + static_cast<std::size_t>(BaseOptions().batch_points) - 1) /
                                   static_cast<std::size_t>(BaseOptions().batch_points);
  ASSERT_GT(idle, 0u);
  EXPECT_LE(seq_fakes.engine.counters().max_in_flight, 1u + idle_batches);
  EXPECT_GT(par_fakes.trim.counters().max_in_flight, 1u);
  EXPECT_GT(par_fakes.engine.counters().max_in_flight, 1u);
  EXPECT_GT(par_fakes.emissions.counters().max_in_flight, 1u);
  EXPECT_EQ(par.provenance.trim_counters.max_in_flight, par_fakes.trim.counters().max_in_flight);
  // Same first guess, different second iterate (Jacobi uses the guess AUM profile).
  ASSERT_GE(seq.history.size(), 2u);
  ASSERT_GE(par.history.size(), 2u);
  EXPECT_DOUBLE_EQ(seq.history[0].takeoff_fuel_kg, par.history[0].takeoff_fuel_kg);
  EXPECT_NE(seq.history[0].fuel_burn_kg, par.history[0].fuel_burn_kg);
  EXPECT_NE(seq.history[1].takeoff_fuel_kg, par.history[1].takeoff_fuel_kg);
  EXPECT_LE(Rel(par.fuel_burn_kg, seq.fuel_burn_kg), opt.tolerance);
  EXPECT_LE(Rel(par.takeoff_fuel_kg, seq.takeoff_fuel_kg), opt.tolerance);
  for (const auto& c : DefaultCalibrations()) {
    EXPECT_LE(Rel(par.nox_kg.at(c), seq.nox_kg.at(c)), opt.tolerance) << c;
  }
  EXPECT_EQ(par.provenance.schedule, "parallel");
}

TEST(MissionRunner, PayloadPickupMakesHoverPowerExceedAvailableAtTheComputedSegment) {
  // Hover, pick up 150 kg, hover again: per-engine hover power (c0 + c1 AUM) / 2 crosses the
  // available power between the two hovers.
  const auto profile = MakeProfile({{SegmentKind::kGroundIdle, 20.0},
                                    {SegmentKind::kHover, 30.0, 0.0, 0.0, 5.0, "hover-light"},
                                    {SegmentKind::kHover, 30.0, 0.0, 150.0, 5.0, "hover-heavy"},
                                    {SegmentKind::kGroundIdle, 10.0, 0.0, 150.0}});
  FakePorts fakes;
  auto opt = BaseOptions();
  opt.aircraft.power_available_per_engine_W = 143e3;
  const auto r = RunMission("pickup", profile, fakes.ports(), opt);
  ASSERT_EQ(r.status, MissionStatus::kInfeasible) << r.message;
  ASSERT_TRUE(r.infeasible.has_value());
  ASSERT_EQ(r.segments.size(), profile.segments.size());  // partial results kept
  int expected = -1;
  double expected_margin = 0.0;
  for (size_t k = 0; k < profile.segments.size() && expected < 0; ++k) {
    const auto& s = profile.segments[k];
    if (s.kind == SegmentKind::kGroundIdle) continue;
    const double margin = 143e3 - fakes.trim.model.Power_W(r.segments[k].aum_kg, 0.0) / 2.0;
    if (margin < 0.0) {
      expected = static_cast<int>(k);
      expected_margin = margin;
    }
  }
  ASSERT_GE(expected, 0) << "the fake was meant to exceed the available power";
  EXPECT_EQ(r.infeasible->segment, expected);
  EXPECT_EQ(profile.segments[static_cast<size_t>(expected)].task_label, "hover-heavy");
  EXPECT_EQ(r.infeasible->what, "power_above_available");
  EXPECT_EQ(r.infeasible->margin_unit, "W");
  EXPECT_NEAR(r.infeasible->margin, expected_margin, 1e-6);
  EXPECT_LT(r.infeasible->margin, 0.0);
  EXPECT_EQ(r.infeasible->task_label, "hover-heavy");
  EXPECT_NEAR(r.segments[static_cast<size_t>(expected)].power_margin_W, expected_margin, 1e-6);
}

TEST(MissionRunner, TrimNonConvergenceStopsAtTheSegmentWithPartialResults) {
  const auto profile = MakeProfile({{SegmentKind::kGroundIdle, 20.0},
                                    {SegmentKind::kHover, 20.0, 0.0, 0.0, 5.0},
                                    {SegmentKind::kHover, 20.0, 0.0, 200.0, 5.0, "heavy"}});
  for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
    testing::TrimModel t;
    t.no_convergence_above_kg = 2350.0;  // between the light (~2203 kg) and heavy hover
    FakePorts fakes(Completion::kSynchronous, t);
    auto opt = BaseOptions();
    opt.schedule = schedule;
    const auto r = RunMission("stall", profile, fakes.ports(), opt);
    SCOPED_TRACE(ScheduleName(schedule));
    ASSERT_EQ(r.status, MissionStatus::kInfeasible) << r.message;
    ASSERT_TRUE(r.infeasible);
    EXPECT_EQ(r.infeasible->what, "trim_no_convergence");
    EXPECT_EQ(r.infeasible->segment, 8);  // 4 idle + 4 hover segments before
    EXPECT_EQ(r.infeasible->task_label, "heavy");
    EXPECT_EQ(r.segments.size(), 9u);
    EXPECT_GT(r.fuel_burn_kg, 0.0);
    EXPECT_NE(r.infeasible->reason.find("AUM"), std::string::npos);
  }
}

TEST(MissionRunner, MassLimitsAreInfeasibleWithMargins) {
  {
    const auto profile = MakeProfile({{SegmentKind::kHover, 20.0, 0.0, 350.0, 5.0}});
    FakePorts fakes;
    const auto r = RunMission("heavy", profile, fakes.ports(), BaseOptions());
    ASSERT_TRUE(r.infeasible);
    EXPECT_EQ(r.infeasible->what, "aum_above_mtow");
    EXPECT_EQ(r.infeasible->segment, 0);
    EXPECT_NEAR(r.infeasible->margin, 2500.0 - r.segments[0].aum_kg, 1e-9);
    EXPECT_EQ(r.infeasible->margin_unit, "kg");
  }
  {
    const auto profile =
        MakeProfile({{SegmentKind::kCruise, 4.0 * 3600.0, 60.0, 0.0, 300.0}}, 60.0);
    FakePorts fakes;
    auto opt = BaseOptions();
    opt.aircraft.max_takeoff_mass_kg = 4000.0;
    const auto r = RunMission("long", profile, fakes.ports(), opt);
    ASSERT_TRUE(r.infeasible);
    EXPECT_EQ(r.infeasible->what, "fuel_above_usable");
    EXPECT_NEAR(r.infeasible->margin, 456.0 - r.takeoff_fuel_kg, 1e-9);
    EXPECT_EQ(r.status, MissionStatus::kInfeasible);
  }
}

TEST(MissionRunner, ShuffledReplyOrderGivesBitIdenticalTotals) {
  const auto profile = StandardProfile();
  for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
    auto opt = BaseOptions();
    opt.schedule = schedule;
    opt.batch_points = 4;
    opt.reserve = {ReservePolicy::Kind::kFraction, 0.05};
    FakePorts sync;
    const auto a = RunMission("standard", profile, sync.ports(), opt);
    FakePorts shuffled(Completion::kShuffled, {}, {}, {}, 7);
    const auto b = RunMission("standard", profile, shuffled.ports(), opt);
    SCOPED_TRACE(ScheduleName(schedule));
    ASSERT_EQ(a.status, MissionStatus::kConverged);
    ASSERT_EQ(b.status, MissionStatus::kConverged);
    if (schedule == Schedule::kParallel) {
      EXPECT_GT(
          shuffled.trim.reordered() + shuffled.engine.reordered() + shuffled.emissions.reordered(),
          0)
          << "the shuffled fake never completed out of order";
    }
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.fuel_burn_kg, b.fuel_burn_kg);
    EXPECT_EQ(a.takeoff_fuel_kg, b.takeoff_fuel_kg);
    EXPECT_EQ(a.co2_kg, b.co2_kg);
    EXPECT_EQ(a.h2o_kg, b.h2o_kg);
    EXPECT_EQ(a.nox_kg, b.nox_kg);
    EXPECT_EQ(a.wf_mean_kg_per_s, b.wf_mean_kg_per_s);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (size_t i = 0; i < a.history.size(); ++i) {
      EXPECT_EQ(a.history[i].residual, b.history[i].residual);
    }
    for (size_t k = 0; k < a.segments.size(); ++k) {
      EXPECT_EQ(a.segments[k].aum_kg, b.segments[k].aum_kg);
      EXPECT_EQ(a.segments[k].cumulative_nox_kg, b.segments[k].cumulative_nox_kg);
    }
  }
}

TEST(MissionRunner, WarmStartsFollowTheScheduleRule) {
  const auto profile = MakeProfile(
      {{SegmentKind::kHover, 15.0, 0.0, 0.0, 5.0}, {SegmentKind::kCruise, 15.0, 50.0, 0.0, 100.0}});
  auto opt = BaseOptions();
  opt.tolerance = 1e-9;
  {
    FakePorts fakes;
    opt.schedule = Schedule::kSequential;
    const auto r = RunMission("ws", profile, fakes.ports(), opt);
    ASSERT_TRUE(r.converged);
    const auto log = fakes.trim.Log();
    const size_t n = profile.segments.size();
    ASSERT_EQ(log.size(), n * static_cast<size_t>(r.iterations));
    for (size_t i = 0; i < log.size(); ++i) {
      if (i % n == 0) {
        EXPECT_TRUE(log[i].warm_start.empty()) << i;  // first segment of an iteration
      } else {
        ASSERT_EQ(log[i].warm_start.size(), 2u);
        EXPECT_EQ(log[i].warm_start[0], log[i - 1].gross_mass_kg) << i;  // previous segment
        EXPECT_EQ(log[i].warm_start[1], log[i - 1].airspeed_m_per_s) << i;
      }
    }
  }
  {
    FakePorts fakes;
    opt.schedule = Schedule::kParallel;
    const auto r = RunMission("ws", profile, fakes.ports(), opt);
    ASSERT_TRUE(r.converged);
    const auto log = fakes.trim.Log();
    const size_t n = profile.segments.size();
    for (size_t i = 0; i < log.size(); ++i) {
      if (i < n) {
        EXPECT_TRUE(log[i].warm_start.empty()) << i;
      } else {
        ASSERT_EQ(log[i].warm_start.size(), 2u);
        EXPECT_EQ(log[i].warm_start[0], log[i - n].gross_mass_kg) << i;  // previous iteration
        EXPECT_EQ(log[i].warm_start[1], log[i - n].airspeed_m_per_s) << i;
      }
    }
  }
}

TEST(MissionRunner, MeanQuantitiesAndFocaComparison) {
  const auto profile = StandardProfile();
  FakePorts fakes;
  const auto opt = BaseOptions();
  const auto r = RunMission("standard", profile, fakes.ports(), opt);
  ASSERT_TRUE(r.converged);
  double p = 0.0;
  for (const auto& rec : r.segments) p += rec.engine_power_W * rec.duration_s;
  p /= profile.time_s;
  EXPECT_NEAR(r.p_mean_hp, p / units::kWattsPerHorsepower, 1e-9);
  const double wf = fakes.engine.model.a_kg_per_s + fakes.engine.model.b_kg_per_J * p;
  EXPECT_NEAR(r.wf_mean_kg_per_s, wf, 1e-15);
  EXPECT_NEAR(r.foca.fuel_burn_kg, profile.time_s * wf * 2.0, 1e-9);
  const double t3 = 500.0 + 1e-3 * p;
  for (const auto& c : DefaultCalibrations()) {
    const double ei = fakes.emissions.model.EiNox(c, t3);
    EXPECT_NEAR(r.ei_nox_mean_g_per_kg.at(c), ei, 1e-12);
    EXPECT_NEAR(r.foca.nox_kg.at(c), r.foca.fuel_burn_kg * ei * 1e-3, 1e-12);
    EXPECT_NEAR(r.foca.re_nox_pct.at(c),
                100.0 * (r.foca.nox_kg.at(c) - r.nox_kg.at(c)) / r.nox_kg.at(c), 1e-9);
  }
  const double hp = r.p_mean_hp;
  EXPECT_DOUBLE_EQ(r.ei_nox_mean_g_per_kg.at("foca"), foca::EiNox_g_per_kg(hp));
  const double ff = foca::FuelFlow_kg_per_s(hp, 313e3 / units::kWattsPerHorsepower);
  EXPECT_NEAR(r.foca.foca_fuel_burn_kg, profile.time_s * ff * 2.0, 1e-9);
  EXPECT_NEAR(r.foca.re_fuel_burn_pct,
              100.0 * (r.foca.fuel_burn_kg - r.fuel_burn_kg) / r.fuel_burn_kg, 1e-9);
}

TEST(MissionRunner, CancelStopsWithPartialResults) {
  const auto profile = StandardProfile();
  FakePorts fakes;
  auto opt = BaseOptions();
  std::atomic<bool> cancel{false};
  opt.cancel = &cancel;
  int records = 0;
  opt.on_segment = [&](int, const SegmentRecord&) {
    if (++records == 10) cancel = true;
  };
  std::vector<MissionProgress> progress;
  opt.on_progress = [&](const MissionProgress& p) { progress.push_back(p); };
  const auto r = RunMission("standard", profile, fakes.ports(), opt);
  EXPECT_EQ(r.status, MissionStatus::kCancelled);
  EXPECT_EQ(r.segments.size(), 10u);
  EXPECT_GT(r.fuel_burn_kg, 0.0);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.front().stage, MissionProgress::Stage::kFlight);
  EXPECT_EQ(progress.back().stage, MissionProgress::Stage::kDone);
}

TEST(MissionRunner, ProgressAndSegmentCallbacksCoverEveryStage) {
  const auto profile = StandardProfile();
  FakePorts fakes;
  auto opt = BaseOptions();
  std::map<int, int> per_iteration;
  opt.on_segment = [&](int it, const SegmentRecord&) { ++per_iteration[it]; };
  std::map<MissionProgress::Stage, int> stages;
  double last_fraction = -1.0;
  bool monotone = true;
  opt.on_progress = [&](const MissionProgress& p) {
    ++stages[p.stage];
    if (p.stage == MissionProgress::Stage::kFlight && p.iteration == 1) {
      monotone = monotone && p.fraction >= last_fraction;
      last_fraction = p.fraction;
    }
  };
  const auto r = RunMission("standard", profile, fakes.ports(), opt);
  ASSERT_TRUE(r.converged);
  const int n = static_cast<int>(profile.segments.size());
  // Every flight iteration, plus the final records after the emissions.
  for (int it = 1; it < r.iterations; ++it) EXPECT_EQ(per_iteration[it], n) << it;
  EXPECT_EQ(per_iteration[r.iterations], 2 * n);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last_fraction, 1.0);
  EXPECT_GT(stages[MissionProgress::Stage::kEmissions], 0);
  EXPECT_GT(stages[MissionProgress::Stage::kMean], 0);
  EXPECT_EQ(stages[MissionProgress::Stage::kDone], 1);
}

class ThrowingEnginePort : public EnginePort {
 public:
  std::future<std::vector<EngineAnswer>> Submit(std::vector<EngineQuery>) override {
    ++requests_;
    std::promise<std::vector<EngineAnswer>> p;
    p.set_exception(std::make_exception_ptr(std::runtime_error("request 7 kFailed: timeout")));
    return p.get_future();
  }
  PortCounters counters() const override { return {requests_, 0, 1}; }

 private:
  std::uint64_t requests_ = 0;
};

TEST(MissionRunner, IdleEnginePointsAreRequestedOncePerRun) {
  // An idle segment's engine point depends on neither the mass nor the other segments: one
  // request per distinct idle point per run, read by every iteration; flight points are
  // requested every iteration.
  const auto profile = StandardProfile();
  std::uint64_t idle = 0, flight = 0;
  std::set<std::pair<double, double>> idle_points;  // (altitude, Mach): equal queries share one request
  for (const auto& s : profile.segments) {
    if (s.kind == SegmentKind::kGroundIdle) {
      ++idle;
      idle_points.insert({s.altitude_msl_m, s.intake_mach});
    } else {
      ++flight;
    }
  }
  ASSERT_GT(idle, idle_points.size()) << "the profile repeats an idle point";
  const auto distinct = static_cast<std::uint64_t>(idle_points.size());
  for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
    SCOPED_TRACE(ScheduleName(schedule));
    FakePorts fakes;
    auto opt = BaseOptions();
    opt.schedule = schedule;
    const auto r = RunMission("standard", profile, fakes.ports(), opt);
    ASSERT_EQ(r.status, MissionStatus::kConverged) << r.message;
    ASSERT_GE(r.history.size(), 2u);
    const auto iterations = static_cast<std::uint64_t>(r.history.size());
    EXPECT_EQ(fakes.engine.counters().points, distinct + iterations * flight + 1);  // + the P_mean point
    EXPECT_EQ(r.history[0].engine_points, static_cast<int>(distinct + flight));
    EXPECT_EQ(r.history[1].engine_points, static_cast<int>(flight));
    // Every iteration's idle segments carry the one answer.
    for (const auto& seg : r.segments) {
      if (seg.idle) {
        EXPECT_GT(seg.fuel_flow_kg_per_s, 0.0) << seg.index;
      }
    }
  }
}

TEST(MissionRunner, PortFailureIsAResultNamingTheSegment) {
  const auto profile = StandardProfile();
  for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
    FakePorts fakes;
    ThrowingEnginePort engine;
    auto opt = BaseOptions();
    opt.schedule = schedule;
    const auto r = RunMission("standard", profile, {&fakes.trim, &engine, &fakes.emissions}, opt);
    SCOPED_TRACE(ScheduleName(schedule));
    EXPECT_EQ(r.status, MissionStatus::kFailure);
    ASSERT_TRUE(r.infeasible);
    EXPECT_EQ(r.infeasible->what, "port_failure");
    EXPECT_EQ(r.infeasible->segment, 0);
    EXPECT_NE(r.message.find("timeout"), std::string::npos);
  }
}

TEST(MissionRunner, InvalidOptionsThrowConfigError) {
  const auto profile = StandardProfile();
  FakePorts fakes;
  auto opt = BaseOptions();
  opt.tolerance = 0.0;
  EXPECT_THROW(RunMission("x", profile, fakes.ports(), opt), ConfigError);
  opt = BaseOptions();
  opt.aircraft.power_available_per_engine_W = 0.0;
  EXPECT_THROW(RunMission("x", profile, fakes.ports(), opt), ConfigError);
  EXPECT_THROW(RunMission("x", profile, {nullptr, &fakes.engine, &fakes.emissions}, BaseOptions()),
               ConfigError);
  EXPECT_THROW(ParseSchedule("jacobi"), ConfigError);
  EXPECT_EQ(ParseSchedule("parallel"), Schedule::kParallel);
}

TEST(MissionRunner, PatmProfileWithFakePortsConvergesOverEverySegment) {
  auto loaded = LoadMission(std::string(HECTOR_SOURCE_DIR) + "/data/missions/patm.textproto");
  ASSERT_TRUE(loaded.mission.has_value());
  const auto profile = SegmentMission(*loaded.mission);
  for (auto schedule : {Schedule::kSequential, Schedule::kParallel}) {
    FakePorts fakes;
    auto opt = BaseOptions();
    opt.schedule = schedule;
    const auto r = RunMission(loaded.mission->name, profile, fakes.ports(), opt);
    SCOPED_TRACE(ScheduleName(schedule));
    ASSERT_EQ(r.status, MissionStatus::kConverged) << r.message;
    EXPECT_EQ(r.segments.size(), profile.segments.size());
    EXPECT_NEAR(r.idle_time_s, profile.idle_fraction * profile.time_s, 1e-6);
    // Trim queries carry the segment state (one wiring function).
    const auto log = fakes.trim.Log();
    ASSERT_FALSE(log.empty());
    const auto& first_flight =
        *std::find_if(profile.segments.begin(), profile.segments.end(),
                      [](const Segment& s) { return s.kind != SegmentKind::kGroundIdle; });
    EXPECT_EQ(log.front().altitude_m, first_flight.altitude_msl_m);
    EXPECT_EQ(log.front().height_agl_m, first_flight.altitude_agl_m);
    EXPECT_EQ(log.front().climb_rate_m_per_s, first_flight.climb_rate_m_per_s);
    const TrimQuery wired =
        MakeTrimQuery(first_flight, log.front().gross_mass_kg, opt.isa_deviation_K, {});
    EXPECT_EQ(log.front().airspeed_m_per_s, wired.airspeed_m_per_s);
    EXPECT_EQ(log.front().turn_rate_rad_per_s, wired.turn_rate_rad_per_s);
    // A vertical climb's path speed is its climb rate (flight-path angle 90 deg).
    if (first_flight.kind == SegmentKind::kVerticalClimb) {
      EXPECT_DOUBLE_EQ(wired.airspeed_m_per_s, std::abs(first_flight.climb_rate_m_per_s));
    }
  }
}

// evaluate_emissions = false (fuel-only studies): no emissions request, no emissions port needed,
// the same fuel as with emissions, inventories left at zero.
TEST(MissionRunner, WithoutEmissionsTheFuelIsTheSame) {
  const auto profile = StandardProfile();
  FakePorts with;
  const auto a = RunMission("m", profile, with.ports(), BaseOptions());
  ASSERT_TRUE(a.converged) << a.message;
  FakePorts without;
  auto opt = BaseOptions();
  opt.evaluate_emissions = false;
  const auto b = RunMission("m", profile, {&without.trim, &without.engine, nullptr}, opt);
  ASSERT_TRUE(b.converged) << b.message;
  EXPECT_EQ(b.fuel_burn_kg, a.fuel_burn_kg);
  EXPECT_EQ(b.iterations, a.iterations);
  EXPECT_EQ(b.co2_kg, 0.0);
  EXPECT_TRUE(b.nox_kg.empty());
  EXPECT_EQ(without.emissions.Counters().requests, 0u);
  EXPECT_GT(with.emissions.Counters().requests, 0u);
  // Still required when emissions are evaluated.
  EXPECT_THROW(RunMission("m", profile, {&without.trim, &without.engine, nullptr}, BaseOptions()),
               ConfigError);
}

}  // namespace
}  // namespace hector::mission
