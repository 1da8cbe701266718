#pragma once
// ICAO standard atmosphere (ISA): troposphere and lower stratosphere (geopotential 0..20 km, the
// layer below sea level extrapolated to -5 km), with a temperature deviation dISA.
// Constants: methodology §1; ICAO Doc 7488/3 (Manual of the ICAO Standard Atmosphere, 1993) and
// U.S. Standard Atmosphere 1976 (identical below 32 km).

namespace hector::isa {

inline constexpr double kSeaLevelTemperature_K = 288.15;
inline constexpr double kSeaLevelPressure_Pa = 101325.0;
inline constexpr double kSeaLevelDensity_kg_per_m3 = 1.225;
inline constexpr double kLapseRate_K_per_m = 0.0065;         // troposphere, dT/dH = -6.5 K/km
inline constexpr double kTropopauseAltitude_m = 11000.0;     // geopotential
inline constexpr double kTropopauseTemperature_K = 216.65;
inline constexpr double kStratosphereTopAltitude_m = 20000.0;  // end of the isothermal layer
inline constexpr double kMinAltitude_m = -5000.0;
inline constexpr double kGasConstant_J_per_kg_K = 287.05287;
inline constexpr double kGravity_m_per_s2 = 9.80665;          // g0
inline constexpr double kEarthRadius_m = 6356766.0;           // r0 of the geopotential conversion
inline constexpr double kHeatCapacityRatio = 1.4;

/// Ambient state at one point.
struct AmbientState {
  double temperature_K = 0.0;
  double pressure_Pa = 0.0;
  double density_kg_per_m3 = 0.0;
  double speed_of_sound_m_per_s = 0.0;
};

/// Geopotential altitude H = r0 z / (r0 + z) (US Std. Atm. 1976, eq. 18), z geometric, metres.
double GeopotentialFromGeometric_m(double geometric_m);
/// Geometric altitude z = r0 H / (r0 - H), metres.
double GeometricFromGeopotential_m(double geopotential_m);

/// Ambient state at geopotential altitude H with deviation dISA. Convention ("ISA + dT"): the
/// pressure is the standard pressure at H (p(H) is unchanged), T = T_std(H) + dISA and
/// rho = p / (R T). Throws hector::ModelError outside [-5000, 20000] m.
AmbientState AtGeopotential(double geopotential_m, double isa_deviation_K = 0.0);
/// Same at a geometric altitude above mean sea level (converted to geopotential first).
AmbientState AtGeometric(double geometric_m, double isa_deviation_K = 0.0);

/// Speed of sound a = sqrt(gamma R T), m/s.
double SpeedOfSound_m_per_s(double temperature_K);

/// Pressure altitude: the geopotential altitude at which the standard atmosphere has this
/// pressure, metres.
double PressureAltitude_m(double pressure_Pa);
/// Density altitude: the geopotential altitude at which the standard atmosphere (dISA = 0) has
/// this density, metres.
double DensityAltitude_m(double density_kg_per_m3);

/// Calibrated airspeed from true airspeed: isentropic subsonic pitot relation,
/// qc = p [(1 + (gamma-1)/2 M^2)^(gamma/(gamma-1)) - 1], CAS = a0 sqrt(2/(gamma-1)
/// [(qc/p0 + 1)^((gamma-1)/gamma) - 1]) with sea-level a0, p0. Approximation: no position or
/// instrument error, subsonic flow (M < 1).
double CalibratedFromTrueAirspeed_m_per_s(double true_airspeed_m_per_s, const AmbientState& ambient);

}  // namespace hector::isa
