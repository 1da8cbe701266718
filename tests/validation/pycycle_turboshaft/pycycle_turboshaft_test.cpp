// Validation against NASA pyCycle's single-spool turboshaft (methodology §3.3; reference values
// from ../shared/data/validation/pycycle_single_spool_turboshaft.md, copied into REFERENCE.md
// here). Same maps (AXI5, LPT2269), same scaling points and balances, the same effective LHV
// (45.31 MJ/kg). Acceptance: W within 0.6 %, FAR, Tt3, Tt45, Tt5 and PSFC within 0.5 % at design;
// 1 % off-design. OPR, T4 and HP speed are design inputs (echo checks).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "hector/common/units.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/engine/off_design.hpp"

namespace hector::engine {
namespace {

constexpr double kLbm = 0.45359237;        // kg
constexpr double kDegR = 1.0 / 1.8;         // K per degR
constexpr double kHp = units::kWattsPerHorsepower;

const EngineModel& Model() {
  static const EngineModel m = [] {
    auto loaded = LoadEngineModel(HECTOR_PYCYCLE_FILE);
    for (const auto& d : loaded.diagnostics) ADD_FAILURE() << d.ToString();
    if (!loaded.engine) throw std::runtime_error("pycycle-single-spool does not load");
    return *loaded.engine;
  }();
  return m;
}

// pyCycle's PSFC, lbm/(hp h).
double Psfc(const CycleState& s) {
  return s.fuel_flow_kg_per_s / kLbm * 3600.0 / (s.shaft_power_W / kHp);
}

struct Ref {
  const char* quantity;
  double reference;   // pyCycle, in its units
  double model;       // hector, converted to pyCycle's units
  double tolerance;   // relative
};

void Compare(const char* point, const std::vector<Ref>& refs) {
  for (const auto& r : refs) {
    const double diff = r.model / r.reference - 1.0;
    std::printf("%-6s %-22s pyCycle %12.6f  hector %12.6f  diff %+7.3f %%  (tol %.1f %%)\n", point,
                r.quantity, r.reference, r.model, 100.0 * diff, 100.0 * r.tolerance);
    ::testing::Test::RecordProperty(std::string(point) + "." + r.quantity + ".diff_pct", std::to_string(100 * diff));
    EXPECT_LE(std::abs(diff), r.tolerance) << point << " " << r.quantity;
  }
}

TEST(PycycleTurboshaft, DesignPoint) {
  const auto& s = Model().design;
  Compare("DESIGN", {{"W_lbm_per_s", 27.265344, s.w2_kg_per_s / kLbm, 0.006},
                     {"FAR", 0.01755866, s.far4, 0.005},
                     {"Tt3_degR", 1190.1778, s.tt3_K / kDegR, 0.005},
                     {"Tt45_degR", 1808.174, s.tt45_K / kDegR, 0.005},
                     {"Tt5_degR", 1438.141, s.tt5_K / kDegR, 0.005},
                     {"PSFC", 0.43087, Psfc(s), 0.005},
                     {"fuel_lbm_per_s", 0.4787, s.fuel_flow_kg_per_s / kLbm, 0.005},
                     {"GGT_PR", 3.876811, s.components.at(1).pressure_ratio, 0.005},
                     // Echo checks (design inputs).
                     {"OPR(echo)", 13.5, s.opr, 1e-9},
                     {"Tt4_degR(echo)", 2370.0, s.tt4_K / kDegR, 1e-9},
                     {"HP_rpm(echo)", 8070.0, s.n1_rpm, 1e-12},
                     {"power_hp(echo)", 4000.0, s.shaft_power_W / kHp, 1e-9}});
}

TEST(PycycleTurboshaft, OffDesignMach01) {
  auto r = SolveOffDesign(Model(), {0.0, 0.1, 0.0}, 3500.0 * kHp);
  ASSERT_TRUE(r.converged()) << r.summary.BriefReport();
  const auto& s = r.state;
  Compare("OD", {{"W_lbm_per_s", 25.897242, s.w2_kg_per_s / kLbm, 0.01},
                 {"OPR", 12.429725, s.opr, 0.01},
                 {"FAR", 0.01631170, s.far4, 0.01},
                 {"HP_rpm", 7853.754, s.n1_rpm, 0.01},
                 {"Tt3_degR", 1158.5196, s.tt3_K / kDegR, 0.01},
                 {"Tt4_degR", 2266.786, s.tt4_K / kDegR, 0.01},
                 {"Tt45_degR", 1726.947, s.tt45_K / kDegR, 0.01},
                 {"Tt5_degR", 1382.306, s.tt5_K / kDegR, 0.01},
                 {"PSFC", 0.43450, Psfc(s), 0.01}});
  EXPECT_NEAR(s.shaft_power_W / (3500.0 * kHp), 1.0, 1e-8);
}

TEST(PycycleTurboshaft, OffDesignStatic) {
  auto r = SolveOffDesign(Model(), {0.0, 1e-6, 0.0}, 3500.0 * kHp);
  ASSERT_TRUE(r.converged()) << r.summary.BriefReport();
  const auto& s = r.state;
  const auto& ggt = s.components.at(1);
  Compare("OD2", {{"W_lbm_per_s", 25.8584, s.w2_kg_per_s / kLbm, 0.01},
                  {"OPR", 12.511, s.opr, 0.01},
                  {"GGT_PR", 3.857, ggt.pressure_ratio, 0.01},
                  {"HP_rpm", 7862.83, s.n1_rpm, 0.01},
                  {"Tt3_degR", 1158.925, s.tt3_K / kDegR, 0.01},
                  {"Tt4_degR", 2271.168, s.tt4_K / kDegR, 0.01},
                  {"Tt45_degR", 1730.407, s.tt45_K / kDegR, 0.01},
                  {"Tt5_degR", 1385.437, s.tt5_K / kDegR, 0.01},
                  {"fuel_lbm_per_s", 0.4235, s.fuel_flow_kg_per_s / kLbm, 0.01},
                  {"PSFC", 0.43559, Psfc(s), 0.01}});
}

}  // namespace
}  // namespace hector::engine
