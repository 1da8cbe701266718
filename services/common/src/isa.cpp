#include "hector/common/isa.hpp"

#include <cmath>
#include <string>

#include "hector/common/errors.hpp"

namespace hector::isa {

namespace {

// Exponent g0 / (R L) of the troposphere pressure law.
constexpr double kTroposphereExponent =
    kGravity_m_per_s2 / (kGasConstant_J_per_kg_K * kLapseRate_K_per_m);

double TropopausePressure_Pa() {
  static const double p11 = kSeaLevelPressure_Pa *
                            std::pow(kTropopauseTemperature_K / kSeaLevelTemperature_K,
                                     kTroposphereExponent);
  return p11;
}

void CheckAltitude(double h_m) {
  if (!(h_m >= kMinAltitude_m && h_m <= kStratosphereTopAltitude_m)) {
    throw ModelError("isa", "geopotential_altitude_m", std::to_string(h_m),
                     "-5000 <= H <= 20000 (troposphere and lower stratosphere)");
  }
}

double StandardTemperature_K(double h_m) {
  return h_m <= kTropopauseAltitude_m ? kSeaLevelTemperature_K - kLapseRate_K_per_m * h_m
                                      : kTropopauseTemperature_K;
}

double StandardPressure_Pa(double h_m) {
  if (h_m <= kTropopauseAltitude_m) {
    return kSeaLevelPressure_Pa *
           std::pow(StandardTemperature_K(h_m) / kSeaLevelTemperature_K, kTroposphereExponent);
  }
  return TropopausePressure_Pa() *
         std::exp(-kGravity_m_per_s2 * (h_m - kTropopauseAltitude_m) /
                  (kGasConstant_J_per_kg_K * kTropopauseTemperature_K));
}

}  // namespace

double GeopotentialFromGeometric_m(double geometric_m) {
  return kEarthRadius_m * geometric_m / (kEarthRadius_m + geometric_m);
}

double GeometricFromGeopotential_m(double geopotential_m) {
  return kEarthRadius_m * geopotential_m / (kEarthRadius_m - geopotential_m);
}

double SpeedOfSound_m_per_s(double temperature_K) {
  return std::sqrt(kHeatCapacityRatio * kGasConstant_J_per_kg_K * temperature_K);
}

AmbientState AtGeopotential(double geopotential_m, double isa_deviation_K) {
  CheckAltitude(geopotential_m);
  AmbientState s;
  s.temperature_K = StandardTemperature_K(geopotential_m) + isa_deviation_K;
  s.pressure_Pa = StandardPressure_Pa(geopotential_m);
  s.density_kg_per_m3 = s.pressure_Pa / (kGasConstant_J_per_kg_K * s.temperature_K);
  s.speed_of_sound_m_per_s = SpeedOfSound_m_per_s(s.temperature_K);
  return s;
}

AmbientState AtGeometric(double geometric_m, double isa_deviation_K) {
  return AtGeopotential(GeopotentialFromGeometric_m(geometric_m), isa_deviation_K);
}

double PressureAltitude_m(double pressure_Pa) {
  if (pressure_Pa >= TropopausePressure_Pa()) {
    return (kSeaLevelTemperature_K / kLapseRate_K_per_m) *
           (1.0 - std::pow(pressure_Pa / kSeaLevelPressure_Pa, 1.0 / kTroposphereExponent));
  }
  return kTropopauseAltitude_m - kGasConstant_J_per_kg_K * kTropopauseTemperature_K /
                                     kGravity_m_per_s2 *
                                     std::log(pressure_Pa / TropopausePressure_Pa());
}

double DensityAltitude_m(double density_kg_per_m3) {
  // Standard density: rho/rho0 = (T/T0)^(n-1) in the troposphere, n = g0/(R L).
  const double rho11 =
      TropopausePressure_Pa() / (kGasConstant_J_per_kg_K * kTropopauseTemperature_K);
  if (density_kg_per_m3 >= rho11) {
    const double rho0 = kSeaLevelPressure_Pa / (kGasConstant_J_per_kg_K * kSeaLevelTemperature_K);
    return (kSeaLevelTemperature_K / kLapseRate_K_per_m) *
           (1.0 - std::pow(density_kg_per_m3 / rho0, 1.0 / (kTroposphereExponent - 1.0)));
  }
  return kTropopauseAltitude_m - kGasConstant_J_per_kg_K * kTropopauseTemperature_K /
                                     kGravity_m_per_s2 * std::log(density_kg_per_m3 / rho11);
}

double CalibratedFromTrueAirspeed_m_per_s(double true_airspeed_m_per_s,
                                          const AmbientState& ambient) {
  constexpr double g = kHeatCapacityRatio;
  const double mach = true_airspeed_m_per_s / ambient.speed_of_sound_m_per_s;
  const double qc =
      ambient.pressure_Pa * (std::pow(1.0 + 0.5 * (g - 1.0) * mach * mach, g / (g - 1.0)) - 1.0);
  const double a0 = SpeedOfSound_m_per_s(kSeaLevelTemperature_K);
  return a0 * std::sqrt(2.0 / (g - 1.0) *
                        (std::pow(qc / kSeaLevelPressure_Pa + 1.0, (g - 1.0) / g) - 1.0));
}

}  // namespace hector::isa
