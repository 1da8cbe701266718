#include "hector/common/foca.hpp"

#include <cmath>

namespace hector::foca {

namespace {
/// c5 S^5 + c4 S^4 + ... + c0 (Horner).
double Poly5(const double (&c)[6], double s) {
  double v = 0.0;
  for (double k : c) v = v * s + k;
  return v;
}
}  // namespace

double FuelFlow_kg_per_s(double shp, double max_shp) {
  static constexpr double kUpTo600[6] = {2.197e-15, -4.4441e-12, 3.4208e-9,
                                         -1.2138e-6, 2.414e-4,   0.004583};
  static constexpr double kUpTo1000[6] = {3.3158e-16, -1.0175e-12, 1.1627e-9,
                                          -5.9528e-7, 1.8168e-4,   0.0062945};
  static constexpr double kAbove1000[6] = {4.0539e-18, -3.16298e-14, 9.2087e-11,
                                           -1.2156e-7, 1.1476e-4,    0.01256};
  if (max_shp <= 600.0) return Poly5(kUpTo600, shp);
  if (max_shp <= 1000.0) return Poly5(kUpTo1000, shp);
  return Poly5(kAbove1000, shp);
}

double EiNox_g_per_kg(double shp) { return 0.2113 * std::pow(shp, 0.5677); }
double EiHc_g_per_kg(double shp) { return 3819.0 * std::pow(shp, -1.0801); }
double EiCo_g_per_kg(double shp) { return 5660.0 * std::pow(shp, -1.11); }
double EiNvpmMass_g_per_kg(double shp) { return -4.8e-8 * shp * shp + 2.3664e-4 * shp + 0.1056; }

LtoTotals Lto(const LtoCycle& c, double max_shp, int engines) {
  LtoTotals t;
  const struct {
    double seconds, fraction;
  } phases[] = {{c.idle_s, c.idle_fraction},
                {c.takeoff_s, c.takeoff_fraction},
                {c.approach_s, c.approach_fraction}};
  for (const auto& p : phases) {
    const double shp = p.fraction * max_shp;
    const double fuel_kg = FuelFlow_kg_per_s(shp, max_shp) * p.seconds;
    t.fuel_kg += fuel_kg * engines;
    t.nox_g += fuel_kg * EiNox_g_per_kg(shp) * engines;
  }
  return t;
}

}  // namespace hector::foca
