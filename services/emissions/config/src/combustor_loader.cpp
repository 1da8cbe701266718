#include "hector/emissions/combustor_loader.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "hector/common/errors.hpp"
#include "hector/common/sha256.hpp"
#include "hector/config/checker.hpp"
#include "hector/config/document.hpp"
#include "hector/config/validators.hpp"
#include "hector/emissions/nasa9.hpp"
#include "hector/proto/combustor.pb.h"

namespace hector::emissions {

namespace gp = google::protobuf;
namespace fs = std::filesystem;
using config::Checker;
using config::Diagnostic;
using config::Diagnostics;

namespace {

bool ReadFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream buf;
  buf << in.rdbuf();
  *text = buf.str();
  return true;
}

void Error(Diagnostics* d, const std::string& file, int line, const std::string& field,
           const std::string& message) {
  d->push_back({Diagnostic::Severity::kError, {file, line, 1}, field, message});
}

/// Parses text-format `text` into `m`, recording locations; checks the `# proto-message:` line
/// when present.
bool Parse(const std::string& file, const std::string& text, gp::Message* m,
           gp::TextFormat::ParseInfoTree* tree, Diagnostics* d, bool require_type_line) {
  const std::string type = config::ProtoMessageLine(text);
  if (type.empty() && require_type_line) {
    Error(
        d, file, 1, "proto-message",
        "the document must start with `# proto-message: " + m->GetDescriptor()->full_name() + "`");
    return false;
  }
  if (!type.empty() && type != m->GetDescriptor()->full_name()) {
    Error(d, file, 1, "proto-message",
          "value " + type + " violates: a " + m->GetDescriptor()->full_name() + " document");
    return false;
  }
  return config::ParseTextFormat(file, text, m, tree, d);
}

void CheckHeader(const gp::Message& m, const std::string& kind, Checker& c) {
  const auto* f = m.GetDescriptor()->FindFieldByName("header");
  const auto* r = m.GetReflection();
  if (!c.Check(r->HasField(m, f), "header", "",
               "every document starts with a header {kind, name, version, provenance}")) {
    return;
  }
  auto hc = c.Child("header");
  config::ValidateHeader(r->GetMessage(m, f), kind, hc);
}

void CheckCombustor(const doc::Combustor& cb, Checker& c) {
  CheckHeader(cb, "combustor", c);
  if (c.Check(cb.has_relative_volume(), "relative_volume", "",
              "relative_volume {flame_front, primary, intermediate, dilution}, each > 0")) {
    auto v = c.Child("relative_volume");
    v.Positive("flame_front", cb.relative_volume().flame_front());
    v.Positive("primary", cb.relative_volume().primary());
    v.Positive("intermediate", cb.relative_volume().intermediate());
    v.Positive("dilution", cb.relative_volume().dilution());
  }
  c.Check(cb.reference_volume_m3() > 0.0 && cb.reference_volume_m3() < 0.1, "reference_volume_m3",
          cb.reference_volume_m3(), "0 < reference_volume_m3 < 0.1");
  c.Check(cb.flame_front_fuel_fraction() > 0.0 && cb.flame_front_fuel_fraction() <= 1.0,
          "flame_front_fuel_fraction", cb.flame_front_fuel_fraction(),
          "0 < flame_front_fuel_fraction <= 1 (methodology: 0.9)");
  c.InRange("flame_front_phi", cb.flame_front_phi(), 0.3, 2.0);
  c.InRange("primary_air_fraction", cb.primary_air_fraction(), 0.0, 0.6);
  c.InRange("intermediate_air_fraction", cb.intermediate_air_fraction(), 0.0, 0.6);
  c.Check(cb.primary_air_fraction() + cb.intermediate_air_fraction() < 1.0,
          "intermediate_air_fraction", cb.intermediate_air_fraction(),
          "primary_air_fraction + intermediate_air_fraction < 1 (the flame front and the "
          "dilution zone need air)");
  c.InRange("liner_pressure_drop_fraction", cb.liner_pressure_drop_fraction(), 0.0, 0.15);
  c.Check(!cb.fuel_species().empty(), "fuel_species", "\"\"", "a fuel species of the thermo data");
  c.InRange("fuel_temperature_k", cb.fuel_temperature_k(), 200.0, 600.0);
  c.Check(!cb.thermo_data().empty(), "thermo_data", "\"\"",
          "the NASA-9 thermo.inp file, relative to the combustor document");
  c.Check(cb.product_species_size() > 0, "product_species", "0 species",
          "the gaseous product species of the zone equilibria");
}

void CheckCalibration(const doc::CombustorCalibration& k, const std::string& combustor_name,
                      Checker& c) {
  CheckHeader(k, "calibration", c);
  c.Check(k.volume_scale() > 0.0 && k.volume_scale() < 1e4, "volume_scale", k.volume_scale(),
          "0 < volume_scale < 1e4");
  c.Check(!k.data_set().empty(), "data_set", "\"\"", "the data set the calibration matches");
  c.Check(k.target_ei_nox_g_per_kg() > 0.0, "target_ei_nox_g_per_kg", k.target_ei_nox_g_per_kg(),
          "target_ei_nox_g_per_kg > 0");
  c.Check(!k.target_source().empty(), "target_source", "\"\"", "where the target comes from");
  c.Check(k.combustor_name() == combustor_name, "combustor_name", "\"" + k.combustor_name() + "\"",
          "the name of the combustor it calibrates (\"" + combustor_name + "\")");
}

/// Builds the model once the documents passed their checks; errors of the thermo data or of the
/// product set become diagnostics at `where`.
std::optional<CombustorModel> Build(const doc::Combustor& cb, const doc::CombustorCalibration* k,
                                    const std::string& thermo_name, const std::string& thermo_text,
                                    const SourceLocation& where, Diagnostics* d) {
  try {
    auto db =
        std::make_shared<const ThermoDatabase>(ThermoDatabase::Parse(thermo_text, thermo_name));
    CombustorModel m;
    CombustorGeometry& g = m.geometry;
    g.name = cb.header().name();
    g.relative_volume = {cb.relative_volume().flame_front(), cb.relative_volume().primary(),
                         cb.relative_volume().intermediate(), cb.relative_volume().dilution()};
    g.reference_volume_m3 = cb.reference_volume_m3();
    g.flame_front_fuel_fraction = cb.flame_front_fuel_fraction();
    g.flame_front_phi = cb.flame_front_phi();
    g.primary_air_fraction = cb.primary_air_fraction();
    g.intermediate_air_fraction = cb.intermediate_air_fraction();
    g.liner_pressure_drop_fraction = cb.liner_pressure_drop_fraction();
    g.fuel_species = cb.fuel_species();
    g.fuel_temperature_K = cb.fuel_temperature_k();
    g.product_species.assign(cb.product_species().begin(), cb.product_species().end());
    m.thermo = db;
    if (k != nullptr) {
      m.volume_scale = k->volume_scale();
      m.calibration_name = k->data_set();
    }
    ReactorChain probe(m);  // validates species, fuel, geometry against the data
    (void)probe;
    return m;
  } catch (const ConfigError& e) {
    d->push_back({Diagnostic::Severity::kError, e.where(), e.field(),
                  "value " + e.value() + " violates: " + e.rule()});
  } catch (const std::exception& e) {
    d->push_back({Diagnostic::Severity::kError, where, "", e.what()});
  }
  return std::nullopt;
}

}  // namespace

LoadedCombustor LoadCombustor(const std::string& combustor_path,
                              const std::string& calibration_path) {
  LoadedCombustor out;
  Diagnostics& d = out.diagnostics;
  std::string text;
  if (!ReadFile(combustor_path, &text)) {
    Error(&d, combustor_path, 0, "", "cannot open the file for reading");
    return out;
  }
  doc::ResolvedCombustor resolved;
  gp::TextFormat::ParseInfoTree tree;
  if (!Parse(combustor_path, text, resolved.mutable_combustor(), &tree, &d, true)) return out;
  Checker root(combustor_path, doc::Combustor::descriptor(), &tree, &d, "", {combustor_path, 1, 1});
  CheckCombustor(resolved.combustor(), root);
  const doc::CombustorCalibration* calibration = nullptr;
  gp::TextFormat::ParseInfoTree ktree;
  if (!calibration_path.empty()) {
    std::string ktext;
    if (!ReadFile(calibration_path, &ktext)) {
      Error(&d, calibration_path, 0, "", "cannot open the file for reading");
      return out;
    }
    if (!Parse(calibration_path, ktext, resolved.mutable_calibration(), &ktree, &d, true)) {
      return out;
    }
    Checker kc(calibration_path, doc::CombustorCalibration::descriptor(), &ktree, &d, "",
               {calibration_path, 1, 1});
    CheckCalibration(resolved.calibration(), resolved.combustor().header().name(), kc);
    calibration = &resolved.calibration();
    out.data_set = calibration->data_set();
    out.target_ei_nox_g_per_kg = calibration->target_ei_nox_g_per_kg();
  }
  if (config::HasErrors(d)) return out;
  const fs::path thermo_path =
      (fs::path(combustor_path).parent_path() / resolved.combustor().thermo_data())
          .lexically_normal();
  std::string thermo_text;
  if (!ReadFile(thermo_path.string(), &thermo_text)) {
    root.Check(false, "thermo_data", "\"" + resolved.combustor().thermo_data() + "\"",
               "a readable thermo.inp file relative to the combustor document (" +
                   thermo_path.string() + ")");
    return out;
  }
  out.model = Build(resolved.combustor(), calibration, thermo_path.string(), thermo_text,
                    root.LocationOf("thermo_data"), &d);
  if (!out.model) return out;
  resolved.set_thermo_file(thermo_path.filename().string());
  resolved.set_thermo_text(thermo_text);
  resolved.set_combustor_file(fs::path(combustor_path).filename().string());
  if (!calibration_path.empty()) {
    resolved.set_calibration_file(fs::path(calibration_path).filename().string());
  }
  gp::TextFormat::Printer printer;
  std::string body;
  printer.PrintToString(resolved, &body);
  out.resolved_text = "# proto-message: hector.doc.ResolvedCombustor\n" + body;
  out.sha256 = Sha256Hex(out.resolved_text);
  return out;
}

LoadedCombustor ParseResolvedCombustor(const std::string& name, const std::string& text) {
  LoadedCombustor out;
  Diagnostics& d = out.diagnostics;
  doc::ResolvedCombustor resolved;
  gp::TextFormat::ParseInfoTree tree;
  if (!Parse(name, text, &resolved, &tree, &d, true)) return out;
  Checker root(name, doc::ResolvedCombustor::descriptor(), &tree, &d, "", {name, 1, 1});
  if (!root.Check(resolved.has_combustor(), "combustor", "",
                  "the resolved model holds its combustor")) {
    return out;
  }
  auto cc = root.Child("combustor");
  CheckCombustor(resolved.combustor(), cc);
  const doc::CombustorCalibration* calibration = nullptr;
  if (resolved.has_calibration()) {
    auto kc = root.Child("calibration");
    CheckCalibration(resolved.calibration(), resolved.combustor().header().name(), kc);
    calibration = &resolved.calibration();
    out.data_set = calibration->data_set();
    out.target_ei_nox_g_per_kg = calibration->target_ei_nox_g_per_kg();
  }
  root.Check(!resolved.thermo_text().empty(), "thermo_text", "\"\"",
             "the thermo data inlined in the resolved model");
  if (config::HasErrors(d)) return out;
  out.model = Build(resolved.combustor(), calibration, name + "/" + resolved.thermo_file(),
                    resolved.thermo_text(), root.LocationOf("thermo_text"), &d);
  if (!out.model) return out;
  out.resolved_text = text;
  out.sha256 = Sha256Hex(text);
  return out;
}

std::string CalibrationDocumentText(const std::string& combustor_path, const std::string& out_path,
                                    const std::string& combustor_name, const std::string& data_set,
                                    double volume_scale, double target, const std::string& source,
                                    const CalibrationInlet& at, double achieved) {
  doc::CombustorCalibration k;
  auto* h = k.mutable_header();
  h->set_kind("calibration");
  h->set_name(combustor_name + "." + data_set);
  h->set_version(1);
  auto* p = h->add_provenance();
  p->set_source("hector emissions calibrate");
  p->set_notes(
      "one common volume scale on every zone, found by a secant search on ln EI NOx "
      "over ln scale so that EI NOx at the inlet state below equals the target");
  h->set_description("Calibration of " + combustor_name + " to the " + data_set +
                     " data set (methodology section 4.1)");
  const fs::path rel =
      fs::path(combustor_path).lexically_proximate(fs::absolute(fs::path(out_path)).parent_path());
  fs::path rel2 =
      fs::absolute(fs::path(combustor_path))
          .lexically_normal()
          .lexically_relative(fs::absolute(fs::path(out_path)).parent_path().lexically_normal());
  k.set_combustor(rel2.empty() ? rel.string() : rel2.string());
  k.set_combustor_name(combustor_name);
  k.set_data_set(data_set);
  k.set_volume_scale(volume_scale);
  k.set_target_ei_nox_g_per_kg(target);
  k.set_target_source(source);
  auto* in = k.mutable_inlet();
  in->set_p3_pa(at.inlet.p3_Pa);
  in->set_t3_k(at.inlet.t3_K);
  in->set_w3_kg_per_s(at.inlet.w3_kg_per_s);
  in->set_fuel_kg_per_s(at.inlet.fuel_kg_per_s);
  in->set_source(at.source);
  k.set_achieved_ei_nox_g_per_kg(achieved);
  gp::TextFormat::Printer printer;
  std::string body;
  printer.PrintToString(k, &body);
  return "# proto-message: hector.doc.CombustorCalibration\n"
         "# Written by `hector emissions calibrate`; do not edit by hand (re-run the command).\n" +
         body;
}

}  // namespace hector::emissions
