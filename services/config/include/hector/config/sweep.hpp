#pragma once
// The sweep study's axes (idl/hector/proto/study.proto SweepStudy, SweepAxis): their names, value
// ranges and how a value changes the base mission document. One definition for the validator
// (`hector validate`, the study loader) and the job that runs the points (orchestrator/job), so
// the mission a point flies is the mission the validator checked.
#include <optional>
#include <string>
#include <vector>

#include "hector/proto/mission.pb.h"

namespace hector::config {

/// One axis name with its value range and units.
struct SweepAxisRule {
  const char* name;   // e.g. "payload_kg"
  double lo, hi;      // value range
  bool lo_inclusive;  // false: lo < value
  const char* rule;   // "0 <= payload_kg <= 100000"
};

/// Every axis a sweep knows, in documentation order.
const std::vector<SweepAxisRule>& SweepAxisRules();
/// The rule of `name`, or nullptr when it is not an axis name.
const SweepAxisRule* FindSweepAxis(const std::string& name);
/// "payload_kg, takeoff_fuel_kg, ...".
std::string SweepAxisNames();

/// The axis changes the take-off fuel, which no mission document field holds: it is applied to
/// the run (RunMission options), not to the document.
inline constexpr const char* kSweepTakeoffFuelAxis = "takeoff_fuel_kg";

/// min, min + step, ... up to max inclusive (within 1e-9 relative), each min + i step. Empty
/// unless step > 0 and min <= max; at most `limit` + 1 values (a caller checks for > limit).
std::vector<double> ExpandSweepGrid(double min, double step, double max, std::size_t limit = 1000);

/// Applies `value` of axis `name` to `mission` (a document axis; takeoff_fuel_kg changes nothing
/// here). Returns why the axis cannot apply to this mission (e.g. cruise_airspeed_kt on a mission
/// without a cruise element), or nullopt when it applied.
std::optional<std::string> ApplySweepAxis(doc::Mission& mission, const std::string& name,
                                          double value);

/// The mission as a document text (first line `# proto-message: hector.doc.Mission`).
std::string MissionDocumentText(const doc::Mission& mission);

}  // namespace hector::config
