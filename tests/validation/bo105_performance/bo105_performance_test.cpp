// Performance charts of the Bo 105 on the real models (issue 14, methodology §7), in-process
// through the same ports as the mission loop (mission::RunPerformanceStudy):
//  - Vbr > Vbe at every mass and altitude; both rise with mass; Vbe rises with altitude; the
//    specific range at Vbr falls with mass;
//  - maximum level speed at maximum continuous power lies between Vbr and the search bound and
//    names its bound; the rate of climb at Vbe is positive and falls with mass;
//  - hover ceilings: IGE above OGE, both fall with mass and with temperature, the +-5 % hover
//    power sensitivities bracket the nominal ceiling; each names its bound.
// Vbr against altitude is a recorded deviation (tests/validation/expected_deviations.csv): the
// model's Vbr falls slightly with altitude where methodology §7 says it rises.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <future>
#include <cstdio>
#include <memory>

#include "expected_deviation.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/mission/performance.hpp"
#include "hector/trim/aircraft_loader.hpp"
#include "mission_job.hpp"

namespace hector {
namespace {

const std::string kRoot = HECTOR_SOURCE_DIR;

struct Models {
  std::shared_ptr<const trim::AircraftModel> aircraft;
  std::unique_ptr<ports::InProcessTrimPort> trim;
  std::unique_ptr<ports::InProcessEnginePort> engine;
};

Models Load() {
  Models m;
  auto a = trim::LoadAircraftModel(kRoot + "/data/aircraft/bo105.textproto");
  for (const auto& d : a.diagnostics) ADD_FAILURE() << d.ToString();
  auto e = engine::LoadEngineModel(kRoot + "/data/engines/allison-250-c20b.textproto");
  for (const auto& d : e.diagnostics) ADD_FAILURE() << d.ToString();
  if (!a.aircraft || !e.engine) return m;
  m.aircraft = std::make_shared<const trim::AircraftModel>(*a.aircraft);
  m.trim = job::MakeInProcessTrimPort(m.aircraft, v1::ModelRef{});
  m.engine = job::MakeInProcessEnginePort(std::make_shared<const engine::EngineModel>(*e.engine),
                                          v1::ModelRef{});
  return m;
}

mission::PerformanceStudyRequest Request(const trim::AircraftModel& a) {
  mission::PerformanceStudyRequest r;
  r.gross_masses_kg = {1900, 2200, 2500};
  r.altitudes_m = {0, 1500};
  for (double v = 20; v <= 130 + 1e-9; v += 10) r.speeds_kt.push_back(v);
  r.ceiling_isa_devs_K = {0, 20};
  r.ige_skid_height_m = a.hover_ige_skid_height_m;
  r.engine_count = a.power.engine_count;
  r.transmission_takeoff_per_engine_W = a.power.power_available_per_engine_W;
  r.transmission_mcp_per_engine_W = a.power.max_continuous_per_engine_W;
  r.concurrency = 1;
  return r;
}

/// Wall time spent in each kind of request (printed: where the study's time goes).
struct Timed {
  double seconds = 0.0;
  std::uint64_t requests = 0, points = 0;
};
template <class F>
auto Time(Timed& t, std::size_t points, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  auto r = f();
  t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++t.requests;
  t.points += points;
  return r;
}

class TimedTrim final : public mission::TrimPort {
 public:
  explicit TimedTrim(mission::TrimPort& p) : p_(p) {}
  std::future<std::vector<mission::TrimAnswer>> Submit(std::vector<mission::TrimQuery> q) override {
    const auto n = q.size();
    return Time(t, n, [&] { auto v = p_.Submit(std::move(q)).get(); std::promise<decltype(v)> pr; pr.set_value(std::move(v)); return pr.get_future(); });
  }
  mission::PortCounters counters() const override { return p_.counters(); }
  Timed t;

 private:
  mission::TrimPort& p_;
};

class TimedEngine final : public mission::EnginePort {
 public:
  explicit TimedEngine(mission::EnginePort& p) : p_(p) {}
  std::future<std::vector<mission::EngineAnswer>> Submit(std::vector<mission::EngineQuery> q) override {
    const auto n = q.size();
    return Time(points, n, [&] { auto v = p_.Submit(std::move(q)).get(); std::promise<decltype(v)> pr; pr.set_value(std::move(v)); return pr.get_future(); });
  }
  std::future<std::vector<mission::RatingAnswer>> SubmitRating(std::vector<mission::RatingQuery> q) override {
    const auto n = q.size();
    return Time(ratings, n, [&] { auto v = p_.SubmitRating(std::move(q)).get(); std::promise<decltype(v)> pr; pr.set_value(std::move(v)); return pr.get_future(); });
  }
  mission::PortCounters counters() const override { return p_.counters(); }
  Timed points, ratings;

 private:
  mission::EnginePort& p_;
};

const mission::PerformanceStudy& Study() {
  static const auto study = [] {
    auto m = Load();
    TimedTrim trim(*m.trim);
    TimedEngine engine(*m.engine);
    const auto t0 = std::chrono::steady_clock::now();
    auto s = mission::RunPerformanceStudy(trim, engine, Request(*m.aircraft));
    std::printf("study: %.2f s; trim %.2f s (%llu requests, %llu points), engine points %.2f s "
                "(%llu, %llu), ratings %.2f s (%llu, %llu)\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                trim.t.seconds, static_cast<unsigned long long>(trim.t.requests),
                static_cast<unsigned long long>(trim.t.points), engine.points.seconds,
                static_cast<unsigned long long>(engine.points.requests),
                static_cast<unsigned long long>(engine.points.points), engine.ratings.seconds,
                static_cast<unsigned long long>(engine.ratings.requests),
                static_cast<unsigned long long>(engine.ratings.points));
    return s;
  }();
  return study;
}

TEST(Bo105Performance, SpeedsRiseWithMassAndRangeFallsWithMass) {
  const auto& s = Study();
  ASSERT_EQ(s.curves.size(), 6u);
  std::printf("%7s %6s %7s %7s %8s %8s %-16s %8s %9s\n", "kg", "alt_m", "Vbe_kt", "Vbr_kt",
              "SR_km/kg", "Vmax_kt", "Vmax_bound", "RoC_m/s", "hover_kg/h");
  for (const auto& c : s.curves) {
    ASSERT_TRUE(c.vbe && c.vbr) << c.request.gross_mass_kg << " kg " << c.request.altitude_m << " m";
    std::printf("%7.0f %6.0f %7.2f %7.2f %8.4f %8.2f %-16s %8.2f %9.1f\n", c.request.gross_mass_kg,
                c.request.altitude_m, c.vbe->airspeed_kt, c.vbr->airspeed_kt, c.vbr->value,
                c.max_speed_kt.value_or(NAN), c.max_speed_limited_by.c_str(),
                c.max_rate_of_climb_m_per_s.value_or(NAN), c.hover_fuel_flow_kg_per_h.value_or(NAN));
    EXPECT_GT(c.vbr->airspeed_kt, c.vbe->airspeed_kt + 5.0);
    EXPECT_FALSE(c.vbe->at_grid_edge);
    EXPECT_FALSE(c.vbr->at_grid_edge);
  }
  for (std::size_t h = 0; h < 2; ++h) {
    for (std::size_t i = 1; i < 3; ++i) {
      const auto& light = s.curves[h * 3 + i - 1];
      const auto& heavy = s.curves[h * 3 + i];
      EXPECT_GT(heavy.vbe->airspeed_kt, light.vbe->airspeed_kt) << heavy.request.gross_mass_kg;
      EXPECT_GT(heavy.vbr->airspeed_kt, light.vbr->airspeed_kt) << heavy.request.gross_mass_kg;
      EXPECT_LT(heavy.vbr->value, light.vbr->value) << heavy.request.gross_mass_kg;
    }
  }
  double vbr_fall_kt = 0.0;  // the largest fall of Vbr from sea level to 1500 m
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(s.curves[3 + i].vbe->airspeed_kt, s.curves[i].vbe->airspeed_kt)
        << "Vbe rises with altitude at " << s.curves[i].request.gross_mass_kg << " kg";
    vbr_fall_kt = std::max(vbr_fall_kt, s.curves[i].vbr->airspeed_kt - s.curves[3 + i].vbr->airspeed_kt);
  }
  HECTOR_EXPECT_DEVIATION("Bo105Performance.VbrRisesWithAltitude", vbr_fall_kt, 0.0,
                          "largest fall of Vbr from 0 to 1500 m over 1900-2500 kg, kt");
}

TEST(Bo105Performance, MaxLevelSpeedAndClimbAtMaxContinuousPower) {
  const auto& s = Study();
  for (const auto& c : s.curves) {
    const auto where = std::to_string(c.request.gross_mass_kg) + " kg " + std::to_string(c.request.altitude_m) + " m";
    ASSERT_TRUE(c.max_speed_kt) << where << ": " << c.max_speed_reason;
    EXPECT_GT(*c.max_speed_kt, c.vbr->airspeed_kt) << where;
    EXPECT_NE(c.max_speed_limited_by, "search-bound") << where;
    EXPECT_FALSE(c.max_speed_limited_by.empty()) << where;
    ASSERT_TRUE(c.max_rate_of_climb_m_per_s) << where << ": " << c.rate_of_climb_reason;
    EXPECT_GT(*c.max_rate_of_climb_m_per_s, 0.5) << where;
    EXPECT_LT(*c.max_rate_of_climb_m_per_s, 20.0) << where;
  }
  for (std::size_t h = 0; h < 2; ++h) {
    for (std::size_t i = 1; i < 3; ++i) {
      EXPECT_LT(*s.curves[h * 3 + i].max_rate_of_climb_m_per_s,
                *s.curves[h * 3 + i - 1].max_rate_of_climb_m_per_s);
    }
  }
}

TEST(Bo105Performance, HoverCeilings) {
  const auto& s = Study();
  ASSERT_EQ(s.ceilings.size(), 6u);
  std::printf("%7s %6s %8s %-14s %8s %-14s %9s %9s\n", "kg", "ISA+K", "OGE_m", "OGE_bound",
              "IGE_m", "IGE_bound", "OGE-5%P", "OGE+5%P");
  for (const auto& c : s.ceilings) {
    const auto where = std::to_string(c.request.gross_mass_kg) + " kg ISA+" + std::to_string(c.request.isa_dev_K);
    std::printf("%7.0f %6.0f %8.0f %-14s %8.0f %-14s %9.0f %9.0f\n", c.request.gross_mass_kg,
                c.request.isa_dev_K, c.oge.altitude_m.value_or(NAN), c.oge.limited_by.c_str(),
                c.ige.altitude_m.value_or(NAN), c.ige.limited_by.c_str(),
                c.oge_power_minus5.altitude_m.value_or(NAN), c.oge_power_plus5.altitude_m.value_or(NAN));
    for (const auto* v : {&c.oge, &c.ige}) {
      if (!v->reason.empty()) std::printf("        %s: %s\n", v == &c.oge ? "OGE" : "IGE", v->reason.c_str());
    }
    ASSERT_TRUE(c.oge.altitude_m && c.ige.altitude_m) << where << ": " << c.oge.reason << " / " << c.ige.reason;
    EXPECT_GT(*c.ige.altitude_m, *c.oge.altitude_m) << where;
    EXPECT_NE(c.oge.limited_by, "search-bound") << where;
    ASSERT_TRUE(c.oge_power_minus5.altitude_m && c.oge_power_plus5.altitude_m) << where;
    EXPECT_GT(*c.oge_power_minus5.altitude_m, *c.oge.altitude_m) << where;
    EXPECT_LT(*c.oge_power_plus5.altitude_m, *c.oge.altitude_m) << where;
  }
  for (std::size_t d = 0; d < 2; ++d) {
    for (std::size_t i = 1; i < 3; ++i) {
      EXPECT_LT(*s.ceilings[d * 3 + i].oge.altitude_m, *s.ceilings[d * 3 + i - 1].oge.altitude_m);
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(*s.ceilings[3 + i].oge.altitude_m, *s.ceilings[i].oge.altitude_m) << "hotter is lower";
  }
}

}  // namespace
}  // namespace hector
