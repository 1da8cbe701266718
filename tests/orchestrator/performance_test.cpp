// The performance curve's searches (issue 14) against fake ports with an analytic power curve
// P(V) = a/V + b + c V^3 (total, split over two engines) and an engine Wf = w0 + k P (one engine),
// so the aircraft fuel flow is Wf(V) = 2 w0 + k P(V):
//  - Vbe (minimum fuel flow) = (a / 3c)^(1/4) in closed form;
//  - Vbr (maximum V/Wf): with w0 = b = 0, (a / c)^(1/4) in closed form; with w0 > 0 the tangent
//    condition dWf/dV = Wf/V holds at the answer (checked by differences of the same model);
//  - infeasible points (power above available) are kept with their reason and never chosen.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <future>

#include "hector/common/isa.hpp"
#include "hector/common/units.hpp"
#include "hector/mission/performance.hpp"

namespace hector::mission {
namespace {

struct Curve {
  double a = 4.0e7;   // W m/s: induced-like
  double b = 0.0;     // W
  double c = 14.4;    // W s^3/m^3: parasite-like (Vbe 60 kt, Vbr 79 kt)
  double w0 = 0.0;    // kg/s per engine
  double k = 8.0e-8;  // kg/J
  double available_W = 1e12;
  // Power available (power limits): engine rating per engine E0 (1 - h / 10 km) (no ram); the
  // climb costs m g Vc exactly; hover power Ph0 (1 + h / 5 km) OGE, x 0.9 in ground effect.
  double engine_rating_W = 1.1e6;
  double hover_W = 2.5e5;
  double mtow_kg = 1e9;  // the trim flags points above it (trim flag bit 0)
  double P(double v) const { return a / std::max(v, 1.0) + b + c * v * v * v; }
  double EngineRating(double h) const { return engine_rating_W * (1.0 - h / 1.0e4); }
  double Hover(double h, bool ige) const { return hover_W * (1.0 + h / 5.0e3) * (ige ? 0.9 : 1.0); }
};

class FakeTrim final : public TrimPort {
 public:
  explicit FakeTrim(const Curve& c) : c_(c) {}
  std::future<std::vector<TrimAnswer>> Submit(std::vector<TrimQuery> q) override {
    std::vector<TrimAnswer> out;
    for (const auto& x : q) {
      TrimAnswer t;
      t.ok = t.converged = true;
      t.total_power_W = x.airspeed_m_per_s == 0.0
                            ? c_.Hover(x.altitude_m, x.height_agl_m >= 0.0)
                            : c_.P(x.airspeed_m_per_s) + x.gross_mass_kg * isa::kGravity_m_per_s2 * x.climb_rate_m_per_s;
      t.engine_power_W = {t.total_power_W / 2, t.total_power_W / 2};
      t.power_available_W = c_.available_W;
      t.power_margin_W = c_.available_W - t.total_power_W;
      if (x.gross_mass_kg > c_.mtow_kg) t.flags |= trim_flags::kAboveMaxTakeoffMass;
      out.push_back(t);
    }
    ++requests_;
    std::promise<std::vector<TrimAnswer>> p;
    p.set_value(out);
    return p.get_future();
  }
  PortCounters counters() const override { return {requests_, 0, 1}; }

 private:
  Curve c_;
  std::uint64_t requests_ = 0;
};

class FakeEngine final : public EnginePort {
 public:
  explicit FakeEngine(const Curve& c) : c_(c) {}
  std::future<std::vector<EngineAnswer>> Submit(std::vector<EngineQuery> q) override {
    std::vector<EngineAnswer> out;
    for (const auto& x : q) {
      EngineAnswer e;
      e.ok = e.converged = true;
      e.fuel_flow_kg_per_s = c_.w0 + c_.k * x.shaft_power_W;
      out.push_back(e);
    }
    std::promise<std::vector<EngineAnswer>> p;
    p.set_value(out);
    return p.get_future();
  }
  std::future<std::vector<RatingAnswer>> SubmitRating(std::vector<RatingQuery> q) override {
    std::vector<RatingAnswer> out;
    for (const auto& x : q) {
      RatingAnswer a;
      a.ok = true;
      a.shaft_power_W = c_.EngineRating(x.altitude_m) * (x.rating == "take-off" ? 1.0 : 0.9);
      a.limiting = "tot";
      out.push_back(a);
    }
    std::promise<std::vector<RatingAnswer>> p;
    p.set_value(out);
    return p.get_future();
  }
  PortCounters counters() const override { return {}; }

 private:
  Curve c_;
};

PerformanceCurveRequest Grid(double lo_kt, double step_kt, double hi_kt) {
  PerformanceCurveRequest r;
  r.gross_mass_kg = 2300;
  for (double v = lo_kt; v <= hi_kt + 1e-9; v += step_kt) r.speeds_kt.push_back(v);
  r.search_tolerance_kt = 1e-3;
  r.max_search_evaluations = 80;
  return r;
}

constexpr double kKt = units::kMetresPerSecondPerKnot;

TEST(PerformanceCurve, VbeAndVbrMatchTheirClosedForms) {
  Curve c;
  FakeTrim t(c);
  FakeEngine e(c);
  const auto r = EvaluatePerformanceCurve(t, e, 2, Grid(20, 10, 140));
  ASSERT_TRUE(r.vbe && r.vbr);
  const double vbe = std::pow(c.a / (3 * c.c), 0.25) / kKt;
  const double vbr = std::pow(c.a / c.c, 0.25) / kKt;
  EXPECT_NEAR(r.vbe->airspeed_kt, vbe, 2e-3) << "closed form " << vbe;
  EXPECT_NEAR(r.vbr->airspeed_kt, vbr, 2e-3) << "closed form " << vbr;
  EXPECT_GT(r.vbr->airspeed_kt, r.vbe->airspeed_kt);
  EXPECT_FALSE(r.vbe->at_grid_edge);
  EXPECT_GT(r.vbe->evaluations, 0);
  // Reported values are the model's at the speeds found.
  EXPECT_NEAR(r.vbe->value, 3600 * c.k * c.P(r.vbe->airspeed_kt * kKt), 1e-9);
  ASSERT_TRUE(r.hover_fuel_flow_kg_per_h);
  EXPECT_NEAR(*r.hover_fuel_flow_kg_per_h, 3600 * c.k * c.Hover(0.0, false), 1e-6);
}

// The grid ends below Vbr (79 kt): the search steps on past the grid's last speed to a bracket.
TEST(PerformanceCurve, VbrAboveTheGridIsFoundBySteppingOn) {
  Curve c;
  FakeTrim t(c);
  FakeEngine e(c);
  const auto r = EvaluatePerformanceCurve(t, e, 2, Grid(20, 10, 60));
  ASSERT_TRUE(r.vbr);
  const double vbr = std::pow(c.a / c.c, 0.25) / kKt;
  EXPECT_NEAR(r.vbr->airspeed_kt, vbr, 2e-3);
  EXPECT_FALSE(r.vbr->at_grid_edge);
  EXPECT_EQ(r.points.size(), 5u);  // the grid itself is unchanged
}

TEST(PerformanceCurve, VbrSatisfiesTheTangentConditionWithAFuelOffset) {
  Curve c;
  c.w0 = 0.004;  // idle-like fuel per engine: Vbr moves up
  FakeTrim t(c);
  FakeEngine e(c);
  const auto r = EvaluatePerformanceCurve(t, e, 2, Grid(20, 10, 150));
  ASSERT_TRUE(r.vbr);
  auto wf = [&](double kt) { return 2 * c.w0 + c.k * c.P(kt * kKt); };  // kg/s
  const double v = r.vbr->airspeed_kt, h = 1e-3;
  const double slope = (wf(v + h) - wf(v - h)) / (2 * h);
  EXPECT_NEAR(slope, wf(v) / v, 1e-3 * wf(v) / v) << "dWf/dV = Wf/V at Vbr " << v;
  EXPECT_GT(v, std::pow(c.a / c.c, 0.25) / kKt);  // the offset moves Vbr up
}

TEST(PerformanceCurve, InfeasiblePointsAreKeptWithTheirReasonAndNeverChosen) {
  Curve c;
  c.available_W = c.P(100 * kKt);  // the points above 100 kt (and the slowest) fail
  FakeTrim t(c);
  FakeEngine e(c);
  const auto r = EvaluatePerformanceCurve(t, e, 2, Grid(20, 10, 140));
  int infeasible = 0;
  for (const auto& p : r.points) {
    if (!p.feasible) {
      ++infeasible;
      EXPECT_NE(p.reason.find("power required above power available"), std::string::npos) << p.reason;
      EXPECT_GT(p.fuel_flow_kg_per_h, 0.0);  // the number is kept
    }
  }
  EXPECT_GT(infeasible, 0);
  ASSERT_TRUE(r.vbr);
  EXPECT_LE(c.P(r.vbr->airspeed_kt * kKt), c.available_W);
}

// Root of f on [lo, hi] by bisection (the test's own closed-form stand-in).
double Root(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (f(lo) > 0) == (f(m) > 0) ? lo = m : hi = m;
  }
  return 0.5 * (lo + hi);
}

TEST(PerformanceCurve, MaxLevelSpeedAndClimbAtMaxContinuousPower) {
  Curve c;
  FakeTrim t(c);
  FakeEngine e(c);
  auto r = Grid(20, 10, 70);  // the maximum speeds (~80 kt) lie above the grid: the search steps on
  r.power_limits = true;
  for (double transmission_W : {1.0e12, 0.95e6}) {  // engine-bound, then transmission-bound
    r.transmission_mcp_per_engine_W = transmission_W;
    const auto curve = EvaluatePerformanceCurve(t, e, 2, r);
    const double available = 2 * std::min(transmission_W, 0.9 * c.engine_rating_W);
    const double v_max =
        Root([&](double v) { return c.P(v) - available; }, 32.0, 200.0) / kKt;  // above Vbe
    ASSERT_TRUE(curve.max_speed_kt) << curve.max_speed_reason;
    EXPECT_NEAR(*curve.max_speed_kt, v_max, r.search_tolerance_kt) << transmission_W;
    EXPECT_EQ(curve.max_speed_limited_by, transmission_W < 1e12 ? "transmission" : "engine:tot");
    ASSERT_TRUE(curve.vbe && curve.max_rate_of_climb_m_per_s) << curve.rate_of_climb_reason;
    const double roc = (available - c.P(curve.vbe->airspeed_kt * kKt)) / (r.gross_mass_kg * isa::kGravity_m_per_s2);
    EXPECT_NEAR(*curve.max_rate_of_climb_m_per_s, roc, 1e-3) << transmission_W;
  }
}

TEST(HoverCeiling, OgeAndIgeAtTheCrossingOfRequiredAndAvailable) {
  Curve c;
  c.engine_rating_W = 3.0e5;  // below the 2e5 W transmission limit above 3333 m
  FakeTrim t(c);
  FakeEngine e(c);
  PerformanceStudyRequest s;
  s.engine_count = 2;
  s.transmission_takeoff_per_engine_W = 2.0e5;  // binds low down; the engine binds higher up
  HoverCeilingRequest r;
  r.gross_mass_kg = 2300;
  r.tolerance_m = 0.01;
  r.max_evaluations = 100;
  const auto h = EvaluateHoverCeiling(t, e, s, r);
  auto available = [&](double alt) { return 2 * std::min(2.0e5, c.EngineRating(alt)); };
  auto ceiling = [&](double scale, bool ige) {
    return Root([&](double alt) { return available(alt) - scale * c.Hover(alt, ige); }, 0, 8000);
  };
  ASSERT_TRUE(h.oge.altitude_m && h.ige.altitude_m) << h.oge.reason << h.ige.reason;
  EXPECT_NEAR(*h.oge.altitude_m, ceiling(1.0, false), 0.05);
  EXPECT_NEAR(*h.ige.altitude_m, ceiling(1.0, true), 0.05);
  EXPECT_GT(*h.ige.altitude_m, *h.oge.altitude_m);
  ASSERT_TRUE(h.oge_power_minus5.altitude_m && h.oge_power_plus5.altitude_m);
  EXPECT_NEAR(*h.oge_power_minus5.altitude_m, ceiling(0.95, false), 0.05);
  EXPECT_NEAR(*h.oge_power_plus5.altitude_m, ceiling(1.05, false), 0.05);
  // Which bound: the OGE crossing is where the engine has lapsed below the transmission limit.
  const double crossover = 1.0e4 * (1.0 - 2.0e5 / c.engine_rating_W);
  EXPECT_EQ(h.limited_by, *h.oge.altitude_m > crossover ? "engine:tot" : "transmission");
  EXPECT_EQ(h.ige.limited_by, *h.ige.altitude_m > crossover ? "engine:tot" : "transmission");
  EXPECT_NE(h.limited_by, h.ige.limited_by);  // 3000 m transmission-bound, 3571 m engine-bound
  // Too heavy to hover at sea level: no ceiling, with the reason.
  Curve heavy = c;
  heavy.hover_W = 5.0e5;
  FakeTrim th(heavy);
  const auto none = EvaluateHoverCeiling(th, e, s, r);
  EXPECT_FALSE(none.oge.altitude_m);
  EXPECT_NE(none.oge.reason.find("above the power available"), std::string::npos) << none.oge.reason;
}

// Above MTOW every point is flagged: kept with the reason, and neither a maximum speed, a climb nor
// a ceiling is computed from flagged trims.
TEST(PerformanceCurve, AboveMtowNothingIsDerivedFromFlaggedTrims) {
  Curve c;
  c.mtow_kg = 2000;
  FakeTrim t(c);
  FakeEngine e(c);
  auto r = Grid(20, 10, 70);
  r.power_limits = true;
  const auto curve = EvaluatePerformanceCurve(t, e, 2, r);
  EXPECT_FALSE(curve.vbe || curve.vbr || curve.max_speed_kt || curve.max_rate_of_climb_m_per_s);
  EXPECT_NE(curve.max_speed_reason.find("above MTOW"), std::string::npos) << curve.max_speed_reason;
  for (const auto& p : curve.points) EXPECT_EQ(p.reason, "trim flags 1 (above MTOW)");
  PerformanceStudyRequest s;
  s.engine_count = 2;
  HoverCeilingRequest h;
  h.gross_mass_kg = 2300;
  const auto ceiling = EvaluateHoverCeiling(t, e, s, h);
  EXPECT_FALSE(ceiling.oge.altitude_m || ceiling.ige.altitude_m);
  EXPECT_NE(ceiling.oge.reason.find("above MTOW"), std::string::npos) << ceiling.oge.reason;
}

TEST(GoldenMaximum, FindsAParabolaVertexAndCountsEvaluations) {
  const auto g = GoldenMaximum([](double x) -> std::optional<double> { return -(x - 1.3) * (x - 1.3); },
                               0.0, 4.0, 1e-6, 100);
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.x, 1.3, 1e-6);
  EXPECT_LE(g.evaluations, 100);
}

}  // namespace
}  // namespace hector::mission
