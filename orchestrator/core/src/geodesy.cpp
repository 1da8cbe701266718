#include "hector/mission/geodesy.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <cmath>

namespace hector::mission {

GeodesicInverse SolveInverse(const GeoPosition& from, const GeoPosition& to) {
  GeodesicInverse r;
  GeographicLib::Geodesic::WGS84().Inverse(from.latitude_deg, from.longitude_deg, to.latitude_deg,
                                           to.longitude_deg, r.distance_m, r.initial_azimuth_deg,
                                           r.final_azimuth_deg);
  return r;
}

GeodesicDirect SolveDirect(const GeoPosition& from, double azimuth_deg, double distance_m) {
  GeodesicDirect r;
  GeographicLib::Geodesic::WGS84().Direct(from.latitude_deg, from.longitude_deg, azimuth_deg,
                                          distance_m, r.position.latitude_deg,
                                          r.position.longitude_deg, r.azimuth_deg);
  return r;
}

double AngleDifference_deg(double a_deg, double b_deg) {
  double d = std::fmod(b_deg - a_deg, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

double NormalizeAzimuth_deg(double a_deg) {
  double a = std::fmod(a_deg, 360.0);
  if (a < 0.0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

}  // namespace hector::mission
