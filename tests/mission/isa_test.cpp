// ISA against the standard table (ICAO Doc 7488/3, Manual of the ICAO Standard Atmosphere, Table 1,
// = U.S. Standard Atmosphere 1976 below 32 km) at geopotential altitudes, and the geometric <->
// geopotential conversion (US Std. Atm. 1976 eq. 18, r0 = 6356766 m).
#include <gtest/gtest.h>

#include <cmath>

#include "hector/common/isa.hpp"

namespace hector::isa {
namespace {

struct Row {
  double h_m, t_K, p_Pa, rho_kg_per_m3;
};

// ICAO Doc 7488/3 Table 1 (geopotential altitude H), 6 significant figures.
constexpr Row kTable[] = {
    {0.0, 288.150, 101325.0, 1.22500},
    {1000.0, 281.650, 89874.6, 1.11164},
    {5000.0, 255.650, 54019.9, 0.736116},
    {11000.0, 216.650, 22632.1, 0.363918},
    {15000.0, 216.650, 12044.6, 0.193674},
};

double Rel(double a, double b) { return std::abs(a / b - 1.0); }

TEST(Isa, StandardTableAtGeopotentialAltitudes) {
  for (const auto& r : kTable) {
    auto s = AtGeopotential(r.h_m);
    EXPECT_LT(Rel(s.temperature_K, r.t_K), 1e-4) << "H = " << r.h_m;
    EXPECT_LT(Rel(s.pressure_Pa, r.p_Pa), 1e-4) << "H = " << r.h_m << " p = " << s.pressure_Pa;
    EXPECT_LT(Rel(s.density_kg_per_m3, r.rho_kg_per_m3), 1e-4)
        << "H = " << r.h_m << " rho = " << s.density_kg_per_m3;
  }
  // ICAO Table: speed of sound at sea level 340.294 m/s.
  EXPECT_LT(Rel(AtGeopotential(0.0).speed_of_sound_m_per_s, 340.294), 1e-5);
}

TEST(Isa, GeometricGeopotentialConversion) {
  // US Std. Atm. 1976 tabulates Z = 11019 m geometric at H = 11000 m geopotential:
  // Z = r0 H / (r0 - H) = 6356766 * 11000 / 6345766 = 11019.07 m.
  EXPECT_NEAR(GeometricFromGeopotential_m(11000.0), 6356766.0 * 11000.0 / 6345766.0, 1e-6);
  EXPECT_NEAR(GeometricFromGeopotential_m(11000.0), 11019.07, 0.01);
  EXPECT_NEAR(GeopotentialFromGeometric_m(11019.0683), 11000.0, 1e-3);
  for (double z : {-400.0, 0.0, 500.0, 3000.0, 15000.0}) {
    EXPECT_NEAR(GeometricFromGeopotential_m(GeopotentialFromGeometric_m(z)), z, 1e-8);
  }
  // Geometric 5000 m is geopotential 4996.07 m: AtGeometric converts first.
  EXPECT_DOUBLE_EQ(AtGeometric(5000.0).pressure_Pa,
                   AtGeopotential(6356766.0 * 5000.0 / 6361766.0).pressure_Pa);
}

TEST(Isa, DeviationPressureAndDensityAltitude) {
  // ISA + dT convention: pressure unchanged, T shifted, rho = p / (R T).
  auto hot = AtGeopotential(1000.0, 15.0);
  EXPECT_DOUBLE_EQ(hot.pressure_Pa, AtGeopotential(1000.0).pressure_Pa);
  EXPECT_DOUBLE_EQ(hot.temperature_K, 281.65 + 15.0);
  EXPECT_DOUBLE_EQ(hot.density_kg_per_m3, hot.pressure_Pa / (kGasConstant_J_per_kg_K * 296.65));
  // Pressure altitude ignores dISA; density altitude of a hot day is higher.
  EXPECT_NEAR(PressureAltitude_m(hot.pressure_Pa), 1000.0, 1e-6);
  EXPECT_GT(DensityAltitude_m(hot.density_kg_per_m3), 1000.0);
  for (const auto& r : kTable) {
    EXPECT_NEAR(PressureAltitude_m(AtGeopotential(r.h_m).pressure_Pa), r.h_m, 1e-6);
    EXPECT_NEAR(DensityAltitude_m(AtGeopotential(r.h_m).density_kg_per_m3), r.h_m, 1e-6);
  }
  EXPECT_THROW(AtGeopotential(25000.0), std::exception);
}

TEST(Isa, CalibratedAirspeed) {
  // At standard sea level CAS = TAS (identity of the pitot relation).
  EXPECT_NEAR(CalibratedFromTrueAirspeed_m_per_s(60.0, AtGeopotential(0.0)), 60.0, 1e-9);
  // Low Mach: CAS ~ EAS = TAS sqrt(rho / rho0) (compressibility correction < 0.2 % at M 0.2).
  auto s = AtGeopotential(3000.0);
  const double eas = 70.0 * std::sqrt(s.density_kg_per_m3 / kSeaLevelDensity_kg_per_m3);
  EXPECT_NEAR(CalibratedFromTrueAirspeed_m_per_s(70.0, s), eas, 0.002 * eas);
  EXPECT_GT(CalibratedFromTrueAirspeed_m_per_s(70.0, s), eas);  // qc > q at altitude
}

}  // namespace
}  // namespace hector::isa
