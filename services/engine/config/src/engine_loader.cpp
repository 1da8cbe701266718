#include "hector/engine/engine_loader.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hector/common/errors.hpp"
#include "hector/config/checker.hpp"
#include "hector/config/document.hpp"
#include "hector/config/validators.hpp"
#include "hector/proto/engine.pb.h"

namespace hector::engine {

namespace gp = google::protobuf;
using config::Diagnostic;
using config::Diagnostics;

namespace {

constexpr const char* kEngineType = "hector.doc.Engine";
constexpr const char* kCalibrationType = "hector.doc.EngineCalibration";

void Error(Diagnostics* d, const std::string& file, const std::string& field,
           const std::string& message) {
  d->push_back({Diagnostic::Severity::kError, {file, 1, 1}, field, message});
}

bool ReadFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream buf;
  buf << in.rdbuf();
  *text = buf.str();
  return true;
}

bool CheckProtoLine(const std::string& file, const std::string& text, const std::string& want,
                    Diagnostics* d) {
  const auto got = config::ProtoMessageLine(text);
  if (got != want) {
    Error(d, file, "proto-message",
          "value \"" + got + "\" violates: the document must start with `# proto-message: " +
              want + "`");
    return false;
  }
  return true;
}

std::string DirOf(const std::string& path) {
  auto p = std::filesystem::path(path).parent_path();
  return p.empty() ? "." : p.string();
}

std::optional<BypassReentry> ParseReentry(const std::string& s) {
  if (s == "before_gg_rotor") return BypassReentry::kBeforeGgRotor;
  if (s == "before_power_turbine") return BypassReentry::kBeforePowerTurbine;
  if (s == "overboard") return BypassReentry::kOverboard;
  return std::nullopt;
}

// Loads and parses the calibration document at `path` (kind "calibration").
bool LoadCalibrationDoc(const std::string& path, doc::EngineCalibration* cal, Diagnostics* d) {
  std::string text;
  if (!ReadFile(path, &text)) {
    Error(d, path, "", "cannot open the calibration file for reading (run `hector engine "
                       "calibrate --engine FILE`)");
    return false;
  }
  if (!CheckProtoLine(path, text, kCalibrationType, d)) return false;
  gp::TextFormat::ParseInfoTree tree;
  if (!config::ParseTextFormat(path, text, cal, &tree, d)) return false;
  config::Checker c(path, cal->GetDescriptor(), &tree, d, "", {path, 1, 1});
  c.Check(cal->has_header(), "header", "", "every document starts with a header");
  if (cal->has_header()) {
    auto hc = c.Child("header");
    config::ValidateHeader(cal->header(), "calibration", hc);
  }
  return !config::HasErrors(*d);
}

// Semantic checks of the calibration knobs (methodology §3.2 bounds).
void CheckKnobs(const doc::EngineCalibration& k, config::Checker& c) {
  c.InRange("bypass_fraction", k.bypass_fraction(), 0.0, 0.20);
  c.InRange("efficiency_scale", k.efficiency_scale(), 0.92, 1.00);
  c.InRange("intake_recovery", k.intake_recovery(), 0.98, 1.00);
  c.Check(ParseReentry(k.bypass_reentry()).has_value(), "bypass_reentry",
          "\"" + k.bypass_reentry() + "\"", "before_gg_rotor | before_power_turbine | overboard");
}

struct Converted {
  std::optional<EngineDefinition> definition;
  CalibrationTargets targets;
};

// Document -> definition (maps parsed from inline JSON or from files under base_dir).
Converted Convert(const doc::Engine& e, const gp::TextFormat::ParseInfoTree& tree,
                  const std::string& file, const std::string& base_dir, bool need_calibration,
                  Diagnostics* d) {
  Converted out;
  config::Checker c(file, e.GetDescriptor(), &tree, d, "", {file, 1, 1});
  c.Check(e.has_header(), "header", "", "every document starts with a header");
  if (e.has_header()) {
    auto hc = c.Child("header");
    config::ValidateHeader(e.header(), "engine", hc);
  }
  EngineDefinition def;
  def.name = e.header().name();
  auto dc = c.Child("design");
  const auto& dp = e.design();
  dc.InRange("t4_K", dp.t4_k(), 500.0, 2000.0);
  dc.Check(dp.inlet_flow_kg_per_s() > 0.0 || dp.shaft_power_kw() > 0.0, "inlet_flow_kg_per_s",
           dp.inlet_flow_kg_per_s(), "> 0, or shaft_power_kW > 0 to find the flow from");
  dc.InRange("mach", dp.mach(), 0.0, 0.9);
  def.design_ambient = {dp.altitude_m(), dp.mach(), dp.isa_dev_k()};
  def.design_t4_K = dp.t4_k();
  def.design_inlet_flow_kg_per_s = dp.inlet_flow_kg_per_s();
  def.design_shaft_power_W = dp.shaft_power_kw() * 1e3;
  out.targets.shaft_power_W = dp.shaft_power_kw() * 1e3;
  out.targets.sfc_kg_per_J = dp.sfc_ug_per_j() * 1e-9;

  auto load_map = [&](const doc::EngineMapRef& ref, config::Checker& mc, MapKind kind)
      -> std::shared_ptr<const ComponentMap> {
    try {
      std::shared_ptr<const ComponentMap> map;
      if (!ref.json().empty()) {
        map = std::make_shared<ComponentMap>(ComponentMap::Parse(ref.json(), ref.file()));
      } else if (!ref.file().empty() && !base_dir.empty()) {
        map = std::make_shared<ComponentMap>(
            ComponentMap::Load(std::filesystem::path(base_dir) / ref.file()));
      } else {
        mc.Check(false, "map", "", "a map file (relative to the document)");
        return nullptr;
      }
      mc.Check(map->kind() == kind, "map", "\"" + ref.file() + "\"",
               kind == MapKind::kCompressor ? "a compressor map" : "a turbine map");
      return map;
    } catch (const ConfigError& err) {
      mc.Check(false, "map", "\"" + ref.file() + "\"", err.what());
      return nullptr;
    }
  };

  c.Check(e.compressors_size() == 1 || e.compressors_size() == 2, "compressors",
          static_cast<double>(e.compressors_size()), "one or two compressors on the GG spool");
  for (int i = 0; i < e.compressors_size(); ++i) {
    const auto& k = e.compressors(i);
    auto kc = c.Child("compressors", i);
    kc.Check(!k.name().empty(), "name", "\"\"", "a component name");
    kc.Check(k.pressure_ratio() > 1.0, "pressure_ratio", k.pressure_ratio(), "> 1");
    kc.InRange("efficiency", k.efficiency(), 0.5, 1.0);
    auto mc = kc.Child("map");
    CompressorSpec s{k.name(), load_map(k.map(), kc, MapKind::kCompressor), k.map_design_speed(),
                     k.map_design_rline(), k.pressure_ratio(), k.efficiency()};
    kc.Positive("map_design_speed", k.map_design_speed());
    kc.Positive("map_design_rline", k.map_design_rline());
    def.compressors.push_back(s);
  }
  def.interstage_duct_loss_fraction = e.interstage_duct_loss_fraction();
  c.InRange("interstage_duct_loss_fraction", e.interstage_duct_loss_fraction(), 0.0, 0.1);
  if (e.has_handling_bleed()) {
    auto bc = c.Child("handling_bleed");
    const auto& hb = e.handling_bleed();
    bc.InRange("max_fraction", hb.max_fraction(), 0.0, 0.3);
    if (hb.max_fraction() > 0.0) {
      bc.Check(hb.open_corrected_n1_pct() > 0.0, "open_corrected_n1_pct",
               hb.open_corrected_n1_pct(), "> 0");
      bc.Check(hb.open_corrected_n1_pct() < hb.closed_corrected_n1_pct(), "open_corrected_n1_pct",
               hb.open_corrected_n1_pct(),
               "< closed_corrected_n1_pct (" + config::FormatValue(hb.closed_corrected_n1_pct()) +
                   ")");
      bc.Check(hb.closed_corrected_n1_pct() <= 100.0, "closed_corrected_n1_pct",
               hb.closed_corrected_n1_pct(), "<= 100 (the valve is closed at the design point)");
    }
    def.handling_bleed = {hb.max_fraction(), hb.open_corrected_n1_pct() / 100.0,
                          hb.closed_corrected_n1_pct() / 100.0};
  }
  auto cc = c.Child("combustor");
  const auto& cb = e.combustor();
  cc.InRange("pressure_loss_fraction", cb.pressure_loss_fraction(), 0.0, 0.15);
  cc.InRange("lhv_mj_per_kg", cb.lhv_mj_per_kg(), 10.0, 130.0);
  cc.InRange("design_efficiency", cb.design_efficiency(), 0.9, 1.0);
  cc.InRange("loading_exponent", cb.loading_exponent(), 0.0, 5.0);
  def.combustor = {cb.pressure_loss_fraction(), cb.lhv_mj_per_kg() * 1e6, cb.design_efficiency(),
                   cb.loading_exponent(), cb.min_efficiency() > 0.0 ? cb.min_efficiency() : 0.5};
  auto turbine = [&](const doc::EngineTurbine& t, const char* field) {
    auto tc = c.Child(field);
    tc.Check(!t.name().empty(), "name", "\"\"", "a component name");
    tc.InRange("efficiency", t.efficiency(), 0.5, 1.0);
    tc.Positive("map_design_speed", t.map_design_speed());
    tc.Check(t.map_design_pr() > 1.0, "map_design_pr", t.map_design_pr(), "> 1");
    return TurbineSpec{t.name(), load_map(t.map(), tc, MapKind::kTurbine), t.map_design_speed(),
                       t.map_design_pr(), t.efficiency()};
  };
  def.gg_turbine = turbine(e.gg_turbine(), "gg_turbine");
  def.power_turbine = turbine(e.power_turbine(), "power_turbine");
  def.inter_turbine_duct_loss_fraction = e.inter_turbine_duct_loss_fraction();
  c.InRange("inter_turbine_duct_loss_fraction", e.inter_turbine_duct_loss_fraction(), 0.0, 0.1);
  c.InRange("exhaust_pressure_ratio", e.exhaust_pressure_ratio(), 1.0, 2.0);
  def.exhaust_pressure_ratio = e.exhaust_pressure_ratio();
  // Methodology §3.2: mechanical efficiency not below 0.98.
  c.InRange("gg_mechanical_efficiency", e.gg_mechanical_efficiency(), 0.98, 1.0);
  c.InRange("gearbox_efficiency", e.gearbox_efficiency(), 0.98, 1.0);
  def.gg_mechanical_efficiency = e.gg_mechanical_efficiency();
  def.gearbox_efficiency = e.gearbox_efficiency();
  c.Positive("n1_design_rpm", e.n1_design_rpm());
  c.Positive("n2_design_rpm", e.n2_design_rpm());
  c.Positive("output_shaft_rpm", e.output_shaft_rpm());
  def.n1_design_rpm = e.n1_design_rpm();
  def.n2_design_rpm = e.n2_design_rpm();
  def.output_shaft_rpm = e.output_shaft_rpm();
  auto lc = c.Child("limits");
  const auto& l = e.limits();
  lc.Positive("t4_max_K", l.t4_max_k());
  lc.Positive("tot_max_K", l.tot_max_k());
  lc.Positive("n1_max_pct", l.n1_max_pct());
  def.limits = {l.t4_max_k(),
                l.tot_max_k(),
                l.tot_relative_threshold_k() > 0.0 ? l.tot_relative_threshold_k() : 100.0,
                l.n1_max_pct(),
                l.torque_max_n_m(),
                l.surge_margin_min()};
  // Ratings (power available): unique names, a TOT limit each, at or below the red line.
  for (int i = 0; i < e.ratings_size(); ++i) {
    const auto& r = e.ratings(i);
    auto rc = c.Child("ratings[" + std::to_string(i) + "]");
    rc.Check(!r.name().empty(), "name", "\"\"", "a rating name (take-off, max-continuous, ...)");
    for (int j = 0; j < i; ++j) {
      rc.Check(e.ratings(j).name() != r.name(), "name", "\"" + r.name() + "\"",
               "unique among the ratings");
    }
    rc.Positive("tot_max_K", r.tot_max_k());
    rc.Check(!(l.tot_max_k() > 0.0) || r.tot_max_k() <= l.tot_max_k(), "tot_max_K",
             std::to_string(r.tot_max_k()), "at or below limits.tot_max_K (the red line)");
    rc.Check(r.duration_s() >= 0.0, "duration_s", std::to_string(r.duration_s()), ">= 0");
    def.ratings.push_back({r.name(), r.tot_max_k(), r.duration_s()});
  }
  // Calibration knobs.
  if (e.has_calibration()) {
    auto kc = c.Child("calibration");
    CheckKnobs(e.calibration(), kc);
    const auto& k = e.calibration();
    def.calibration = {k.bypass_fraction(),
                       ParseReentry(k.bypass_reentry()).value_or(BypassReentry::kBeforeGgRotor),
                       k.efficiency_scale(), k.intake_recovery()};
  } else if (need_calibration) {
    c.Check(false, "calibration_file", "", "a calibration (calibration_file or calibration)");
  } else {
    auto re = ParseReentry(e.calibration_bypass_reentry());
    c.Check(re.has_value(), "calibration_bypass_reentry",
            "\"" + e.calibration_bypass_reentry() + "\"",
            "before_gg_rotor | before_power_turbine | overboard");
    c.InRange("calibration_intake_recovery", e.calibration_intake_recovery(), 0.98, 1.0);
    def.calibration = {0.10, re.value_or(BypassReentry::kBeforeGgRotor), 0.96,
                       e.calibration_intake_recovery()};
  }
  if (config::HasErrors(*d)) return out;
  try {
    def.Validate();
  } catch (const ModelError& err) {
    Error(d, file, "", err.what());
    return out;
  }
  out.definition = std::move(def);
  return out;
}

// Reads the main document and merges its calibration file (when it names one).
bool ReadEngine(const std::string& path, doc::Engine* e, gp::TextFormat::ParseInfoTree* tree,
                bool require_calibration, std::string* calibration_path, Diagnostics* d) {
  std::string text;
  if (!ReadFile(path, &text)) {
    Error(d, path, "", "cannot open the file for reading");
    return false;
  }
  if (!CheckProtoLine(path, text, kEngineType, d)) return false;
  if (!config::ParseTextFormat(path, text, e, tree, d)) return false;
  if (!e->calibration_file().empty()) {
    *calibration_path = (std::filesystem::path(DirOf(path)) / e->calibration_file()).string();
    doc::EngineCalibration cal;
    Diagnostics cd;
    if (LoadCalibrationDoc(*calibration_path, &cal, &cd)) {
      *e->mutable_calibration() = cal;
    } else if (require_calibration) {
      d->insert(d->end(), cd.begin(), cd.end());
      return false;
    }
  }
  return true;
}

}  // namespace

ResolvedEngine ResolveEngineDocument(const std::string& path) {
  ResolvedEngine out;
  doc::Engine e;
  gp::TextFormat::ParseInfoTree tree;
  std::string cal_path;
  if (!ReadEngine(path, &e, &tree, true, &cal_path, &out.diagnostics)) return out;
  out.name = e.header().name();
  // Validate before resolving (positions refer to the author's file).
  auto converted = Convert(e, tree, path, DirOf(path), true, &out.diagnostics);
  if (!converted.definition) return out;
  e.clear_calibration_file();
  auto inline_map = [&](doc::EngineMapRef* ref) {
    std::string json;
    if (ReadFile((std::filesystem::path(DirOf(path)) / ref->file()).string(), &json)) {
      ref->set_json(json);
    }
  };
  for (auto& k : *e.mutable_compressors()) inline_map(k.mutable_map());
  inline_map(e.mutable_gg_turbine()->mutable_map());
  inline_map(e.mutable_power_turbine()->mutable_map());
  std::string body;
  gp::TextFormat::Printer printer;
  printer.PrintToString(e, &body);
  // No path in the text: the model identity (its SHA-256) depends on the content only.
  out.text = std::string("# proto-message: ") + kEngineType +
             "\n# resolved engine document: calibration merged, map JSON inlined\n" + body;
  return out;
}

LoadedEngine ParseEngineModel(const std::string& name, const std::string& text,
                              const std::string& base_dir) {
  LoadedEngine out;
  out.resolved_text = text;
  if (!CheckProtoLine(name, text, kEngineType, &out.diagnostics)) return out;
  doc::Engine e;
  gp::TextFormat::ParseInfoTree tree;
  if (!config::ParseTextFormat(name, text, &e, &tree, &out.diagnostics)) return out;
  auto converted = Convert(e, tree, name, base_dir, true, &out.diagnostics);
  out.targets = converted.targets;
  if (!converted.definition) return out;
  out.definition = converted.definition;
  try {
    out.engine = DesignEngine(*converted.definition);
  } catch (const ModelError& err) {
    Error(&out.diagnostics, name, "design", std::string("design point: ") + err.what());
  }
  return out;
}

LoadedEngine LoadEngineModel(const std::string& path) {
  auto resolved = ResolveEngineDocument(path);
  if (!resolved.ok()) {
    LoadedEngine out;
    out.diagnostics = std::move(resolved.diagnostics);
    return out;
  }
  auto out = ParseEngineModel(path, resolved.text);
  return out;
}

CalibrationSetup LoadCalibrationSetup(const std::string& path) {
  CalibrationSetup out;
  doc::Engine e;
  gp::TextFormat::ParseInfoTree tree;
  if (!ReadEngine(path, &e, &tree, false, &out.calibration_path, &out.diagnostics)) return out;
  if (out.calibration_path.empty()) {
    Error(&out.diagnostics, path, "calibration_file", "the document names no calibration_file");
    return out;
  }
  auto converted = Convert(e, tree, path, DirOf(path), false, &out.diagnostics);
  out.targets = converted.targets;
  out.definition = converted.definition;
  if (out.definition) {
    // The fixed knobs come from the main document (they are the calibration's inputs).
    if (auto re = ParseReentry(e.calibration_bypass_reentry())) {
      out.definition->calibration.reentry = *re;
    }
    if (e.calibration_intake_recovery() > 0.0) {
      out.definition->calibration.intake_recovery = e.calibration_intake_recovery();
    }
  }
  if (out.targets.sfc_kg_per_J <= 0.0 || out.targets.shaft_power_W <= 0.0) {
    Error(&out.diagnostics, path, "design", "calibration needs shaft_power_kW and sfc_ug_per_J");
    out.definition.reset();
  }
  return out;
}

std::string CalibrationDocumentText(const std::string& engine_name, const CalibrationResult& r,
                                    const std::string& date) {
  doc::EngineCalibration c;
  auto* h = c.mutable_header();
  h->set_kind("calibration");
  h->set_name(engine_name + ".calibration");
  h->set_version(1);
  h->set_description("Design-point calibration knobs of " + engine_name +
                     " (methodology section 3.2), written by `hector engine calibrate`.");
  auto* p = h->add_provenance();
  p->set_source("hector engine calibrate");
  p->set_author("hector");
  p->set_date(date);
  p->set_notes(r.summary.BriefReport());
  c.set_bypass_fraction(r.knobs.bypass_fraction);
  c.set_bypass_reentry(ToString(r.knobs.reentry));
  c.set_efficiency_scale(r.knobs.efficiency_scale);
  c.set_intake_recovery(r.knobs.intake_recovery);
  const auto& s = r.model.design;
  c.set_design_tot_k(s.tt45_K);
  c.set_design_shaft_power_kw(s.shaft_power_W / 1e3);
  c.set_design_sfc_ug_per_j(s.shaft_power_W > 0.0 ? s.fuel_flow_kg_per_s / s.shaft_power_W * 1e9
                                                  : 0.0);
  c.set_design_fuel_flow_kg_per_s(s.fuel_flow_kg_per_s);
  c.set_method(
      "2-D Newton on (bypass_fraction, efficiency_scale) so that the design point gives the "
      "document's shaft_power_kW and sfc_ug_per_J at its t4_K, inlet flow and pressure ratios; "
      "bypass_reentry and intake_recovery fixed by the engine document");
  std::string body;
  gp::TextFormat::Printer printer;
  printer.PrintToString(c, &body);
  return std::string("# proto-message: ") + kCalibrationType + "\n" + body;
}

}  // namespace hector::engine
