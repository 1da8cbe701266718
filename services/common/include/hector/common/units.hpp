#pragma once
// Unit conversions used at the human edge (CLI flags, tables, documents written in degrees or
// knots). Inside hector everything is SI; convert once, at the edge, with these constants.
#include <numbers>

namespace hector::units {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
/// International knot: 1852 m per hour (exact).
inline constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;
inline constexpr double kMetresPerSecondPerKmPerHour = 1000.0 / 3600.0;
/// Mechanical (imperial) horsepower: 550 ft lbf/s = 745.699872 W (exact).
inline constexpr double kWattsPerHorsepower = 745.699872;

}  // namespace hector::units
