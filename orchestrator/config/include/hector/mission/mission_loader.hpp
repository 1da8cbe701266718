#pragma once
// Mission document -> hector::mission::Mission (SI structs), after the semantic validation of
// hector_config (every violation reported with file:line:column).

#include <optional>
#include <string>

#include "hector/config/diagnostic.hpp"
#include "hector/mission/mission.hpp"

namespace hector::mission {

struct LoadedMission {
  std::optional<Mission> mission;  // set when the document has no errors
  config::Diagnostics diagnostics;  // errors and warnings, in document order
};

/// Loads, validates and converts a mission document. Never throws for a bad document.
LoadedMission LoadMission(const std::string& path);

/// The same on document text in memory (a submitted bundle). `path` names the document in
/// diagnostics and is the base of the relative aircraft path.
LoadedMission ParseMission(const std::string& path, const std::string& text);

}  // namespace hector::mission
