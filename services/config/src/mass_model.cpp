#include "hector/config/mass_model.hpp"

namespace hector::config {

double MassBuildUp_kg(const doc::MassData& m) {
  return m.basic_empty().mass_kg() + m.crew().mass_kg() + m.unusable_fuel().mass_kg() +
         m.engine_oil().mass_kg();
}

std::optional<double> MassModelOperatingMass_kg(const doc::Aircraft& a, const std::string& name) {
  if (!a.has_mass()) return std::nullopt;
  for (const auto& mm : a.mass().mass_models()) {
    if (mm.name() != name) continue;
    if (mm.operating_mass_case() == doc::MassModel::kOperatingMassKg) return mm.operating_mass_kg();
    if (mm.operating_mass_case() == doc::MassModel::kBuildUp && mm.build_up()) {
      return MassBuildUp_kg(a.mass());
    }
    return std::nullopt;
  }
  return std::nullopt;
}

std::string MassModelNames(const doc::Aircraft& a) {
  std::string out;
  for (const auto& mm : a.mass().mass_models()) out += (out.empty() ? "" : " | ") + mm.name();
  return out;
}

}  // namespace hector::config
