#pragma once
// One trim point as a mission segment or the CLI states it, and its conversion to the core's
// FlightCondition — the single place where ambient state and flight-path angle are derived.
#include <string>

#include "hector/common/input_check.hpp"
#include "hector/trim/trim.hpp"

namespace hector::trim {

/// A trim request point in SI (mirrors hector::v1::TrimPointRequest).
struct TrimPoint {
  double airspeed_m_per_s = 0.0;    // true airspeed along the flight path
  double altitude_m = 0.0;          // geometric, above mean sea level
  double isa_dev_K = 0.0;
  double gross_mass_kg = 0.0;
  double climb_rate_m_per_s = 0.0;  // vertical speed, climb positive
  double turn_rate_rad_per_s = 0.0; // positive = right turn
  double height_agl_m = -1.0;       // skid height for ground effect; < 0 = out of ground effect
};

/// The fastest true airspeed a trim request may ask for, m/s (~290 kt: the advancing tip of any
/// rotor the validators accept is supersonic well before).
inline constexpr double kMaxTrimAirspeed_m_per_s = 150.0;

/// The input rules of a trim point (finite, in range; the rule in each message), recorded in
/// `check` as "<field>: value <v> violates: <rule>". The service, `--in-process` and the CLI
/// flags all apply these.
bool ValidateTrimPoint(const TrimPoint& point, InputCheck* check);

/// ISA + dISA at the geometric altitude (services/common isa), flight-path angle
/// asin(climb rate / airspeed). Returns false with `why` when the point is not a valid state
/// (negative mass, climb rate above the airspeed along the path, non-finite values).
bool MakeFlightCondition(const TrimPoint& point, FlightCondition* condition, std::string* why);

}  // namespace hector::trim
