#pragma once
// Study documents (idl/hector/proto/study.proto) -> plain structs, after the semantic validation
// of hector_config (every violation reported with file:line:column). One loader per study kind;
// `hector performance` builds the same document from its flags, so flags and files share it.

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

/// min, min + step, ... up to max inclusive (within 1e-9 relative), each computed as
/// min + i step (no accumulated rounding). Empty unless 0 < min <= max and step > 0.
std::vector<double> ExpandSpeedGrid(double min_kt, double step_kt, double max_kt);

}  // namespace hector::mission
