#include "bundle_documents.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hector/common/sha256.hpp"
#include "hector/config/document.hpp"
#include "hector/engine/engine_loader.hpp"
#include "hector/trim/aircraft_loader.hpp"

namespace hector::job::detail {

void Fail(const std::string& what, const config::Diagnostics& diagnostics) {
  std::string lines;
  for (const auto& d : diagnostics) {
    if (d.severity != config::Diagnostic::Severity::kError) continue;
    lines += (lines.empty() ? "" : "\n") + d.ToString();
  }
  throw std::runtime_error(what + (diagnostics.empty() ? "" : ":\n" + lines));
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Relative(const std::string& referring, const std::string& path) {
  return (std::filesystem::path(referring).parent_path() / path).lexically_normal().string();
}

v1::ModelRef Ref(const std::string& kind, const std::string& name, const std::string& sha) {
  v1::ModelRef r;
  r.kind(kind);
  r.name(name);
  r.sha256(sha);
  return r;
}

void CheckHash(const doc::BundledDocument& d) {
  if (Sha256Hex(d.text()) != d.sha256()) {
    throw std::runtime_error("bundle document " + d.kind() + " '" + d.name() +
                             "': its text does not match sha256 " + d.sha256());
  }
}

void BundleAircraftAndEngine(const std::string& aircraft_path, const doc::Aircraft& aircraft,
                             doc::MissionBundle& bundle) {
  auto* a = bundle.mutable_aircraft();
  a->set_kind("aircraft");
  a->set_name(aircraft_path);
  a->set_text(ReadFile(aircraft_path));
  a->set_sha256(Sha256Hex(a->text()));
  const std::string engine_path = Relative(aircraft_path, aircraft.powerplant().engine());
  auto engine = engine::ResolveEngineDocument(engine_path);
  if (!engine.ok()) Fail("engine " + engine_path + " does not load", engine.diagnostics);
  auto* e = bundle.mutable_engine();
  e->set_kind("engine");
  e->set_name(engine_path);
  e->set_text(engine.text);
  e->set_sha256(Sha256Hex(engine.text));
}

BundledModels LoadAircraftAndEngine(const doc::MissionBundle& bundle) {
  BundledModels m;
  const auto& ab = bundle.aircraft();
  CheckHash(ab);
  auto aircraft = trim::ParseAircraftModel(ab.name(), ab.text());
  if (!aircraft.aircraft) Fail("aircraft " + ab.name() + " does not load", aircraft.diagnostics);
  m.aircraft = std::make_shared<const trim::AircraftModel>(*aircraft.aircraft);
  m.aircraft_ref = Ref("aircraft", ab.name(), ab.sha256());
  m.documents.push_back({"aircraft", ab.name(), ab.text()});
  auto parsed = config::ParseDocument(ab.name(), ab.text());
  const auto* adoc = dynamic_cast<const doc::Aircraft*>(parsed.message.get());
  if (adoc == nullptr) Fail("aircraft " + ab.name() + " does not load", parsed.diagnostics);
  m.aircraft_document = std::make_shared<const doc::Aircraft>(*adoc);

  const auto& eb = bundle.engine();
  CheckHash(eb);
  auto engine = engine::ParseEngineModel(eb.name(), eb.text());
  if (!engine.engine) Fail("engine " + eb.name() + " does not load", engine.diagnostics);
  m.engine = std::make_shared<const engine::EngineModel>(*engine.engine);
  m.engine_ref = Ref("engine", eb.name(), eb.sha256());
  m.documents.push_back({"engine", eb.name(), eb.text()});
  return m;
}

mission::AircraftLimits AircraftLimitsOf(const BundledModels& m, double operating_mass_kg) {
  mission::AircraftLimits lim;
  lim.operating_mass_kg = operating_mass_kg;
  lim.max_takeoff_mass_kg = m.aircraft->max_takeoff_mass_kg;
  lim.usable_fuel_kg = m.aircraft_document->usable_fuel_capacity_kg();
  lim.engine_count = m.aircraft->power.engine_count;
  lim.power_available_per_engine_W = m.aircraft->power.power_available_per_engine_W;
  lim.design_power_per_engine_W = m.engine->references.shaft_power_W;
  lim.foca_max_power_per_engine_W = m.engine->references.shaft_power_W;
  return lim;
}

}  // namespace hector::job::detail
