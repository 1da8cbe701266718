#pragma once
// hector::mission::Mission -> mission document text (protobuf text format, the inverse of
// mission_loader): what a study writes for each mission it built, so `hector run` and
// `hector validate` take it as any hand-written mission.
#include <string>
#include <utility>
#include <vector>

#include "hector/mission/mission.hpp"

namespace hector::mission {

struct MissionDocumentInfo {
  /// The `aircraft` field: the aircraft path relative to the directory the document is written
  /// to (Mission::aircraft_path is the resolved path and is not written).
  std::string aircraft;
  std::string description;
  /// Header provenance entries {source, notes}; at least one.
  std::vector<std::pair<std::string, std::string>> provenance;
  /// Comment lines written after the proto-message line (without "# ").
  std::vector<std::string> comments;
};

/// The document text, starting with `# proto-message: hector.doc.Mission`. Doubles are written
/// round-trip exact. Throws hector::ConfigError for a mission name the header rules reject.
std::string FormatMissionDocument(const Mission& mission, const MissionDocumentInfo& info);

}  // namespace hector::mission
