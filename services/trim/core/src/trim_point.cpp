#include "hector/trim/trim_point.hpp"

#include <cmath>

#include "hector/common/isa.hpp"

namespace hector::trim {

bool MakeFlightCondition(const TrimPoint& p, FlightCondition* c, std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  for (double v : {p.airspeed_m_per_s, p.altitude_m, p.isa_dev_K, p.gross_mass_kg,
                   p.climb_rate_m_per_s, p.turn_rate_rad_per_s, p.height_agl_m}) {
    if (!std::isfinite(v)) return fail("every input must be finite");
  }
  if (p.gross_mass_kg <= 0.0) return fail("gross_mass_kg > 0");
  if (p.airspeed_m_per_s < 0.0) return fail("airspeed_m_per_s >= 0");
  if (p.altitude_m < -500.0 || p.altitude_m > 20000.0) return fail("-500 <= altitude_m <= 20000");
  if (std::abs(p.climb_rate_m_per_s) > p.airspeed_m_per_s + 1e-12 &&
      !(p.airspeed_m_per_s == 0.0 && p.climb_rate_m_per_s == 0.0)) {
    return fail("|climb_rate_m_per_s| <= airspeed_m_per_s (airspeed is along the flight path)");
  }
  const auto ambient = isa::AtGeometric(p.altitude_m, p.isa_dev_K);
  FlightCondition out;
  out.airspeed_m_per_s = p.airspeed_m_per_s;
  out.flight_path_angle_rad =
      p.airspeed_m_per_s > 0.0 ? std::asin(p.climb_rate_m_per_s / p.airspeed_m_per_s) : 0.0;
  out.turn_rate_rad_per_s = p.turn_rate_rad_per_s;
  out.density_kg_per_m3 = ambient.density_kg_per_m3;
  out.speed_of_sound_m_per_s = ambient.speed_of_sound_m_per_s;
  out.gross_mass_kg = p.gross_mass_kg;
  if (p.height_agl_m >= 0.0) out.height_agl_m = p.height_agl_m;
  *c = out;
  return true;
}

}  // namespace hector::trim
