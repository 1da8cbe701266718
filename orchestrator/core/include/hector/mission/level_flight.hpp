#pragma once
// Steady flight points through the trim and engine ports, coupled exactly as the mission loop
// couples a segment: the trim at the flight state and gross mass, the power per engine from its
// answer (PerEnginePower_W, which the loop uses too), and one engine at the flight Mach number and
// ambient state of the point; fuel flow = engine count x that engine's fuel flow. Used by `hector
// trim calibrate` (the drag-area calibration on the flight manual's fuel flow, methodology §2.1),
// the fuel-flow validations and the performance studies. Ports only: no DDS, no protobuf.
#include <optional>
#include <string>
#include <vector>

#include "hector/mission/ports.hpp"

namespace hector::mission {

struct FlightPointQuery {
  double airspeed_m_per_s = 0.0;  // true airspeed along the flight path
  double climb_rate_m_per_s = 0.0;
  double altitude_m = 0.0;  // geometric, above mean sea level
  double isa_dev_K = 0.0;
  double gross_mass_kg = 0.0;
  double height_agl_m = -1.0;  // rotor ground effect: skid height above ground; < 0 out of it
};

struct FlightPointAnswer {
  bool ok = false;  // trim and engine both answered, converged and unflagged by a failure
  std::string message;  // why not (the first failure), or the flags' reasons
  TrimAnswer trim;
  EngineAnswer engine;  // one engine
  double per_engine_power_W = 0.0;
  double mach = 0.0;
  double fuel_flow_kg_per_s = 0.0;  // all engines
};

/// The shaft power of one engine from a trim answer: the mean of the engines' powers when the
/// answer carries them, else the total over `engine_count`.
double PerEnginePower_W(const TrimAnswer& trim, int engine_count);

/// All points in one trim request and one engine request (cold starts: every point stands alone,
/// so the answers do not depend on the order or the batching).
std::vector<FlightPointAnswer> EvaluateFlightPoints(TrimPort& trim, EnginePort& engine, int engine_count,
                                                    const std::vector<FlightPointQuery>& points);

/// The trim of every point only (one trim request; `mach` and `per_engine_power_W` filled, no
/// engine answer, `ok` stays false): for studies that need the power required and not the fuel.
std::vector<FlightPointAnswer> TrimFlightPoints(TrimPort& trim, int engine_count,
                                                const std::vector<FlightPointQuery>& points);

/// One row of a measured fuel-flow reference (the flight manual's level-flight line).
struct FuelFlowReferencePoint {
  double airspeed_kt = 0.0;
  double fuel_flow_kg_per_h = 0.0;  // all engines
  int line = 0;                     // in the file
};

/// Reads a fuel-flow reference CSV: '#' comment lines, a header naming the columns airspeed_kt
/// and fuel_flow_kg_per_h (others ignored), rows with airspeed increasing. On a bad file returns
/// nullopt and sets `error` to "file:line: field: value ... rule".
std::optional<std::vector<FuelFlowReferencePoint>> ReadFuelFlowReference(const std::string& path,
                                                                         std::string& error);

}  // namespace hector::mission
