#pragma once
// The mass models of an aircraft document's `mass` block (aircraft.proto MassData, issue 14;
// methodology §7): the operating mass a study or a mission uses instead of the aircraft's
// operating_mass_kg.
#include <optional>
#include <string>

#include "hector/proto/aircraft.pb.h"

namespace hector::config {

/// Basic empty + crew + unusable fuel + engine oil of the mass block.
double MassBuildUp_kg(const doc::MassData& mass);

/// Operating mass of the mass model `name`: its stated operating_mass_kg or the build-up.
/// nullopt when the aircraft has no mass block, no model of that name or the model sets neither.
std::optional<double> MassModelOperatingMass_kg(const doc::Aircraft& aircraft,
                                                const std::string& name);

/// The mass-model names of the aircraft, "a | b" (for messages); "" without a mass block.
std::string MassModelNames(const doc::Aircraft& aircraft);

}  // namespace hector::config
