#pragma once
// FOCA simplified method for helicopter turboshaft emissions: Rindlisbacher & Chabbey, "Guidance
// on the Determination of Helicopter Emissions", Swiss Federal Office of Civil Aviation (FOCA),
// edition 2, 2015 (methodology §5). Closed forms of the shaft power of ONE engine, in hp (the
// method's own unit; convert at the edge). A published baseline, not a hector model.

namespace hector::foca {

/// Fuel flow of one engine, kg/s, at shaft power `shp` (hp), with the polynomial chosen by the
/// engine's maximum shaft power `max_shp` (<= 600, 600–1000, > 1000 hp).
double FuelFlow_kg_per_s(double shp, double max_shp);
/// Emission indices, g per kg of fuel.
double EiNox_g_per_kg(double shp);
double EiHc_g_per_kg(double shp);
double EiCo_g_per_kg(double shp);
double EiNvpmMass_g_per_kg(double shp);
inline constexpr double kEiCo2_g_per_kg = 3160.0;

/// Landing and take-off cycle below 3000 ft: times and power settings as fractions of the maximum
/// shaft power per engine.
struct LtoCycle {
  double idle_s, takeoff_s, approach_s;
  double idle_fraction, takeoff_fraction, approach_fraction;
};
/// Single-engine turboshaft: 13 / 87 / 46 %.
inline constexpr LtoCycle kSingleTurboshaftLto{300.0, 180.0, 330.0, 0.13, 0.87, 0.46};
/// Light twin such as the Bo 105: 7 / 78 / 38 %.
inline constexpr LtoCycle kLightTwinLto{300.0, 180.0, 330.0, 0.07, 0.78, 0.38};

struct LtoTotals {
  double fuel_kg = 0.0;   // all engines
  double nox_g = 0.0;     // all engines
};
/// Fuel and NOx of one LTO for `engines` engines of maximum shaft power `max_shp` (hp).
LtoTotals Lto(const LtoCycle& cycle, double max_shp, int engines);

}  // namespace hector::foca
