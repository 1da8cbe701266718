// Allison 250-C20B validation (methodology §3.2-3.3): calibration knobs inside the bounds, the
// design point reproduced exactly with its TOT reported, part-power SFC/SFC_DP inside the band,
// corrected-parameter similarity (SLS ISA vs 1500 m ISA+20), fuel flow falling with altitude at
// constant power, and the ram effect at intake Mach 0.2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hector/common/units.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/engine/off_design.hpp"

namespace hector::engine {
namespace {

constexpr double kHp = units::kWattsPerHorsepower;

const EngineModel& Model() {
  static const EngineModel m = [] {
    auto loaded = LoadEngineModel(HECTOR_C20B_FILE);
    for (const auto& d : loaded.diagnostics) ADD_FAILURE() << d.ToString();
    if (!loaded.engine) throw std::runtime_error("allison-250-c20b does not load");
    return *loaded.engine;
  }();
  return m;
}

TEST(C20b, CalibrationKnobsInsideTheMethodologyBounds) {
  const auto& k = Model().definition.calibration;
  std::printf("knobs: bypass_fraction %.6f (re-entry %s), efficiency_scale %.6f, intake_recovery "
              "%.4f\n",
              k.bypass_fraction, ToString(k.reentry), k.efficiency_scale, k.intake_recovery);
  EXPECT_GE(k.bypass_fraction, 0.0);
  EXPECT_LE(k.bypass_fraction, 0.20);
  EXPECT_GE(k.efficiency_scale, 0.92);
  EXPECT_LE(k.efficiency_scale, 1.00);
  EXPECT_GE(k.intake_recovery, 0.98);
  EXPECT_LE(k.intake_recovery, 1.00);
  const auto& d = Model().definition;
  EXPECT_GE(d.gg_mechanical_efficiency, 0.98);
  EXPECT_GE(d.gearbox_efficiency, 0.98);
  EXPECT_GE(d.combustor.design_efficiency, 0.995);
  EXPECT_DOUBLE_EQ(d.combustor.lhv_J_per_kg, 43.124e6);
}

TEST(C20b, DesignPointIsThePapersWithItsTotReported) {
  const auto& s = Model().design;
  const double sfc = s.fuel_flow_kg_per_s / s.shaft_power_W;
  std::printf("design: %.4f hp, SFC %.5f ug/J, Wf %.6f kg/s, TOT (T45) %.1f K, T41 %.1f K, "
              "T3 %.1f K, OPR %.4f, TOT limit used %.1f K (%s)\n",
              s.shaft_power_W / kHp, sfc * 1e9, s.fuel_flow_kg_per_s, s.tt45_K, s.tt41_K, s.tt3_K,
              s.opr, Model().tot_limit_K, Model().tot_limit_relative ? "relative" : "red line");
  RecordProperty("design_tot_K", std::to_string(s.tt45_K));
  EXPECT_NEAR(s.shaft_power_W / kHp, 417.0, 417.0 * 1e-9);
  EXPECT_NEAR(sfc * 1e9, 109.98, 109.98 * 1e-9);
  EXPECT_NEAR(s.tt4_K, 1470.0, 1470.0 * 1e-12);
  EXPECT_NEAR(s.w2_kg_per_s, 1.56, 1.56 * 1e-12);
  EXPECT_NEAR(s.components[0].pressure_ratio, 2.73, 1e-12);
  EXPECT_NEAR(s.components[1].pressure_ratio, 2.6, 1e-12);
  EXPECT_GT(s.tt45_K, 0.0);
}

TEST(C20b, PartPowerSfcInsideTheMethodologyBand) {
  const auto& m = Model();
  const double sfc_dp = m.design.fuel_flow_kg_per_s / m.design.shaft_power_W;
  struct Band {
    double fraction, lower, upper;
  };
  for (const Band& b : {Band{0.7, 1.07, 1.17}, Band{0.5, 1.19, 1.44}, Band{0.3, 1.48, 2.01},
                        Band{0.1, 2.5, 3.6}}) {
    auto r = SolveOffDesign(m, {0, 0, 0}, b.fraction * m.references.shaft_power_W);
    ASSERT_TRUE(r.converged()) << b.fraction << ": " << r.summary.BriefReport();
    const double ratio = r.sfc_kg_per_J / sfc_dp;
    std::printf("P/P_DP %.2f: %.1f hp, Wf %.5f kg/s, SFC %.2f ug/J, SFC/SFC_DP %.3f (band "
                "%.2f-%.2f), N1 %.1f %%, eta_b %.4f, flags %u\n",
                b.fraction, r.state.shaft_power_W / kHp, r.state.fuel_flow_kg_per_s,
                r.sfc_kg_per_J * 1e9, ratio, b.lower, b.upper,
                100.0 * r.state.n1_rpm / m.definition.n1_design_rpm,
                r.state.combustion_efficiency, r.flags);
    EXPECT_GE(ratio, b.lower) << b.fraction;
    EXPECT_LE(ratio, b.upper) << b.fraction;
  }
}

TEST(C20b, CorrectedParameterSimilarity) {
  // Same P/(delta sqrt(theta)) and N2/sqrt(theta) (delta, theta of the engine inlet total
  // state) at SLS ISA and at 1500 m ISA+20 give the same corrected fuel flow, flow and speed.
  const auto& m = Model();
  const AmbientCondition sls{0, 0, 0}, hot{1500, 0, 20};
  const double p_sls = 0.6 * m.references.shaft_power_W;
  auto a = SolveOffDesign(m, sls, p_sls);
  ASSERT_TRUE(a.converged()) << a.summary.BriefReport();
  const double th_a = a.state.tt2_K / 288.15, de_a = a.state.pt2_Pa / 101325.0;
  // The hot-day inlet state does not depend on the power (static, fixed recovery).
  auto probe = SolveOffDesign(m, hot, 0.4 * m.references.shaft_power_W);
  ASSERT_TRUE(probe.converged());
  const double th_b = probe.state.tt2_K / 288.15, de_b = probe.state.pt2_Pa / 101325.0;
  const double p_hot = p_sls / (de_a * std::sqrt(th_a)) * de_b * std::sqrt(th_b);
  const double n2_fraction = std::sqrt(th_b / th_a);
  auto b = SolveOffDesign(m, hot, p_hot, {}, std::nullopt, n2_fraction);
  ASSERT_TRUE(b.converged()) << b.summary.BriefReport();
  auto corr = [](const EngineResult& r, double th, double de) {
    return std::array<double, 3>{r.state.fuel_flow_kg_per_s / (de * std::sqrt(th)),
                                 r.state.w2_kg_per_s * std::sqrt(th) / de,
                                 r.state.n1_rpm / std::sqrt(th)};
  };
  const auto ca = corr(a, th_a, de_a), cb = corr(b, th_b, de_b);
  const char* names[3] = {"Wf/(delta sqrt(theta))", "W sqrt(theta)/delta", "N1/sqrt(theta)"};
  for (int i = 0; i < 3; ++i) {
    const double diff = cb[i] / ca[i] - 1.0;
    std::printf("%-24s SLS %.6g  1500 m ISA+20 %.6g  diff %+.3f %%\n", names[i], ca[i], cb[i],
                100.0 * diff);
    EXPECT_LE(std::abs(diff), 0.01) << names[i];
  }
}

TEST(C20b, FuelFlowFallsWithAltitudeAtConstantPower) {
  const auto& m = Model();
  const double p = 250.0 * kHp;
  double previous = INFINITY;
  std::optional<std::vector<double>> warm;
  for (double h : {0.0, 500.0, 1000.0, 1500.0}) {
    auto r = SolveOffDesign(m, {h, 0.0, 0.0}, p, {}, warm);
    ASSERT_TRUE(r.converged()) << h << ": " << r.summary.BriefReport();
    warm = r.unknowns;
    std::printf("%6.0f m: Wf %.6f kg/s, N1/sqrt(theta) %.0f rpm, SFC %.2f ug/J\n", h,
                r.state.fuel_flow_kg_per_s, r.state.n1_rpm / std::sqrt(r.state.tt2_K / 288.15),
                r.sfc_kg_per_J * 1e9);
    EXPECT_LT(r.state.fuel_flow_kg_per_s, previous) << h;
    previous = r.state.fuel_flow_kg_per_s;
  }
}

TEST(C20b, RamAtIntakeMach02) {
  // Paper: 225 km/h vs 30 km/h at about the same power: +2.7 % intake total pressure, +0.98 %
  // air flow, -2.6 % fuel flow. Test: Mach 0.2 vs 30 km/h (Mach 0.0245) at the same power.
  const auto& m = Model();
  const double p = 250.0 * kHp;
  const double m_low = 30.0 / 3.6 / 340.294;
  auto lo = SolveOffDesign(m, {0, m_low, 0}, p);
  auto hi = SolveOffDesign(m, {0, 0.2, 0}, p);
  ASSERT_TRUE(lo.converged() && hi.converged());
  const double rec = m.definition.calibration.intake_recovery;
  for (const auto* r : {&lo, &hi}) {
    const double mach = r == &lo ? m_low : 0.2;
    const double isentropic = std::pow(1.0 + 0.2 * mach * mach, 3.5);
    const double ratio = r->state.pt2_Pa / r->state.p_amb_Pa;
    std::printf("Mach %.4f: Pt2/Pamb %.5f, isentropic x recovery %.5f (diff %+.3f %%)\n", mach,
                ratio, isentropic * rec, 100.0 * (ratio / (isentropic * rec) - 1.0));
    EXPECT_NEAR(ratio / (isentropic * rec), 1.0, 0.003);
  }
  const double dpt = hi.state.pt2_Pa / lo.state.pt2_Pa - 1.0;
  const double dw = hi.state.w2_kg_per_s / lo.state.w2_kg_per_s - 1.0;
  const double dwf = hi.state.fuel_flow_kg_per_s / lo.state.fuel_flow_kg_per_s - 1.0;
  std::printf("Mach 0.2 vs 30 km/h at %.0f hp: Pt2 %+.2f %%, W %+.2f %%, Wf %+.2f %% (paper +2.7, "
              "+0.98, -2.6)\n",
              p / kHp, 100 * dpt, 100 * dw, 100 * dwf);
  EXPECT_LE(dwf, -0.01);
  EXPECT_GE(dwf, -0.04);
}

}  // namespace
}  // namespace hector::engine
