#pragma once
// WGS 84 geodesics through GeographicLib (Karney, "Algorithms for geodesics", J. Geodesy 87 (2013)
// 43-55): distances in metres, azimuths in degrees clockwise from true north.

namespace hector::mission {

struct GeoPosition {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
};

/// Solution of the inverse problem between two points.
struct GeodesicInverse {
  double distance_m = 0.0;
  double initial_azimuth_deg = 0.0;  // at the first point
  double final_azimuth_deg = 0.0;    // at the second point (forward direction)
};

/// Solution of the direct problem: the point at `distance_m` along the geodesic leaving `from`
/// at `azimuth_deg`, and the forward azimuth there.
struct GeodesicDirect {
  GeoPosition position;
  double azimuth_deg = 0.0;
};

GeodesicInverse SolveInverse(const GeoPosition& from, const GeoPosition& to);
GeodesicDirect SolveDirect(const GeoPosition& from, double azimuth_deg, double distance_m);

/// Angle difference b - a wrapped to (-180, 180] degrees.
double AngleDifference_deg(double a_deg, double b_deg);
/// Angle wrapped to [0, 360) degrees.
double NormalizeAzimuth_deg(double a_deg);

}  // namespace hector::mission
