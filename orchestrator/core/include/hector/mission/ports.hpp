#pragma once
// The three ports the mission loop talks to (architecture §2: "the orchestrator core talks to
// ports"): trim, engine and emissions. Plain structs in SI units — no DDS, no protobuf. One call
// of Submit() is one request carrying one batch of points; the answer vector has one answer per
// query, in query order. An implementation may complete the future synchronously (in-process
// adapters) or later (DDS clients, many requests in flight). A port may throw from Submit() or
// store an exception in the future for a transport failure (the loop reports it as a failure of
// the segment); a model that does not converge is an answer with converged = false, not an
// exception. Warm starts travel in the query (architecture §1 determinism): a port must not keep
// per-request state that changes an answer.

#include <cstdint>
#include <future>
#include <string>
#include <vector>

namespace hector::mission {

/// Request and point counters of one port (provenance, tests). `max_in_flight` is the largest
/// number of requests submitted and not yet completed at the same time.
struct PortCounters {
  std::uint64_t requests = 0;
  std::uint64_t points = 0;
  std::uint64_t max_in_flight = 0;
};

// ------------------------------------------------------------------------------------- trim
/// One trim point: the segment's midpoint flight state at the current all-up mass.
struct TrimQuery {
  double airspeed_m_per_s = 0.0;     // true airspeed along the flight path
  double climb_rate_m_per_s = 0.0;   // + up
  double turn_rate_rad_per_s = 0.0;  // + right (clockwise seen from above)
  double altitude_m = 0.0;           // geometric, above mean sea level
  double isa_dev_K = 0.0;
  double gross_mass_kg = 0.0;      // all-up mass
  double height_agl_m = 0.0;       // rotor ground effect
  std::vector<double> warm_start;  // opaque to the loop; empty = cold start
};

/// The trim model's flag bits as they travel in TrimPointResult.flags (hector::trim::Flag; part of
/// the wire interface, docs/topics.md), for the loop and the studies, which cannot include the
/// trim core.
namespace trim_flags {
inline constexpr std::uint32_t kAboveMaxTakeoffMass = 1u << 0;
inline constexpr std::uint32_t kAboveVne = 1u << 1;
inline constexpr std::uint32_t kPowerAboveAvailable = 1u << 2;
inline constexpr std::uint32_t kNoConvergence = 1u << 3;
inline constexpr std::uint32_t kInvalidInput = 1u << 4;
inline constexpr std::uint32_t kAdvancingTipSupersonic = 1u << 5;
}  // namespace trim_flags
/// "trim flags 5 (above MTOW, power above available)".
std::string DescribeTrimFlags(std::uint32_t flags);

struct TrimAnswer {
  bool ok = false;  // false: the request or the point failed (message says why)
  std::string message;
  bool converged = false;
  int iterations = 0;
  std::uint32_t flags = 0;     // the trim model's flag bits (hector::trim::Flag)
  double total_power_W = 0.0;  // shaft power required from all engines together
  double main_rotor_power_W = 0.0;
  double tail_rotor_power_W = 0.0;
  std::vector<double> engine_power_W;  // shaft power of each engine
  double power_margin_W = 0.0;         // available - required, all engines (as the model reports)
  double power_available_W = 0.0;      // all engines; <= 0: the model did not report it
  double theta0_rad = 0.0;
  double theta1s_rad = 0.0;
  double theta1c_rad = 0.0;
  double theta0_tail_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  std::vector<double> warm_start;  // to pass back in a later query
};

// ----------------------------------------------------------------------------------- engine
/// One engine operating point at a given shaft power of ONE engine.
struct EngineQuery {
  double shaft_power_W = 0.0;  // one engine
  double altitude_m = 0.0;     // geometric, above mean sea level
  double mach = 0.0;           // flight Mach number
  double isa_dev_K = 0.0;
  std::vector<double> warm_start;
};

struct EngineAnswer {
  bool ok = false;
  std::string message;
  bool converged = false;
  int iterations = 0;
  std::uint32_t flags = 0;
  double fuel_flow_kg_per_s = 0.0;  // one engine
  double sfc_kg_per_J = 0.0;
  double p3_Pa = 0.0;
  double t3_K = 0.0;
  double w3_kg_per_s = 0.0;
  double t4_K = 0.0;  // turbine entry temperature (TET)
  double tot_K = 0.0;
  double opr = 0.0;
  double n1_pct = 0.0;
  double inlet_flow_kg_per_s = 0.0;
  std::vector<double> warm_start;
};

/// Power available of ONE engine at a rating ("take-off", "max-continuous": the engine document's
/// ratings) at an ambient state: the largest output-shaft power with every limit of the rating
/// (TOT of the rating, N1, TET, output-shaft torque) at or below its value.
struct RatingQuery {
  std::string rating;
  double altitude_m = 0.0;  // geometric, above mean sea level
  double mach = 0.0;        // flight Mach number
  double isa_dev_K = 0.0;
  std::vector<double> warm_start;  // a nearby point's engine unknowns; empty = cold
};

struct RatingAnswer {
  bool ok = false;  // false: the request failed or no limit was found (message says why)
  std::string message;
  double shaft_power_W = 0.0;  // one engine
  std::string limiting;        // the engine limit reached: "tot" | "n1" | "tet" | "torque"
  EngineAnswer point;          // the engine at that power
};

// -------------------------------------------------------------------------------- emissions
/// One combustor point of ONE engine with one calibration.
struct EmissionsQuery {
  double p3_Pa = 0.0;
  double t3_K = 0.0;
  double w3_kg_per_s = 0.0;
  double fuel_flow_kg_per_s = 0.0;  // one engine
  std::string calibration;          // "foca-approx" | "foca-lower" | "foca-upper"
  std::vector<double> warm_start;
};

struct EmissionsAnswer {
  bool ok = false;
  std::string message;
  bool converged = false;
  double ei_nox_g_per_kg = 0.0;
  double ei_co2_g_per_kg = 0.0;
  double ei_h2o_g_per_kg = 0.0;
  double exit_T_K = 0.0;
};

// ------------------------------------------------------------------------------------ ports
class TrimPort {
 public:
  virtual ~TrimPort() = default;
  virtual std::future<std::vector<TrimAnswer>> Submit(std::vector<TrimQuery> queries) = 0;
  virtual PortCounters counters() const = 0;
};

class EnginePort {
 public:
  virtual ~EnginePort() = default;
  virtual std::future<std::vector<EngineAnswer>> Submit(std::vector<EngineQuery> queries) = 0;
  /// Power available at a rating, one answer per query in query order. The default throws
  /// hector::ModelError ("this engine port does not serve ratings"): test fakes that need it
  /// override it.
  virtual std::future<std::vector<RatingAnswer>> SubmitRating(std::vector<RatingQuery> queries);
  virtual PortCounters counters() const = 0;
};

class EmissionsPort {
 public:
  virtual ~EmissionsPort() = default;
  virtual std::future<std::vector<EmissionsAnswer>> Submit(std::vector<EmissionsQuery> queries) = 0;
  virtual PortCounters counters() const = 0;
};

/// The three ports of one mission run (not owned).
struct MissionPorts {
  TrimPort* trim = nullptr;
  EnginePort* engine = nullptr;
  EmissionsPort* emissions = nullptr;
};

}  // namespace hector::mission
