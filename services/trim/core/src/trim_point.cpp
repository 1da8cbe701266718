#include "hector/trim/trim_point.hpp"

#include <cmath>

#include "hector/common/isa.hpp"

namespace hector::trim {

bool ValidateTrimPoint(const TrimPoint& p, InputCheck* check) {
  InputCheck& c = *check;
  c.InRange("airspeed_m_per_s", p.airspeed_m_per_s, 0.0, kMaxTrimAirspeed_m_per_s);
  c.InRange("altitude_m", p.altitude_m, -500.0, 20000.0);
  c.InRange("isa_dev_K", p.isa_dev_K, -60.0, 60.0);
  c.PositiveUpTo("gross_mass_kg", p.gross_mass_kg, 100000.0);
  c.InRange("turn_rate_rad_per_s", p.turn_rate_rad_per_s, -1.0, 1.0);
  c.Check(std::isfinite(p.height_agl_m) && p.height_agl_m <= 10000.0, "height_agl_m",
          p.height_agl_m, "height_agl_m <= 10000 (< 0: out of ground effect)");
  if (c.Finite("climb_rate_m_per_s", p.climb_rate_m_per_s) && std::isfinite(p.airspeed_m_per_s)) {
    c.Check(std::abs(p.climb_rate_m_per_s) <= p.airspeed_m_per_s + 1e-12 ||
                (p.airspeed_m_per_s == 0.0 && p.climb_rate_m_per_s == 0.0),
            "climb_rate_m_per_s", p.climb_rate_m_per_s,
            "|climb_rate_m_per_s| <= airspeed_m_per_s (airspeed is along the flight path)");
  }
  return c.ok();
}

bool MakeFlightCondition(const TrimPoint& p, FlightCondition* c, std::string* why) {
  InputCheck check;
  if (!ValidateTrimPoint(p, &check)) {
    if (why != nullptr) *why = check.Joined();
    return false;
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
