#pragma once
// Aircraft document (hector.doc.Aircraft with the trim blocks) -> hector::trim::AircraftModel in
// SI.
#include <optional>
#include <string>

#include "hector/config/diagnostic.hpp"
#include "hector/trim/aircraft_model.hpp"

namespace hector::trim {

struct LoadedAircraft {
  std::optional<AircraftModel> aircraft;
  config::Diagnostics diagnostics;
};

/// Loads, validates and converts. Never throws for a bad document; a document without the trim
/// blocks is an error here (the trim needs them).
LoadedAircraft LoadAircraftModel(const std::string& path);

/// The same from document text in memory (a model fetched by hash); `name` names it in messages.
LoadedAircraft ParseAircraftModel(const std::string& name, const std::string& text);

}  // namespace hector::trim
