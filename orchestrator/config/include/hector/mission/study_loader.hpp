#pragma once
// Study documents (idl/hector/proto/study.proto) -> plain structs, after the semantic validation
// of hector_config (every violation reported with file:line:column). One loader per study kind;
// `hector performance` builds the same document from its flags, so flags and files share it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hector/config/diagnostic.hpp"

namespace hector::mission {

/// A hector.doc.PerformanceStudy in SI/named units, defaults applied (aircraft-dependent
/// defaults, such as the operating mass when no gross mass is given, are left to the job).
struct PerformanceStudyDefinition {
  std::string name;           // header.name
  std::string aircraft_path;  // resolved relative to the study document
  std::vector<double> gross_masses_kg;  // empty: the aircraft's operating mass
  std::vector<double> altitudes_m;      // never empty (default {0})
  double isa_dev_K = 0.0;
  double speed_min_kt = 0.0, speed_step_kt = 0.0, speed_max_kt = 0.0;
  std::vector<double> speeds_kt;           // the grid, expanded (ExpandSpeedGrid)
  std::vector<double> ceiling_isa_devs_K;  // empty: no hover ceilings
  int concurrency = 8;
};

struct LoadedPerformanceStudy {
  std::optional<PerformanceStudyDefinition> study;  // set when the document has no errors
  config::Diagnostics diagnostics;
};

/// Loads, validates and converts a performance-study document. Never throws for a bad document.
LoadedPerformanceStudy LoadPerformanceStudy(const std::string& path);
/// The same on text in memory (a submitted bundle); `path` names it and is the base of the
/// relative aircraft path.
LoadedPerformanceStudy ParsePerformanceStudy(const std::string& path, const std::string& text);

/// A hector.doc.PayloadRangeStudy, defaults applied.
struct PayloadRangeStudyDefinition {
  std::string name;           // header.name
  std::string aircraft_path;  // resolved relative to the study document
  std::string mass_model = "paper";
  std::vector<double> payloads_kg;  // empty: payload_step_kg, else 11 to the maximum payload
  double payload_step_kg = 0.0;
  double cruise_altitude_m = 200.0;
  double reserve_kg = 0.0;
  double cruise_time_step_s = 120.0;
  int concurrency = 8;
};

struct LoadedPayloadRangeStudy {
  std::optional<PayloadRangeStudyDefinition> study;  // set when the document has no errors
  config::Diagnostics diagnostics;
};

/// Loads, validates and converts a payload-range-study document. Never throws for a bad
/// document.
LoadedPayloadRangeStudy LoadPayloadRangeStudy(const std::string& path);
LoadedPayloadRangeStudy ParsePayloadRangeStudy(const std::string& path, const std::string& text);

/// One axis of a sweep, its values expanded (a grid as config::ExpandSweepGrid).
struct SweepAxisDefinition {
  std::string name;  // an axis name of config::SweepAxisRules()
  std::vector<double> values;
};

/// A hector.doc.SweepStudy, defaults applied.
struct SweepStudyDefinition {
  std::string name;          // header.name
  std::string mission_path;  // resolved relative to the study document
  std::vector<SweepAxisDefinition> axes;
  int concurrency = 8;
  /// The product of the axes' value counts (<= 10000).
  std::uint64_t point_count = 0;
};

struct LoadedSweepStudy {
  std::optional<SweepStudyDefinition> study;  // set when the document has no errors
  config::Diagnostics diagnostics;
};

/// Loads, validates and converts a sweep-study document. Never throws for a bad document.
LoadedSweepStudy LoadSweepStudy(const std::string& path);
LoadedSweepStudy ParseSweepStudy(const std::string& path, const std::string& text);

/// The axis values of point `index` of `study` (cartesian product in axis order, the last axis
/// fastest), one per axis.
std::vector<double> SweepPointValues(const SweepStudyDefinition& study, std::uint64_t index);

/// min, min + step, ... up to max inclusive (within 1e-9 relative), each computed as
/// min + i step (no accumulated rounding). Empty unless 0 < min <= max and step > 0.
std::vector<double> ExpandSpeedGrid(double min_kt, double step_kt, double max_kt);

}  // namespace hector::mission
