// FOCA simplified method: the worked checks of methodology §5 (Allison 250-C20B, 420 SHP, the
// <= 600 SHP polynomial, light-twin LTO) reproduced from the closed forms, to the digits given.
#include <gtest/gtest.h>

#include "hector/common/foca.hpp"

#include <cmath>

namespace hector::foca {
namespace {

TEST(Foca, WorkedChecksOfThe250C20B) {
  constexpr double kMax = 420.0;
  struct Case {
    double shp, ff_kg_per_s, ei_nox;
  };
  // FOCA's worked values are printed to 4 significant digits (FF) and 3 (EI).
  for (const auto& c : {Case{327.6, 0.03077, 5.66}, Case{159.6, 0.02344, 3.76},
                        Case{29.4, 0.01071, 1.44}}) {
    EXPECT_NEAR(FuelFlow_kg_per_s(c.shp, kMax), c.ff_kg_per_s, 0.5e-5) << c.shp;
    EXPECT_NEAR(EiNox_g_per_kg(c.shp), c.ei_nox, 0.005) << c.shp;
  }
  // The LTO power settings of a light twin give exactly those powers.
  EXPECT_DOUBLE_EQ(kLightTwinLto.takeoff_fraction * kMax, 327.6);
  EXPECT_NEAR(kLightTwinLto.approach_fraction * kMax, 159.6, 1e-9);
  EXPECT_NEAR(kLightTwinLto.idle_fraction * kMax, 29.4, 1e-9);
}

TEST(Foca, Bo105LtoFuelAndNox) {
  auto t = Lto(kLightTwinLto, 420.0, 2);
  EXPECT_NEAR(t.fuel_kg, 33.0, 0.05);   // printed 33.0 kg
  EXPECT_NEAR(t.nox_g, 130.0, 0.5);     // printed 130 g
}

TEST(Foca, PolynomialBandsAndOtherIndices) {
  // The band is chosen by the maximum power, not by the operating power.
  EXPECT_NE(FuelFlow_kg_per_s(300.0, 420.0), FuelFlow_kg_per_s(300.0, 800.0));
  EXPECT_NE(FuelFlow_kg_per_s(300.0, 800.0), FuelFlow_kg_per_s(300.0, 1200.0));
  EXPECT_DOUBLE_EQ(FuelFlow_kg_per_s(300.0, 600.0), FuelFlow_kg_per_s(300.0, 420.0));
  // EI_HC and EI_CO fall with power (power laws with negative exponents); at 100 SHP:
  EXPECT_NEAR(EiHc_g_per_kg(100.0), 3819.0 * std::pow(100.0, -1.0801), 1e-12);
  EXPECT_NEAR(EiCo_g_per_kg(100.0), 5660.0 * std::pow(100.0, -1.11), 1e-12);
  EXPECT_GT(EiCo_g_per_kg(30.0), EiCo_g_per_kg(300.0));
  EXPECT_NEAR(EiNvpmMass_g_per_kg(0.0), 0.1056, 1e-15);
  EXPECT_DOUBLE_EQ(kEiCo2_g_per_kg, 3160.0);
}

}  // namespace
}  // namespace hector::foca
