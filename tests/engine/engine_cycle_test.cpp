// Engine cycle (issue 6): combustor mass and energy balance, shaft work balances recomputed from
// the converged stations with the public gas-property functions, design point -> off-design at
// the design power returns the design point, limits flagged with their margins, the resolved model
// text and the document diagnostics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "hector/common/errors.hpp"
#include "hector/common/sha256.hpp"
#include "hector/common/units.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/engine/gas_properties.hpp"
#include "hector/engine/off_design.hpp"

namespace hector::engine {
namespace {

const EngineModel& C20b() {
  static const EngineModel m = [] {
    auto loaded = LoadEngineModel(HECTOR_C20B_FILE);
    for (const auto& d : loaded.diagnostics) ADD_FAILURE() << d.ToString();
    if (!loaded.engine) throw std::runtime_error("C20B does not load");
    return *loaded.engine;
  }();
  return m;
}

const EngineModel& Pycycle() {
  static const EngineModel m = [] {
    auto loaded = LoadEngineModel(HECTOR_PYCYCLE_FILE);
    for (const auto& d : loaded.diagnostics) ADD_FAILURE() << d.ToString();
    if (!loaded.engine) throw std::runtime_error("pyCycle case does not load");
    return *loaded.engine;
  }();
  return m;
}

constexpr double kDatum_K = 288.15;

double Sensible(double t_K, double far) {
  return Enthalpy_J_per_kg(t_K, far) - Enthalpy_J_per_kg(kDatum_K, far);
}

// Converged points of the C20B at several powers and ambient states.
std::vector<EngineResult> C20bPoints() {
  const auto& m = C20b();
  std::vector<EngineResult> out;
  for (double frac : {1.0, 0.7, 0.4, 0.15}) {
    for (AmbientCondition a : {AmbientCondition{0, 0, 0}, AmbientCondition{1500, 0.15, 20}}) {
      auto r = SolveOffDesign(m, a, frac * m.references.shaft_power_W);
      EXPECT_TRUE(r.converged()) << frac << " " << a.altitude_m << ": " << r.summary.BriefReport();
      if (r.converged()) out.push_back(r);
    }
  }
  return out;
}

TEST(EngineCycle, CombustorMassAndEnergyBalanceClose) {
  const auto& m = C20b();
  const double lhv = m.definition.combustor.lhv_J_per_kg;
  for (const auto& r : C20bPoints()) {
    const auto& s = r.state;
    // Mass: liner air + bypass + handling bleed (overboard) = inlet flow; products + bypass = GG
    // rotor flow.
    EXPECT_NEAR(s.w_liner_kg_per_s + s.w_bypass_kg_per_s + s.w_bleed_kg_per_s, s.w2_kg_per_s,
                1e-12);
    EXPECT_NEAR(s.w_bleed_kg_per_s, s.bleed_fraction * s.w2_kg_per_s, 1e-15);
    EXPECT_NEAR(s.w_liner_kg_per_s + s.fuel_flow_kg_per_s + s.w_bypass_kg_per_s, s.w41_kg_per_s,
                1e-12);
    EXPECT_NEAR(s.far4, s.fuel_flow_kg_per_s / s.w_liner_kg_per_s, 1e-15);
    // Energy on sensible enthalpies (datum 288.15 K, fuel at the datum):
    // W_air hs(T3) + eta_b Wf LHV = (W_air + Wf) hs(T4, FAR).
    const double in = s.w_liner_kg_per_s * Sensible(s.tt3_K, 0.0) +
                      s.combustion_efficiency * s.fuel_flow_kg_per_s * lhv;
    const double out = (s.w_liner_kg_per_s + s.fuel_flow_kg_per_s) * Sensible(s.tt4_K, s.far4);
    EXPECT_NEAR(out / in, 1.0, 1e-9);
    // Re-entry mixing before the GG rotor conserves total enthalpy.
    const double h_mix = s.w41_kg_per_s * Enthalpy_J_per_kg(s.tt41_K, s.far41);
    const double h_parts =
        (s.w_liner_kg_per_s + s.fuel_flow_kg_per_s) * Enthalpy_J_per_kg(s.tt4_K, s.far4) +
        s.w_bypass_kg_per_s * Enthalpy_J_per_kg(s.tt3_K, 0.0);
    EXPECT_NEAR(h_mix / h_parts, 1.0, 1e-9);
    // eta_b of the loading model at the design point and >= its floor everywhere.
    EXPECT_GE(s.combustion_efficiency, m.definition.combustor.min_efficiency);
    EXPECT_LE(s.combustion_efficiency, 1.0);
  }
}

TEST(EngineCycle, ShaftWorkBalancesHoldAtEveryConvergedPoint) {
  const auto& m = C20b();
  const auto& d = m.definition;
  int bleeding = 0;
  for (const auto& r : C20bPoints()) {
    const auto& s = r.state;
    // The axial stage passes W2, the centrifugal W2 minus the handling bleed taken between them:
    // axial specific work from its PR and efficiency (isentropic step), the centrifugal's is the
    // rest of h(T3) - h(T2).
    const auto& ax = s.components[0];
    const auto is = IsentropicTemperature(s.tt2_K, 0.0, ax.pressure_ratio);
    ASSERT_TRUE(is.converged());
    const double h2 = Enthalpy_J_per_kg(s.tt2_K, 0.0);
    const double dh_axial = (Enthalpy_J_per_kg(is.t_K, 0.0) - h2) / ax.efficiency;
    const double dh_total = Enthalpy_J_per_kg(s.tt3_K, 0.0) - h2;
    const double w_c = s.w2_kg_per_s * dh_axial +
                       (s.w2_kg_per_s - s.w_bleed_kg_per_s) * (dh_total - dh_axial);
    const double w_t = s.w41_kg_per_s * (Enthalpy_J_per_kg(s.tt41_K, s.far41) -
                                          Enthalpy_J_per_kg(s.tt45_K, s.far41));
    EXPECT_NEAR(w_t * d.gg_mechanical_efficiency / w_c, 1.0, 1e-8) << s.shaft_power_W;
    // PT: output-shaft power = W45 [h(T45) - h(T5)] x gearbox efficiency.
    const double w_pt = s.w45_kg_per_s * (Enthalpy_J_per_kg(s.tt45_K, s.far45) -
                                           Enthalpy_J_per_kg(s.tt5_K, s.far45));
    EXPECT_NEAR(w_pt * d.gearbox_efficiency / s.shaft_power_W, 1.0, 1e-9);
    // Pressure chain: OPR = product of the compressor PRs x interstage duct.
    ASSERT_EQ(s.components.size(), 4u);
    EXPECT_NEAR(s.opr, s.components[0].pressure_ratio * s.components[1].pressure_ratio *
                           (1.0 - d.interstage_duct_loss_fraction),
                1e-12 * s.opr);
    // Exhaust flow through the design area equals the PT flow.
    EXPECT_NEAR(s.exhaust_flow_kg_per_s / s.w45_kg_per_s, 1.0, 1e-8);
    if (s.bleed_fraction > 0.0) ++bleeding;
  }
  EXPECT_GT(bleeding, 0) << "some points must exercise the handling bleed";
}

TEST(EngineCycle, IsentropicCompressionAndExpansionStepsRoundTrip) {
  // The element chain uses the entropy function: an ideal compression by the OPR followed by an
  // ideal expansion by the same ratio returns to the start temperature.
  for (double t : {250.0, 288.15, 320.0}) {
    auto up = IsentropicTemperature(t, 0.0, 7.1);
    ASSERT_TRUE(up.converged());
    auto down = IsentropicTemperature(up.t_K, 0.0, 1.0 / 7.1);
    ASSERT_TRUE(down.converged());
    EXPECT_NEAR(down.t_K, t, 1e-9 * t);
  }
}

TEST(EngineCycle, OffDesignAtDesignPowerReturnsTheDesignPoint) {
  for (const EngineModel* m : {&C20b(), &Pycycle()}) {
    const auto& dp = m->design;
    // From a perturbed start (5 % on every unknown) and from a converged part-power point.
    std::vector<double> perturbed = m->design_unknowns;
    for (auto& x : perturbed) x *= 1.05;
    auto part = SolveOffDesign(*m, m->definition.design_ambient, 0.6 * m->references.shaft_power_W);
    ASSERT_TRUE(part.converged()) << part.summary.BriefReport();
    for (const auto& warm : {perturbed, part.unknowns}) {
      auto r = SolveOffDesign(*m, m->definition.design_ambient, m->references.shaft_power_W, {},
                              warm);
      ASSERT_TRUE(r.converged()) << m->definition.name << ": " << r.summary.BriefReport();
      EXPECT_GT(r.summary.iterations, 0);
      const auto& s = r.state;
      EXPECT_NEAR(s.fuel_flow_kg_per_s / dp.fuel_flow_kg_per_s, 1.0, 1e-7);
      EXPECT_NEAR(s.w2_kg_per_s / dp.w2_kg_per_s, 1.0, 1e-7);
      EXPECT_NEAR(s.tt4_K / dp.tt4_K, 1.0, 1e-7);
      EXPECT_NEAR(s.tt45_K / dp.tt45_K, 1.0, 1e-7);
      EXPECT_NEAR(s.opr / dp.opr, 1.0, 1e-7);
      EXPECT_NEAR(s.n1_rpm / m->definition.n1_design_rpm, 1.0, 1e-7);
      for (std::size_t i = 0; i < r.unknowns.size(); ++i) {
        EXPECT_NEAR(r.unknowns[i], m->design_unknowns[i], 1e-6) << i;
      }
    }
  }
}

TEST(EngineCycle, WarmStartConvergesInFewerIterationsThanCold) {
  const auto& m = C20b();
  auto a = SolveOffDesign(m, {0, 0, 0}, 200e3);
  ASSERT_TRUE(a.converged());
  auto cold = SolveOffDesign(m, {0, 0, 0}, 190e3);
  auto warm = SolveOffDesign(m, {0, 0, 0}, 190e3, {}, a.unknowns);
  ASSERT_TRUE(cold.converged());
  ASSERT_TRUE(warm.converged());
  EXPECT_LT(warm.summary.iterations, cold.summary.iterations);
  EXPECT_NEAR(warm.state.fuel_flow_kg_per_s / cold.state.fuel_flow_kg_per_s, 1.0, 1e-8);
}

TEST(EngineCycle, LimitsComeBackFlaggedWithMargins) {
  // The C20B's model design TOT (T45) is above the 1083 K red line by less than the 100 K
  // threshold, so the real red line is used and the design point is flagged.
  const auto& base = C20b();
  EXPECT_FALSE(base.tot_limit_relative);
  EXPECT_DOUBLE_EQ(base.tot_limit_K, base.definition.limits.tot_max_K);
  auto dp = SolveOffDesign(base, {0, 0, 0}, base.references.shaft_power_W);
  ASSERT_TRUE(dp.converged());
  EXPECT_TRUE(dp.flags & kFlagTotLimit) << dp.reasons;
  EXPECT_NEAR(dp.margins.tot_K, base.tot_limit_K - dp.state.tt45_K, 1e-9);
  EXPECT_LT(dp.margins.tot_K, 0.0);
  // A part-power point is inside every limit: no limit flag, positive margins.
  auto part = SolveOffDesign(base, {0, 0, 0}, 0.6 * base.references.shaft_power_W);
  ASSERT_TRUE(part.converged());
  EXPECT_EQ(part.flags & (kFlagTetLimit | kFlagTotLimit | kFlagN1Limit | kFlagTorqueLimit), 0u)
      << part.reasons;
  EXPECT_GT(part.margins.tot_K, 0.0);
  EXPECT_GT(part.margins.t4_K, 0.0);
  EXPECT_GT(part.margins.n1_pct, 0.0);
  EXPECT_GT(part.margins.torque_N_m, 0.0);
  // Tighter limits on a copy: each flag fires and the margin is limit minus value.
  EngineModel m = base;
  m.definition.limits.t4_max_K = part.state.tt4_K - 10.0;
  m.definition.limits.n1_max_pct = 100.0 * part.state.n1_rpm / m.definition.n1_design_rpm - 1.0;
  m.definition.limits.torque_max_N_m = part.torque_N_m - 5.0;
  m.definition.limits.surge_margin_min = 0.99;
  m.tot_limit_K = part.state.tt45_K - 3.0;
  EngineResult r = part;
  AssessLimits(m, &r);
  EXPECT_TRUE(r.flags & kFlagTetLimit);
  EXPECT_TRUE(r.flags & kFlagTotLimit);
  EXPECT_TRUE(r.flags & kFlagN1Limit);
  EXPECT_TRUE(r.flags & kFlagTorqueLimit);
  EXPECT_TRUE(r.flags & kFlagSurgeMargin);
  EXPECT_NEAR(r.margins.t4_K, -10.0, 1e-9);
  EXPECT_NEAR(r.margins.tot_K, -3.0, 1e-9);
  EXPECT_NEAR(r.margins.n1_pct, -1.0, 1e-9);
  EXPECT_NEAR(r.margins.torque_N_m, -5.0, 1e-9);
}

TEST(EngineCycle, PowerAvailableStopsAtALimit) {
  const auto& m = C20b();
  auto pa = SolvePowerAvailable(m, {0, 0, 0});
  ASSERT_TRUE(pa.converged()) << pa.summary.BriefReport();
  const auto& s = pa.point.state;
  const double n1_pct = 100.0 * s.n1_rpm / m.definition.n1_design_rpm;
  // At the limit that binds, the others inside.
  if (pa.limiting == "tot") {
    EXPECT_NEAR(s.tt45_K, m.tot_limit_K, 1e-3);
    EXPECT_LE(n1_pct, m.definition.limits.n1_max_pct + 1e-6);
  } else if (pa.limiting == "n1") {
    EXPECT_NEAR(n1_pct, m.definition.limits.n1_max_pct, 1e-4);
    EXPECT_LE(s.tt45_K, m.tot_limit_K + 1e-6);
  } else {
    EXPECT_EQ(pa.limiting, "tet");
  }
  // The design TOT is above the red line, so less than the design power is available at SLS.
  EXPECT_LT(pa.shaft_power_W, m.references.shaft_power_W);
  EXPECT_NEAR(pa.point.state.shaft_power_W, pa.shaft_power_W, 1e-6 * pa.shaft_power_W);
}

// Ratings (issue 14: power available for the charts): maximum continuous below take-off (its TOT
// is 31 K lower), each at the limit it names; the torque limit binds exactly at torque x omega
// when the temperature limits are lifted; power available lapses with altitude and temperature.
TEST(EngineRatings, MaxContinuousIsBelowTakeOffAndEachStopsAtItsLimit) {
  const auto& m = C20b();
  std::string why;
  const auto to = LimitsForRating(m, "take-off", &why);
  const auto mcp = LimitsForRating(m, "max-continuous", &why);
  ASSERT_TRUE(to && mcp) << why;
  EXPECT_FALSE(m.tot_limit_relative);  // design TOT within 100 K of the red line: real limits
  EXPECT_DOUBLE_EQ(to->tot_K, 1083.15);
  EXPECT_DOUBLE_EQ(mcp->tot_K, 1052.15);
  const auto pto = SolvePowerAvailable(m, {0, 0, 0}, *to);
  const auto pmcp = SolvePowerAvailable(m, {0, 0, 0}, *mcp);
  ASSERT_TRUE(pto.converged() && pmcp.converged()) << pto.summary.message << pmcp.summary.message;
  EXPECT_LT(pmcp.shaft_power_W, pto.shaft_power_W);
  for (const auto* p : {&pto, &pmcp}) {
    const auto& lim = p == &pto ? *to : *mcp;
    if (p->limiting == "tot") {
      EXPECT_NEAR(p->point.state.tt45_K, lim.tot_K, 1e-3);
    }
    EXPECT_LE(p->point.state.tt45_K, lim.tot_K + 1e-3);
  }
  // Lapse: less power at 2000 m and at ISA+20.
  const auto high = SolvePowerAvailable(m, {2000, 0, 0}, *to);
  const auto hot = SolvePowerAvailable(m, {0, 0, 20}, *to);
  ASSERT_TRUE(high.converged() && hot.converged());
  EXPECT_LT(high.shaft_power_W, pto.shaft_power_W);
  EXPECT_LT(hot.shaft_power_W, pto.shaft_power_W);
  EXPECT_FALSE(LimitsForRating(m, "emergency", &why));
  EXPECT_NE(why.find("take-off, max-continuous"), std::string::npos) << why;
}

TEST(EngineRatings, TorqueLimitBindsAtTorqueTimesShaftSpeed) {
  const auto& m = C20b();
  auto lim = DefaultRatingLimits(m);
  lim.tot_K = lim.t4_K = lim.n1_pct = std::numeric_limits<double>::infinity();
  lim.torque_N_m = 400.0;  // 252 kW at 6,016 rpm: inside the map
  const auto p = SolvePowerAvailable(m, {0, 0, 0}, lim);
  ASSERT_TRUE(p.converged()) << p.summary.message;
  EXPECT_EQ(p.limiting, "torque");
  const double omega = 2.0 * 3.14159265358979323846 * m.definition.output_shaft_rpm / 60.0;
  EXPECT_NEAR(p.shaft_power_W, 400.0 * omega, 1e-4 * 400.0 * omega);
}

TEST(HandlingBleed, ScheduleIsOpenBelowAndClosedAboveItsCorrectedSpeeds) {
  const HandlingBleedSpec b{0.25, 0.80, 0.92};
  EXPECT_DOUBLE_EQ(HandlingBleedFraction(b, 0.50), 0.25);
  EXPECT_DOUBLE_EQ(HandlingBleedFraction(b, 0.80), 0.25);
  EXPECT_DOUBLE_EQ(HandlingBleedFraction(b, 0.92), 0.0);
  EXPECT_DOUBLE_EQ(HandlingBleedFraction(b, 1.00), 0.0);
  EXPECT_NEAR(HandlingBleedFraction(b, 0.86), 0.125, 1e-15);  // the ramp's middle
  // Continuous (and with zero slope) at both ends; non-increasing in between.
  EXPECT_NEAR(HandlingBleedFraction(b, 0.80 + 1e-7), 0.25, 1e-10);
  EXPECT_NEAR(HandlingBleedFraction(b, 0.92 - 1e-7), 0.0, 1e-10);
  double previous = 0.25;
  for (double n = 0.80; n <= 0.92; n += 0.001) {
    const double f = HandlingBleedFraction(b, n);
    EXPECT_LE(f, previous + 1e-15) << n;
    EXPECT_LE(previous - f, 0.25 * 1.5 * 0.001 / 0.12 + 1e-12) << n;  // slope <= 1.5 max/span
    previous = f;
  }
  EXPECT_DOUBLE_EQ(HandlingBleedFraction(HandlingBleedSpec{}, 0.5), 0.0);  // no valve
}

TEST(HandlingBleed, ClosedAtTheDesignPointWhichIsUnchanged) {
  const auto& m = C20b();
  ASSERT_TRUE(m.definition.handling_bleed.present());
  EXPECT_LE(m.definition.handling_bleed.closed_speed, 1.0);
  EXPECT_EQ(m.design.bleed_fraction, 0.0);
  EXPECT_EQ(m.design.w_bleed_kg_per_s, 0.0);
  // The same engine without the valve designs to the same point, bit for bit.
  EngineDefinition d = m.definition;
  d.handling_bleed = {};
  const EngineModel no_valve = DesignEngine(d);
  EXPECT_EQ(no_valve.design.fuel_flow_kg_per_s, m.design.fuel_flow_kg_per_s);
  EXPECT_EQ(no_valve.design.shaft_power_W, m.design.shaft_power_W);
  EXPECT_EQ(no_valve.design.tt45_K, m.design.tt45_K);
  EXPECT_EQ(no_valve.design.w2_kg_per_s, m.design.w2_kg_per_s);
}

// Relative corrected N1 of a state (the valve's schedule variable).
double CorrectedN1(const EngineModel& m, const CycleState& s) {
  return s.n1_rpm / std::sqrt(s.tt2_K / 288.15) / m.references.n1_corrected_rpm;
}

TEST(HandlingBleed, OpensAndClosesAtItsScheduledSpeedWithAContinuousOperatingLine) {
  // SLS power sweep in 2 hp steps across both ends of the valve's ramp (warm-started: the
  // operating line as a mission would walk it).
  const auto& m = C20b();
  const auto& hb = m.definition.handling_bleed;
  std::vector<double> p_hp, wf, bleed, n1c;
  std::optional<std::vector<double>> warm;
  bool below_open = false, above_closed = false, ramp = false;
  for (double p = 40.0; p <= 320.0 + 1e-9; p += 2.0) {
    auto r = SolveOffDesign(m, {0, 0, 0}, p * units::kWattsPerHorsepower, {}, warm);
    ASSERT_TRUE(r.converged()) << p << " hp: " << r.summary.BriefReport();
    warm = r.unknowns;
    const double n = CorrectedN1(m, r.state);
    // The valve follows its schedule on corrected N1: fully open at or below the open speed,
    // closed at or above the closed speed.
    EXPECT_NEAR(r.state.bleed_fraction, HandlingBleedFraction(hb, n), 1e-12) << p;
    if (n <= hb.open_speed) {
      below_open = true;
      EXPECT_DOUBLE_EQ(r.state.bleed_fraction, hb.max_fraction) << p;
    } else if (n >= hb.closed_speed) {
      above_closed = true;
      EXPECT_EQ(r.state.bleed_fraction, 0.0) << p;
      EXPECT_EQ(r.state.w_bleed_kg_per_s, 0.0) << p;
    } else {
      ramp = true;
      EXPECT_GT(r.state.bleed_fraction, 0.0) << p;
      EXPECT_LT(r.state.bleed_fraction, hb.max_fraction) << p;
    }
    p_hp.push_back(p);
    wf.push_back(r.state.fuel_flow_kg_per_s);
    bleed.push_back(r.state.bleed_fraction);
    n1c.push_back(n);
  }
  EXPECT_TRUE(below_open && ramp && above_closed) << "the sweep must cross the whole ramp";
  // No jump in fuel flow where the valve starts or stops moving: every 2 hp step raises Wf,
  // and near either end of the ramp (corrected N1 within 0.01 of it) a step differs from the
  // step before it by less than 15 %, no more than the model's own step irregularity elsewhere
  // on the line (the bilinear map cells give kinks of ~20 % with the valve fully open or shut;
  // a step change of the bleed would show as one step several times its neighbours).
  double near_edges = 0.0, elsewhere = 0.0;
  int near_count = 0;
  for (std::size_t i = 2; i < wf.size(); ++i) {
    const double d0 = wf[i - 1] - wf[i - 2], d1 = wf[i] - wf[i - 1];
    ASSERT_GT(d1, 0.0) << p_hp[i];
    const double change = std::abs(d1 / d0 - 1.0);
    const bool near = std::abs(n1c[i] - hb.open_speed) < 0.01 ||
                      std::abs(n1c[i] - hb.closed_speed) < 0.01 ||
                      std::abs(n1c[i - 1] - hb.open_speed) < 0.01 ||
                      std::abs(n1c[i - 1] - hb.closed_speed) < 0.01;
    if (near) {
      ++near_count;
      near_edges = std::max(near_edges, change);
      EXPECT_LE(change, 0.15) << p_hp[i] << " hp: dWf " << d1 << " after " << d0 << ", bleed "
                              << bleed[i];
    } else {
      elsewhere = std::max(elsewhere, change);
    }
  }
  EXPECT_GE(near_count, 4);
  EXPECT_LE(near_edges, elsewhere);
  std::printf("largest relative change of the 2 hp fuel step: %.3f near the valve's ends, %.3f "
              "elsewhere (%.0f-%.0f hp)\n",
              near_edges, elsewhere, p_hp.front(), p_hp.back());
}

TEST(MapReads, PastTheSurgeLineIsFlaggedWithTheComponentNamed) {
  const auto& m = C20b();
  // The map itself: an R-line below AXI3_2's stall line 1.0 is outside the grid.
  const auto& axial_map = *m.definition.compressors[0].map;
  ASSERT_TRUE(axial_map.rline_stall());
  const auto below = axial_map.Interpolate("PRmap", 0.8, *axial_map.rline_stall() - 0.2);
  EXPECT_TRUE(below.x_out_of_map);
  EXPECT_FALSE(below.speed_out_of_map);
  // The idle point without the valve converges only past the axial stage's surge line: it is
  // flagged (past surge, extrapolated) with the component named, never a clean point.
  EngineDefinition d = m.definition;
  d.handling_bleed = {};
  const EngineModel no_valve = DesignEngine(d);
  auto r = SolveOffDesign(no_valve, {0, 0, 0}, 41.7 * units::kWattsPerHorsepower);
  ASSERT_TRUE(r.converged()) << r.summary.BriefReport();
  const auto& ax = r.state.components[0];
  EXPECT_LT(ax.beta, *axial_map.rline_stall());
  EXPECT_TRUE(ax.past_surge_line);
  EXPECT_TRUE(ax.out_of_map);
  EXPECT_LT(ax.surge_margin, 0.0);
  EXPECT_TRUE(r.flags & kFlagPastSurgeLine) << r.flags;
  EXPECT_TRUE(r.flags & kFlagMapExtrapolated) << r.flags;
  EXPECT_TRUE(r.flags & kFlagSurgeMargin) << r.flags;
  EXPECT_NE(r.reasons.find("past the surge line"), std::string::npos) << r.reasons;
  EXPECT_NE(r.reasons.find(ax.name), std::string::npos) << r.reasons;
  // With the valve the same point is back on the map: no past-surge flag, positive margin.
  auto v = SolveOffDesign(m, {0, 0, 0}, 41.7 * units::kWattsPerHorsepower);
  ASSERT_TRUE(v.converged()) << v.summary.BriefReport();
  EXPECT_FALSE(v.flags & kFlagPastSurgeLine) << v.reasons;
  EXPECT_FALSE(v.state.components[0].past_surge_line);
  EXPECT_FALSE(v.state.components[0].out_of_map);
  EXPECT_GE(v.state.components[0].surge_margin, 0.0);
  // A corrected speed outside the speed lines is flagged with the component named too.
  EngineResult fake = v;
  fake.state.components[1].out_of_map = true;
  fake.state.components[1].speed_out_of_map = true;
  AssessLimits(m, &fake);
  EXPECT_TRUE(fake.flags & kFlagMapExtrapolated);
  EXPECT_NE(fake.reasons.find(fake.state.components[1].name + " (corrected speed"),
            std::string::npos)
      << fake.reasons;
}

TEST(EngineCycle, BadInputsAreModelErrors) {
  const auto& m = C20b();
  EXPECT_THROW(SolveOffDesign(m, {0, 0, 0}, 1e5, {}, std::vector<double>{1.0, 2.0}), ModelError);
  EXPECT_THROW(SolveOffDesign(m, {0, 0, 0}, NAN), ModelError);
  Options bad;
  bad.max_iterations = 0;
  EXPECT_THROW(SolveOffDesign(m, {0, 0, 0}, 1e5, bad), ModelError);
}

TEST(EngineDocument, ResolvedTextIsSelfContainedAndStable) {
  auto a = ResolveEngineDocument(HECTOR_C20B_FILE);
  ASSERT_TRUE(a.ok());
  auto b = ResolveEngineDocument(HECTOR_C20B_FILE);
  EXPECT_EQ(Sha256Hex(a.text), Sha256Hex(b.text));
  // The identity depends on the content, not on the path used to reach the document.
  auto c = ResolveEngineDocument(std::string(HECTOR_DATA_ENGINES_DIR) +
                                 "/../engines/./allison-250-c20b.textproto");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(Sha256Hex(a.text), Sha256Hex(c.text));
  EXPECT_NE(a.text.find("AXI5"), std::string::npos);            // map JSON inlined
  EXPECT_EQ(a.text.find("calibration_file"), std::string::npos);  // calibration merged
  // Parsed without any file access (no base directory): the same design as from the file.
  auto parsed = ParseEngineModel("inline", a.text);
  ASSERT_TRUE(parsed.engine);
  EXPECT_DOUBLE_EQ(parsed.engine->design.fuel_flow_kg_per_s, C20b().design.fuel_flow_kg_per_s);
}

TEST(EngineDocument, DiagnosticsNameFileLineAndField) {
  std::ifstream in(HECTOR_PYCYCLE_FILE);
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  const std::string key = "efficiency_scale: 1.0";
  auto pos = text.find(key);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, key.size(), "efficiency_scale: 0.5");
  auto loaded = ParseEngineModel("doc.textproto", text, HECTOR_DATA_ENGINES_DIR);
  EXPECT_FALSE(loaded.engine);
  bool found = false;
  for (const auto& d : loaded.diagnostics) {
    auto s = d.ToString();
    if (s.find("calibration.efficiency_scale") != std::string::npos &&
        s.find("doc.textproto:") == 0 && d.where.line > 1) {
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // Handling-bleed schedule: every bad value is located (file:line: field: value and rule).
  std::ifstream c20b_in(HECTOR_C20B_FILE);
  std::stringstream c20b_buf;
  c20b_buf << c20b_in.rdbuf();
  struct Bad {
    std::string from, to, field;
  };
  const std::string kMax = "handling_bleed.max_fraction";
  for (const Bad& b : {Bad{"max_fraction: 0.25", "max_fraction: 0.4", kMax},
                       Bad{"max_fraction: 0.25", "max_fraction: -0.1", kMax},
                       Bad{"open_corrected_n1_pct: 80", "open_corrected_n1_pct: 95",
                           "handling_bleed.open_corrected_n1_pct"},
                       Bad{"closed_corrected_n1_pct: 92", "closed_corrected_n1_pct: 101",
                           "handling_bleed.closed_corrected_n1_pct"}}) {
    std::string t = c20b_buf.str();
    const auto at = t.find(b.from);
    ASSERT_NE(at, std::string::npos) << b.from;
    t.replace(at, b.from.size(), b.to);
    // Calibration knobs inline so that the text parses without its calibration file.
    t += "\ncalibration { bypass_fraction: 0.143 bypass_reentry: \"before_gg_rotor\" "
         "efficiency_scale: 0.955 intake_recovery: 0.99 }\n";
    auto bad = ParseEngineModel("c20b.textproto", t, HECTOR_DATA_ENGINES_DIR);
    EXPECT_FALSE(bad.engine) << b.to;
    bool located = false;
    for (const auto& diag : bad.diagnostics) {
      const auto text = diag.ToString();
      if (text.find(b.field) != std::string::npos && text.find("c20b.textproto:") == 0 &&
          diag.where.line > 1 && text.find("violates") != std::string::npos) {
        located = true;
      }
    }
    EXPECT_TRUE(located) << b.to << ": "
                         << (bad.diagnostics.empty() ? "" : bad.diagnostics[0].ToString());
  }
  auto missing = LoadEngineModel("/nonexistent/engine.textproto");
  ASSERT_FALSE(missing.diagnostics.empty());
  EXPECT_NE(missing.diagnostics[0].ToString().find("/nonexistent/engine.textproto"),
            std::string::npos);
}

}  // namespace
}  // namespace hector::engine
